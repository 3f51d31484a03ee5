// Project files: a project written and read back is the same project (a half-drawn keyframe, labels, pins and an
// image included); every kind of bad project is refused with one message naming the file, the place and the reason.
#include "keysketch/io/project_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "keysketch/io/template_file.h"
#include "synthetic.h"
#include "temp_dir.h"

namespace keysketch::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const Skeleton& Human() {
  static const Skeleton human = testing::LoadBundled("human");
  return human;
}

Project Sample() {
  Project p;
  p.fps = 30;
  p.squashiness = 0.55;
  p.optimize = false;
  p.longest_lengths = true;
  p.character = "../characters/hero rig.glb";
  p.character_map = "hero map.json";
  p.orbit_yaw_deg = -120.5;
  p.orbit_pitch_deg = 33;
  ProjectKeyframe full;
  full.frame = 3;
  for (int j = 0; j < Human().joint_count(); ++j) full.figure.joints_px.emplace_back(10.5 * j, 7.25 * j * j);
  for (const Bone& b : Human().bones) full.figure.bones.emplace_back(b.parent_joint, b.child_joint);
  for (int b = 0; b < Human().bone_count(); ++b) full.bone_strokes.push_back(b / 2);
  Labeling labeling(Human().joint_count());
  for (int j = 0; j < Human().joint_count(); ++j) labeling[j] = Human().joint_count() - 1 - j;
  full.labeling = labeling;
  full.pins.assign(Human().bone_count(), Pin::kFree);
  full.pins[2] = Pin::kToward;
  full.pins[7] = Pin::kAway;
  full.image = "scans/page 1.jpg";
  full.note = "Not read from page 1.jpg: figure 2 of 3 (x 1521–1982, y 573–1906 px): the figure is in 2 pieces";
  full.image_corners = {{12.5, 30}, {2400.25, 41}, {2390, 3300.5}, {20, 3310}};  // a photo taken at an angle
  full.image_page_size = {2480, 3508};
  ProjectKeyframe half;  // being drawn: three joints, one bone
  half.frame = 15;
  half.figure.joints_px = {{0.1, 0.2}, {100, 50}, {-3, 1e6}};
  half.figure.bones = {{0, 2}};
  half.bone_strokes = {4};
  p.keyframes = {full, half};
  return p;
}

TEST(ProjectFile, RoundTripKeepsEverything) {
  const Project p = Sample();
  Result<Project> back = ParseProject(ProjectToJson(p, Human()), "p.keysketch", KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->template_name, "human");
  EXPECT_EQ(back->fps, 30);
  EXPECT_EQ(back->squashiness, 0.55);
  EXPECT_FALSE(back->optimize);
  EXPECT_TRUE(back->longest_lengths);
  EXPECT_EQ(back->character, "../characters/hero rig.glb");
  EXPECT_EQ(back->character_map, "hero map.json");
  EXPECT_EQ(back->orbit_yaw_deg, -120.5);
  EXPECT_EQ(back->orbit_pitch_deg, 33);
  ASSERT_EQ(back->keyframes.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const ProjectKeyframe& a = p.keyframes[k];
    const ProjectKeyframe& b = back->keyframes[k];
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_EQ(a.figure.joints_px, b.figure.joints_px);  // exact: doubles are written in full
    EXPECT_EQ(a.figure.bones, b.figure.bones);
    EXPECT_EQ(a.bone_strokes, b.bone_strokes);
    EXPECT_EQ(a.image, b.image);
    EXPECT_EQ(a.image_corners, b.image_corners);
    EXPECT_EQ(a.image_page_size, b.image_page_size);
    EXPECT_EQ(a.note, b.note);
    EXPECT_EQ(a.labeling, b.labeling);
    EXPECT_EQ(a.pins, b.pins);
  }
}

std::string ErrorOf(const std::string& text) {
  Result<Project> p = ParseProject(text, "p.keysketch", KEYSKETCH_TEMPLATE_DIR);
  EXPECT_FALSE(p.ok()) << "accepted: " << text;
  EXPECT_EQ(p.error().find('\n'), std::string::npos) << p.error();
  return p.error();
}

std::string WithKeyframes(const std::string& keyframes) {
  return R"({"keysketch_project": 1, "template": "human", "keyframes": )" + keyframes + "}";
}

TEST(ProjectFile, RefusesBadProjects) {
  EXPECT_THAT(ErrorOf("{"), StartsWith("p.keysketch:1:"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 2, "template": "human", "keyframes": []})"),
              StartsWith("p.keysketch: /keysketch_project: version 2"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "../etc/passwd", "keyframes": []})"),
              StartsWith("p.keysketch: /template: '../etc/passwd' is not a bundled template"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "dragon", "keyframes": []})"),
              StartsWith("p.keysketch: /template: "));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "squashiness": 2, "keyframes": []})"),
              StartsWith("p.keysketch: /squashiness: must be in [0, 1]"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [], "fsp": 3})"),
              StartsWith("p.keysketch: "));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [], "character": ""})"),
              StartsWith("p.keysketch: /character: expected a character file's path"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [], "character": 3})"),
              StartsWith("p.keysketch: /character: "));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [], "character_map": "m.json"})"),
              StartsWith("p.keysketch: /character_map: a bone map without a character"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [],
                          "orbit_view": {"yaw_deg": 10}})"),
              StartsWith("p.keysketch: /orbit_view/pitch_deg: missing"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [],
                          "orbit_view": {"yaw_deg": 10, "pitch_deg": 95}})"),
              StartsWith("p.keysketch: /orbit_view/pitch_deg: must be in [-89, 89]"));
  EXPECT_THAT(ErrorOf(R"({"keysketch_project": 1, "template": "human", "keyframes": [],
                          "orbit_view": {"yaw_deg": 1e400, "pitch_deg": 0}})"),
              HasSubstr("not a finite number"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [[0, 0], [1]], "bones": []}])")),
              StartsWith("p.keysketch: /keyframes/0/joints/1: expected [x, y]"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [[0, 0], [1, 1]], "bones": [[0, 2]]}])")),
              StartsWith("p.keysketch: /keyframes/0/bones/0: joint index out of range"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [[0, 0], [1, 1]], "bones": [[1, 1]]}])")),
              StartsWith("p.keysketch: /keyframes/0/bones/0: bone joins joint 1 to itself"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [[0, 0], [1, 1]], "bones": [[0, 1], [1, 0]]}])")),
              StartsWith("p.keysketch: /keyframes/0/bones/1: bone 1–0 appears twice"));
  EXPECT_THAT(
      ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [], "bones": []}, {"frame": 0, "joints": [], "bones": []}])")),
      StartsWith("p.keysketch: /keyframes/1/frame: frame 0 is not after"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [[0, 0]], "bones": [], "labels": ["head"]}])")),
              HasSubstr("/keyframes/0/labels: 1 labels for 1 drawn joints; template `human` has 15"));
  {  // the labels of every keyframe are read as a choices file's are: each template joint once
    const Skeleton& human = Human();
    std::string joints, labels;
    for (int j = 0; j < human.joint_count(); ++j) {
      joints += (j ? ", [" : "[") + std::to_string(j) + ", 0]";
      labels += std::string(j ? ", \"" : "\"") + human.joint_names[j == 1 ? 0 : j] + "\"";
    }
    EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [)" + joints + R"(], "bones": [], "labels": [)" +
                                      labels + "]}]")),
                HasSubstr("/keyframes/0/labels/1: joint '" + human.joint_names[0] +
                          "' is already the label of figure joint 0"));
  }
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [], "bones": [], "pins": {"tail": "away"}}])")),
              StartsWith("p.keysketch: /keyframes/0/pins/tail: unknown bone 'tail'"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [[0, 0], [1, 1]], "bones": [[0, 1]], "strokes": []}])")),
              StartsWith("p.keysketch: /keyframes/0/strokes: 0 strokes for 1 bones"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [], "bones": [], "image": "a.jpg",
                                        "image_page": {"corners": [[0, 0], [1, 0], [1, 1]], "size": [10, 10]}}])")),
              StartsWith("p.keysketch: /keyframes/0/image_page/corners: expected the page's 4 corners"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [], "bones": [], "image": "a.jpg",
                                        "image_page": {"corners": [[0, 0], [1, 0], [1, 1], [0, 1]], "size": [0, 10]}}])")),
              StartsWith("p.keysketch: /keyframes/0/image_page/size: a page's width and height are from 1 to"));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [], "bones": [], "note": 3}])")),
              StartsWith("p.keysketch: /keyframes/0/note: "));
  EXPECT_THAT(ErrorOf(WithKeyframes(R"([{"frame": 0, "joints": [], "bones": [], "note": ")" + std::string(1001, 'x') +
                                    R"("}])")),
              StartsWith("p.keysketch: /keyframes/0/note: a note is at most 1000 characters"));
}

// The artist's own template: a copy of human's with longer bones, named hero, in a folder beside the project's.
TEST(ProjectFile, AnArtistsTemplateFileIsReadFromBesideTheProject) {
  const testing::TempDir dir;
  std::map<std::string, double> lengths;
  for (const Bone& b : Human().bones) lengths[b.name] = 1.25 * b.rest_length;
  Result<std::string> hero =
      TemplateWithLengths(TemplateFilePath("human", KEYSKETCH_TEMPLATE_DIR), "hero", "longer bones", lengths);
  ASSERT_TRUE(hero.ok()) << hero.error();
  std::filesystem::create_directories(dir.path() / "characters");
  std::filesystem::create_directories(dir.path() / "shots");
  dir.Write("characters/hero.json", *hero);
  Project p = Sample();
  p.template_name = "hero";
  p.template_file = "../characters/hero.json";
  const std::string path = dir.Write("shots/walk.keysketch", ProjectToJson(p, Human()));

  Result<Project> back = ReadProject(path, KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->template_name, "hero");
  EXPECT_EQ(back->template_file, "../characters/hero.json");  // as written: relative, as the character is
  EXPECT_EQ(back->keyframes[0].pins, p.keyframes[0].pins);
  EXPECT_EQ(ProjectTemplate(*back, path), dir / "characters/hero.json");
  EXPECT_EQ(ProjectTemplate(Sample(), path), "human");
  Result<Skeleton> skeleton = LoadSkeleton(ProjectTemplate(*back, path), KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(skeleton.ok()) << skeleton.error();
  EXPECT_NEAR(skeleton->bones[3].rest_length, 1.25 * Human().bones[3].rest_length, 1e-9);

  const auto error_of = [&](const std::string& name, const std::string& file) {
    Project q = Sample();
    q.template_name = name;
    q.template_file = file;
    const std::string bad = dir.Write("shots/bad.keysketch", ProjectToJson(q, Human()));
    Result<Project> read = ReadProject(bad, KEYSKETCH_TEMPLATE_DIR);
    EXPECT_FALSE(read.ok());
    return read.ok() ? std::string() : read.error();
  };
  const std::string bad = dir / "shots/bad.keysketch";
  EXPECT_THAT(error_of("hero", "../characters/hero.txt"),
              StartsWith(bad + ": /template_file: expected a template file's path (NAME.json)"));
  EXPECT_THAT(error_of("hero", "hero.json"), StartsWith(bad + ": /template_file: "));  // not beside the project
  EXPECT_THAT(error_of("human", "../characters/hero.json"),
              StartsWith(bad + ": /template: the project is for `human`, not `hero`"));
  EXPECT_THAT(error_of("My hero", "../characters/hero.json"), StartsWith(bad + ": /template: "));
}

TEST(ProjectFile, RefusesTooManyKeyframes) {
  std::string keyframes = "[";
  for (int k = 0; k <= kMaxProjectKeyframes; ++k) {
    keyframes += (k ? ",{\"frame\":" : "{\"frame\":") + std::to_string(k) + ",\"joints\":[],\"bones\":[]}";
  }
  EXPECT_THAT(ErrorOf(WithKeyframes(keyframes + "]")),
              StartsWith("p.keysketch: /keyframes: 10001 keyframes; at most 10000"));
}

}  // namespace
}  // namespace keysketch::io
