// The keysketch program itself, run on temp files: a good figure gives exit code 0 and readable output, --help
// describes each subcommand, every bad input gives a non-zero exit code and exactly one line on stderr starting
// with "keysketch: " and naming the file (or the option), and `reconstruct -o` writes its poses file whole or
// not at all.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "keysketch/core/joint_limits.h"
#include "keysketch/io/template_file.h"
#include "run_keysketch.h"
#include "synthetic.h"
#include "temp_dir.h"

namespace keysketch {
namespace {

namespace fs = std::filesystem;
using namespace cli_testing;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

// A standing human drawn facing the viewer, joints in the `human` template's order (its left on the image's
// right), and the template's bones.
const std::vector<std::pair<double, double>> kHumanJoints = {
    {500, 400},  // pelvis
    {500, 250},  // neck
    {500, 200},  // head
    {540, 260},  // l_shoulder
    {550, 330},  // l_elbow
    {555, 400},  // l_wrist
    {460, 260},  // r_shoulder
    {450, 330},  // r_elbow
    {445, 400},  // r_wrist
    {520, 410},  // l_hip
    {522, 500},  // l_knee
    {524, 590},  // l_ankle
    {480, 410},  // r_hip
    {478, 500},  // r_knee
    {476, 590},  // r_ankle
};
const std::vector<std::pair<int, int>> kHumanBones = {{0, 1}, {1, 2}, {1, 3},  {3, 4},   {4, 5},  {1, 6},   {6, 7},
                                                      {7, 8}, {0, 9}, {9, 10}, {10, 11}, {0, 12}, {12, 13}, {13, 14}};
const std::vector<std::string> kHumanBoneNames = {"spine",      "neck",        "l_clavicle", "l_upper_arm", "l_forearm",
                                                  "r_clavicle", "r_upper_arm", "r_forearm",  "l_pelvis",    "l_thigh",
                                                  "l_shin",     "r_pelvis",    "r_thigh",    "r_shin"};

std::string FigureText(const std::vector<std::pair<double, double>>& joints,
                       const std::vector<std::pair<int, int>>& bones) {
  json j;
  j["keysketch_figure"] = 1;
  j["joints"] = json::array();
  for (auto [x, y] : joints) j["joints"].push_back({x, y});
  j["bones"] = json::array();
  for (auto [a, b] : bones) j["bones"].push_back({a, b});
  return j.dump(1);
}

std::string HumanText() { return FigureText(kHumanJoints, kHumanBones); }

// The same human with the left arm raised sideways.
std::string RaisedArmText() {
  auto joints = kHumanJoints;
  joints[4] = {600, 240};
  joints[5] = {670, 220};
  return FigureText(joints, kHumanBones);
}

// The names in the folder, sorted (hidden ones too: a leftover temporary is ".NAME.XXXXXX").
std::vector<std::string> Listing(const testing::TempDir& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir.path())) files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CliTest, GoodFigure) {
  testing::TempDir dir;
  dir.Write("stand.json", HumanText());
  const Output o = Keysketch(dir, "poses stand.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, IsEmpty());
  EXPECT_THAT(o.out, StartsWith("stand.json: template human, labeling "));
  EXPECT_THAT(o.out, HasSubstr("valid poses: "));
  EXPECT_THAT(o.out, HasSubstr(" of 16384 ("));  // 2^14 poses for 14 bones
  EXPECT_THAT(o.out, HasSubstr("best pose: within joint limits"));
  for (const std::string& bone : kHumanBoneNames) EXPECT_THAT(o.out, HasSubstr("    " + bone + " ")) << bone;
  EXPECT_THAT(o.out, HasSubstr("single-bone flips"));  // poses always lists them
}

TEST(CliTest, GoodFigureAsJson) {
  testing::TempDir dir;
  dir.Write("stand.json", HumanText());
  const Output o = Keysketch(dir, "poses --json stand.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["figure"], "stand.json");
  ASSERT_EQ(j["labels"].size(), 15u);
  // Drawn in template order and facing the viewer, the chosen labels are the template's joints in order.
  EXPECT_EQ(j["labels"][0], "pelvis");
  EXPECT_EQ(j["labels"][3], "l_shoulder");
  EXPECT_EQ(j["bones"].size(), 14u);
  EXPECT_EQ(j["joints"].size(), 15u);
  EXPECT_EQ(j["total_poses"], 16384);
  EXPECT_GT(j["valid_poses"].get<double>(), 0);
  EXPECT_EQ(j["within_limits"], true);
}

// A stick figure as people draw one by habit (issue 16): arms from the neck, both legs from one hip point, no
// collar bones; the joints in an order of the drawer's, not a template's.
std::string StickText(double lean_px = 0) {
  return FigureText({{300 + lean_px, 60},   // head
                     {300 + lean_px, 110},  // neck
                     {300, 230},            // pelvis
                     {350 + lean_px, 170},  // left elbow (image right)
                     {372 + lean_px, 232},  // left wrist
                     {250 + lean_px, 160},  // right elbow
                     {222 + lean_px, 118},  // right wrist
                     {330, 320},            // left knee
                     {334, 410},            // left ankle
                     {268, 318},            // right knee
                     {252, 405}},           // right ankle
                    {{1, 0}, {2, 1}, {1, 3}, {3, 4}, {1, 5}, {5, 6}, {2, 7}, {7, 8}, {2, 9}, {9, 10}});
}

// Issue 17: one turn_around entry turns the example's whole jumping jack around from its first keyframe: every
// keyframe's labels are the untouched run's with left and right swapped (the template's mirror of each joint).
TEST(CliTest, TurnAroundInAChoicesFileTurnsTheKeyframesFromThere) {
  testing::TempDir dir;
  const std::string examples = std::string(KEYSKETCH_SOURCE_DIR) + "/examples/";
  std::string figures;
  for (int k = 1; k <= 8; ++k) figures += " " + Quoted(examples + "jumping-jacks/0" + std::to_string(k) + ".json");
  ASSERT_EQ(Keysketch(dir, "reconstruct" + figures + " --lengths longest -q -o as-drawn.json").exit_code, 0);
  dir.Write("turn.json", R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 0, "turn_around": true}]})");
  const Output turned =
      Keysketch(dir, "reconstruct" + figures + " --lengths longest -q --choices turn.json -o turned.json");
  ASSERT_EQ(turned.exit_code, 0) << turned.err;
  const json a = json::parse(ReadText((dir.path() / "as-drawn.json").string()));
  const json b = json::parse(ReadText((dir.path() / "turned.json").string()));
  auto mirror = [](std::string joint) {
    if (joint.rfind("l_", 0) == 0) return "r_" + joint.substr(2);
    if (joint.rfind("r_", 0) == 0) return "l_" + joint.substr(2);
    return joint;
  };
  ASSERT_EQ(b["keyframes"].size(), 8u);
  for (size_t k = 0; k < 8; ++k) {
    const json& before = a["keyframes"][k]["labels"];
    const json& after = b["keyframes"][k]["labels"];
    ASSERT_EQ(after.size(), before.size());
    for (size_t j = 0; j < before.size(); ++j) {
      EXPECT_EQ(after[j].get<std::string>(), mirror(before[j].get<std::string>()))
          << "keyframe " << k << " joint " << j;
    }
  }
}

// A project saved by the app, given to reconstruct, is posed by the shot the app uses; the example project holds
// the example figures with longest drawn lengths, so its poses file is the figures' own, but for the names: two
// pipelines, one answer. What the project fixes itself is refused as an option.
TEST(CliTest, AProjectReconstructsAsItsFiguresDo) {
  testing::TempDir dir;
  const std::string examples = std::string(KEYSKETCH_SOURCE_DIR) + "/examples/";
  std::string figures;
  for (int k = 1; k <= 8; ++k) figures += " " + Quoted(examples + "jumping-jacks/0" + std::to_string(k) + ".json");
  const Output from_figures = Keysketch(dir, "reconstruct" + figures + " --lengths longest -q -o figures.json");
  ASSERT_EQ(from_figures.exit_code, 0) << from_figures.err;
  const Output from_project =
      Keysketch(dir, "reconstruct " + Quoted(examples + "jumping-jacks.keysketch") + " -o project.json");
  ASSERT_EQ(from_project.exit_code, 0) << from_project.err;
  EXPECT_THAT(from_project.out, HasSubstr("jumping-jacks.keysketch#8"));
  json a = json::parse(ReadText((dir.path() / "figures.json").string()));
  json b = json::parse(ReadText((dir.path() / "project.json").string()));
  ASSERT_EQ(a["keyframes"].size(), 8u);
  ASSERT_EQ(b["keyframes"].size(), 8u);
  for (size_t k = 0; k < 8; ++k) {
    EXPECT_THAT(b["keyframes"][k]["figure"].get<std::string>(), ::testing::EndsWith("#" + std::to_string(k + 1)));
    a["keyframes"][k].erase("figure");
    b["keyframes"][k].erase("figure");
  }
  EXPECT_EQ(a, b);
  const Output squash = Keysketch(dir, "reconstruct " + Quoted(examples + "jumping-jacks.keysketch") + " --squash 1");
  EXPECT_EQ(squash.exit_code, 2);
  EXPECT_THAT(squash.err, HasSubstr("--squash: "));
  EXPECT_THAT(squash.err, HasSubstr("holds its own"));
  const Output glb = Keysketch(dir, "reconstruct " + Quoted(examples + "jumping-jacks.keysketch") + " -o a.glb");
  EXPECT_EQ(glb.exit_code, 2);
  EXPECT_THAT(glb.err, HasSubstr("`keysketch export "));
  EXPECT_FALSE(fs::exists(dir.path() / "a.glb"));
}

TEST(CliTest, AStickFigureIsPosedOnTheStickTemplateItFits) {
  testing::TempDir dir;
  dir.Write("stick.json", StickText());
  const Output o = Keysketch(dir, "poses --json stick.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const json j = json::parse(o.out);
  ASSERT_EQ(j["labels"].size(), 11u);
  EXPECT_EQ(j["total_poses"], 1024);  // 2^10 for its 10 bones
  EXPECT_EQ(j["within_limits"], true);
  // Drawn facing the viewer: its left arm is on the image's right.
  EXPECT_EQ(j["labels"][3], "l_elbow");
  EXPECT_EQ(j["labels"][9], "r_knee");
  // Named, the human template refuses it and says where it differs.
  const Output human = Keysketch(dir, "poses -t human stick.json");
  EXPECT_NE(human.exit_code, 0);
  EXPECT_THAT(human.err, HasSubstr("template `human`"));
}

TEST(CliTest, StickFiguresReconstructAndExportAsAnAnimation) {
  testing::TempDir dir;
  dir.Write("a.json", StickText());
  dir.Write("b.json", StickText(30));
  const Output o = Keysketch(dir, "reconstruct a.json b.json -o walk.bvh");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("a.json: template stick, labeling "));
  const std::string bvh = ReadText((dir.path() / "walk.bvh").string());
  for (const char* joint : {"ROOT pelvis", "JOINT spine", "JOINT l_upper_arm", "JOINT r_thigh"}) {
    EXPECT_NE(bvh.find(joint), std::string::npos) << joint;
  }
  EXPECT_EQ(bvh.find("clavicle"), std::string::npos) << "a stick figure has no collar bones";
}

// A template's rest pose drawn from the front, `px` pixels to the template unit, joints in reverse order (a
// drawing's order is the drawer's).
std::string RestDrawingText(const Skeleton& s, double px) {
  std::vector<Eigen::Vector3d> at(s.joint_count(), Eigen::Vector3d::Zero());
  for (size_t b = 0; b < s.bones.size(); ++b) {
    at[s.bones[b].child_joint] = at[s.bones[b].parent_joint] + s.bones[b].rest_length * s.rest_pose.direction[b];
  }
  const int n = s.joint_count();
  std::vector<std::pair<double, double>> joints;
  for (int j = n - 1; j >= 0; --j) joints.emplace_back(500 + px * at[j].x(), 500 - px * at[j].y());
  std::vector<std::pair<int, int>> bones;
  for (const Bone& b : s.bones) bones.emplace_back(n - 1 - b.parent_joint, n - 1 - b.child_joint);
  return FigureText(joints, bones);
}

// Issue 16, item 5: a character's template from one rest drawing. Drawn in `human`'s own rest pose, it gives
// `human`'s lengths and exactly its limits, and its prior, so it poses drawings as `human` does.
TEST(CliTest, TemplateFromARestDrawingOfHumansRestPose) {
  testing::TempDir dir;
  const Skeleton human = testing::LoadBundled("human");
  dir.Write("rest.json", RestDrawingText(human, 333));
  const Output o = Keysketch(dir, "template from-drawing rest.json -o hero.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("wrote template `hero` (15 joints, from `human`) to hero.json"));
  Result<Skeleton> hero = io::LoadSkeleton((dir.path() / "hero.json").string(), KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(hero) << hero.error();
  EXPECT_EQ(hero->name, "hero");
  ASSERT_EQ(hero->bone_count(), human.bone_count());
  for (int b = 0; b < human.bone_count(); ++b) {
    EXPECT_EQ(hero->bones[b].name, human.bones[b].name);
    EXPECT_NEAR(hero->bones[b].rest_length / human.bones[b].rest_length, 1.0, 0.02) << human.bones[b].name;
  }
  const json made = json::parse(ReadText((dir.path() / "hero.json").string()));
  const json bundled = json::parse(ReadText(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json"));
  EXPECT_EQ(made["limits"], bundled["limits"]);
  EXPECT_EQ(made["frames"], bundled["frames"]);
  EXPECT_EQ(made["rest_pose"], bundled["rest_pose"]);
  // Its prior sits beside it and is found by --prior auto: the drawing poses as on `human`.
  ASSERT_TRUE(fs::exists(dir.path() / "hero.prior.json"));
  dir.Write("stand.json", HumanText());
  const Output on_hero = Keysketch(dir, "poses --json -t hero.json stand.json");
  const Output on_human = Keysketch(dir, "poses --json -t human stand.json");
  ASSERT_EQ(on_hero.exit_code, 0) << on_hero.err;
  ASSERT_EQ(on_human.exit_code, 0) << on_human.err;
  const json a = json::parse(on_hero.out), b = json::parse(on_human.out);
  EXPECT_EQ(a["bones"], b["bones"]);
  EXPECT_EQ(a["valid_poses"], b["valid_poses"]);
  EXPECT_EQ(a["labels"], b["labels"]);
}

// A project on the character's own template (the app's Template › Template File…) reconstructs and exports on it:
// the example project moved onto a template made from human's rest pose gives human's poses within its lengths.
TEST(CliTest, AProjectOnTheArtistsOwnTemplateReconstructsAndExportsOnIt) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "characters");
  dir.Write("characters/rest.json", RestDrawingText(testing::LoadBundled("human"), 333));
  ASSERT_EQ(Keysketch(dir, "template from-drawing characters/rest.json -o characters/hero.json").exit_code, 0);
  const std::string example = std::string(KEYSKETCH_SOURCE_DIR) + "/examples/jumping-jacks.keysketch";
  json project = json::parse(ReadText(example));
  project["template"] = "hero";
  project["template_file"] = "characters/hero.json";
  dir.Write("hero.keysketch", project.dump());
  const Output on_hero = Keysketch(dir, "reconstruct hero.keysketch -o hero.json");
  ASSERT_EQ(on_hero.exit_code, 0) << on_hero.err;
  EXPECT_THAT(on_hero.out, HasSubstr("template hero"));
  const Output on_human = Keysketch(dir, "reconstruct " + Quoted(example) + " -o human.json");
  ASSERT_EQ(on_human.exit_code, 0) << on_human.err;
  const json a = json::parse(ReadText((dir.path() / "hero.json").string()));
  const json b = json::parse(ReadText((dir.path() / "human.json").string()));
  ASSERT_EQ(a["keyframes"].size(), b["keyframes"].size());
  EXPECT_EQ(a["template"], "hero");
  const Output exported = Keysketch(dir, "export hero.keysketch -o hero.bvh");
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(fs::exists(dir.path() / "hero.bvh"));
  // A template file that is not there is named, with the place in the project.
  project["template_file"] = "characters/villain.json";
  dir.Write("villain.keysketch", project.dump());
  const Output missing = Keysketch(dir, "reconstruct villain.keysketch");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("villain.keysketch: /template_file: "));
  EXPECT_THAT(missing.err, HasSubstr("villain.json"));
}

// A human figure with a two-bone tail from the pelvis, in its rest pose: a tree no bundled template has.
std::string TailedRestText() {
  auto joints = kHumanJoints;
  auto bones = kHumanBones;
  joints.emplace_back(500, 450);  // 50 px below the pelvis, then 40 px down and to the drawing's right
  joints.emplace_back(532, 474);
  bones.emplace_back(0, 15);
  bones.emplace_back(15, 16);
  return FigureText(joints, bones);
}

// Issue 16, item 2: the artist's own templates, kept in their template folder, are found by name and by
// --template auto, after the bundled ones: a drawing with a tail gets the tailed character, a human drawing `human`.
TEST(CliTest, AnArtistsOwnTemplateIsKeptFoundByNameAndChosenByTheDrawing) {
  testing::TempDir dir;
  dir.Write("tail.json", TailedRestText());
  dir.Write("stand.json", HumanText());
  const fs::path own = dir.path() / "user-data" / "keysketch" / "templates";
  const Output made = Keysketch(dir, "template from-drawing tail.json --name lizard");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  EXPECT_THAT(made.out, HasSubstr("to " + (own / "lizard.json").string()));
  EXPECT_TRUE(fs::exists(own / "lizard.prior.json"));
  const Output listed = Keysketch(dir, "template list");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_THAT(listed.out, HasSubstr("yours, in " + own.string() + ":\n  lizard (17 joints)\n"));
  // Chosen from the drawing: the tailed drawing fits no bundled template, and the human one fits `human` first.
  const Output tailed = Keysketch(dir, "reconstruct tail.json -o tail-poses.json");
  ASSERT_EQ(tailed.exit_code, 0) << tailed.err;
  EXPECT_THAT(tailed.out, HasSubstr("tail.json: template lizard, "));
  const Output human = Keysketch(dir, "reconstruct stand.json -o stand-poses.json");
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_THAT(human.out, HasSubstr("stand.json: template human, "));
  // By name, as a bundled one is; the poses file names it, and export finds it again.
  EXPECT_EQ(Keysketch(dir, "poses -t lizard tail.json").exit_code, 0);
  const Output exported = Keysketch(dir, "export tail-poses.json -o tail.bvh");
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_THAT(ReadText((dir.path() / "tail.bvh").string()), HasSubstr("JOINT extra_2"));
  // A bundled name would hide the artist's template: refused. A broken one of theirs is left out with a warning.
  ExpectOneLineError(Keysketch(dir, "template from-drawing stand.json --name human"),
                     {"--name: `human` is a bundled template's name"});
  // The artist's template is their character: made again from another drawing only with --force.
  const std::string lizard = ReadText((own / "lizard.json").string());
  ExpectOneLineError(Keysketch(dir, "template from-drawing stand.json --name lizard"),
                     {"--name: `lizard` is already one of your templates", "pass --force"});
  EXPECT_EQ(ReadText((own / "lizard.json").string()), lizard);
  ExpectOneLineError(Keysketch(dir, "template from-drawing stand.json -o my.v2.json"),
                     {"my.v2.json: the template is named by the file, and 'my.v2' is not a template name", "--name"});
  ExpectOneLineError(Keysketch(dir, "template from-drawing stand.json -o mine.txt"),
                     {"mine.txt: not a name for a template file, which is JSON (.json)"});
  dir.Write("user-data/keysketch/templates/broken.json", "{");
  const Output warned = Keysketch(dir, "reconstruct tail.json -o tail-poses-2.json");
  ASSERT_EQ(warned.exit_code, 0) << warned.err;
  EXPECT_THAT(warned.err, HasSubstr("keysketch: warning: " + (own / "broken.json").string()));
  EXPECT_THAT(warned.out, HasSubstr("tail.json: template lizard, "));
  // Without the artist's folder the tailed drawing fits nothing, and says which templates were tried.
  fs::remove_all(own);
  const Output none = Keysketch(dir, "reconstruct tail.json -o tail-poses-3.json");
  EXPECT_NE(none.exit_code, 0);
  EXPECT_THAT(none.err, HasSubstr("fit none of the templates (human, quadruped, stick)"));
}

TEST(CliTest, TemplateFromARestDrawingThatFitsNoTemplateSaysWhere) {
  testing::TempDir dir;
  const Skeleton stick = testing::LoadBundled("stick");
  dir.Write("stick.json", RestDrawingText(stick, 300));
  const Output made = Keysketch(dir, "template from-drawing stick.json -o mine.json --name my-stick");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  EXPECT_THAT(made.out, HasSubstr("`my-stick` (11 joints, from `stick`)"));
  // A joint in the middle of the body line: no template has it, with or without any of the figure's limbs.
  auto joints = kHumanJoints;
  auto bones = kHumanBones;
  joints.emplace_back(500, 330);
  bones[0] = {0, 15};
  bones.emplace_back(15, 1);
  dir.Write("long-back.json", FigureText(joints, bones));
  const Output misfit = Keysketch(dir, "template from-drawing long-back.json -o long-back-out.json");
  ExpectOneLineError(misfit, {"the drawings fit no template", "long-back.json: "});
  EXPECT_FALSE(fs::exists(dir.path() / "long-back-out.json"));
}

// Issue 16, item 5: a tree beyond every template's, `human` with a tail of two bones: `human`'s template with the
// tail's bones added, drawn as long as in the drawing, with no limits, saying so; and it poses the drawing.
TEST(CliTest, TemplateFromARestDrawingWithATailAddsItsBones) {
  testing::TempDir dir;
  dir.Write("tail.json", TailedRestText());
  const Output o = Keysketch(dir, "template from-drawing tail.json -o tailed.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("`tailed` (17 joints, from `human`)"));
  EXPECT_THAT(o.out, HasSubstr("2 bones beyond `human`'s tree (extra_1 from pelvis, extra_2 from extra_1): no joint "
                               "limits"));
  Result<Skeleton> tailed = io::LoadSkeleton((dir.path() / "tailed.json").string(), KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(tailed) << tailed.error();
  const Skeleton human = testing::LoadBundled("human");
  ASSERT_EQ(tailed->bone_count(), human.bone_count() + 2);
  const int tail = tailed->FindBone("extra_1"), tip = tailed->FindBone("extra_2");
  ASSERT_GE(tail, 0);
  ASSERT_GE(tip, 0);
  EXPECT_EQ(tailed->bones[tail].parent_joint, tailed->FindJoint("pelvis"));
  EXPECT_EQ(tailed->bones[tip].parent_joint, tailed->bones[tail].child_joint);
  // Lengths in the drawing's proportions: the spine is drawn 150 px, the tail 50 and 40.
  const double spine = tailed->bones[tailed->FindBone("spine")].rest_length;
  EXPECT_NEAR(tailed->bones[tail].rest_length / spine, 50.0 / 150, 1e-9);
  EXPECT_NEAR(tailed->bones[tip].rest_length / spine, 40.0 / 150, 1e-9);
  // Its rest direction as drawn: down and to the character's left (the drawing's right).
  EXPECT_NEAR(tailed->rest_pose.direction[tip].x(), 0.8, 1e-9);
  EXPECT_NEAR(tailed->rest_pose.direction[tip].y(), -0.6, 1e-9);
  EXPECT_NEAR(tailed->rest_pose.direction[tip].z(), 0, 1e-9);
  // No limit reads a tail bone; `human`'s limits are all there.
  EXPECT_EQ(tailed->limits.size(), human.limits.size());
  for (const JointLimit& limit : tailed->limits) {
    for (int b : LimitScope(*tailed, limit)) EXPECT_NE(tailed->bones[b].name.rfind("extra_", 0), 0u) << limit.name;
  }
  // Its prior reads back, and the drawing poses on it.
  ASSERT_TRUE(fs::exists(dir.path() / "tailed.prior.json"));
  const Output posed = Keysketch(dir, "poses --json -t tailed.json tail.json");
  ASSERT_EQ(posed.exit_code, 0) << posed.err;
  EXPECT_TRUE(json::parse(posed.out)["bones"].contains("extra_2")) << posed.out;
}

TEST(CliTest, PinnedBone) {
  testing::TempDir dir;
  dir.Write("stand.json", HumanText());
  const Output o = Keysketch(dir, "poses --json stand.json --pin l_thigh=away");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["pinned"], json({{"l_thigh", "away"}}));
  EXPECT_EQ(j["bones"]["l_thigh"], "away");
}

TEST(CliTest, Help) {
  testing::TempDir dir;
  const Output app = Keysketch(dir, "--help");
  EXPECT_EQ(app.exit_code, 0);
  EXPECT_THAT(app.err, IsEmpty());
  EXPECT_THAT(app.out, HasSubstr("2D stick-figure drawings into 3D poses"));
  EXPECT_THAT(app.out, HasSubstr("poses"));
  EXPECT_THAT(app.out, HasSubstr("reconstruct"));

  const Output poses = Keysketch(dir, "poses --help");
  EXPECT_EQ(poses.exit_code, 0);
  EXPECT_THAT(poses.err, IsEmpty());
  EXPECT_THAT(poses.out, HasSubstr("One drawn keyframe"));
  EXPECT_THAT(poses.out, HasSubstr("how many poses pass the joint limits"));
  for (const char* option :
       {"figure", "--template", "--scale", "--lengths", "--drawing-error", "--margin", "--pin", "--json"}) {
    EXPECT_THAT(poses.out, HasSubstr(option)) << option;
  }

  const Output reconstruct = Keysketch(dir, "reconstruct --help");
  EXPECT_EQ(reconstruct.exit_code, 0);
  EXPECT_THAT(reconstruct.err, IsEmpty());
  EXPECT_THAT(reconstruct.out, HasSubstr("A sequence of drawn keyframes"));
  EXPECT_THAT(reconstruct.out, HasSubstr("poses file"));
  for (const char* option :
       {"figures", "--template", "--scale", "--lengths", "--choices", "--output", "--flips", "--quiet"}) {
    EXPECT_THAT(reconstruct.out, HasSubstr(option)) << option;
  }
}

// One bad input: a file written to the temp folder (none when `file` is empty) beside the good stand.json, the
// arguments, and what the error line must contain besides "keysketch: ".
struct BadInput {
  const char* name;
  std::string file;
  std::string text;
  std::string args;
  std::vector<std::string> parts;
};

std::vector<BadInput> BadInputs() {
  auto joints = kHumanJoints;
  auto bones = kHumanBones;
  std::vector<BadInput> cases;
  cases.push_back({"malformed JSON",
                   "malformed.json",
                   "{\"keysketch_figure\": 1,\n \"joints\": [[0, 0],, ]}",
                   "poses malformed.json",
                   {"malformed.json:2:20: not valid JSON: syntax error"}});
  cases.push_back({"missing field",
                   "nobones.json",
                   R"({"keysketch_figure": 1, "joints": [[0, 0], [1, 1]]})",
                   "poses nobones.json",
                   {"nobones.json: /bones: missing"}});
  cases.push_back({"unknown field",
                   "typo.json",
                   R"({"keysketch_figure": 1, "joints": [], "bone": []})",
                   "poses typo.json",
                   {"typo.json: /bone: unknown field"}});
  {
    std::string text = HumanText();
    text.replace(text.find("555"), 3, "1e999");
    cases.push_back({"non-finite number",
                     "infinite.json",
                     text,
                     "poses infinite.json",
                     {"infinite.json:", ": number 1e999 is out of range (not a finite number)"}});
  }
  {
    std::string text = HumanText();
    text.replace(text.find("555"), 3, "NaN");
    cases.push_back({"NaN", "nan.json", text, "poses nan.json", {"nan.json:", ": not valid JSON: syntax error"}});
  }
  {
    auto j = joints;
    j[8] = j[5];
    cases.push_back({"duplicate joint",
                     "duplicate.json",
                     FigureText(j, bones),
                     "poses duplicate.json",
                     {"duplicate.json: /joints/8: duplicate of joint 5 at (555.0, 400.0)"}});
  }
  {
    auto b = bones;
    b[4] = {5, 5};
    cases.push_back({"zero-length bone",
                     "zero.json",
                     FigureText(joints, b),
                     "poses zero.json",
                     {"zero.json: /bones/4: zero-length bone: it joins joint 5 to itself"}});
  }
  {
    auto b = bones;
    b[4] = {4, 1};  // l_elbow to the neck instead of to l_wrist: a loop neck, l_shoulder, l_elbow
    cases.push_back({"cycle",
                     "cycle.json",
                     FigureText(joints, b),
                     "poses cycle.json",
                     {"cycle.json: /bones/4: bone 4-1 closes a cycle; a stick figure is a tree"}});
  }
  {
    auto b = bones;
    b.erase(b.begin() + 8);  // no l_pelvis: the left leg apart
    cases.push_back({"two pieces",
                     "pieces.json",
                     FigureText(joints, b),
                     "poses pieces.json",
                     {"pieces.json: /bones: the figure is in 2 separate pieces; every joint must be joined"}});
  }
  {
    // Without the right knee and ankle: 13 joints and 12 bones.
    auto j = joints;
    j.resize(13);
    auto b = bones;
    b.resize(12);
    cases.push_back({"13 joints",
                     "thirteen.json",
                     FigureText(j, b),
                     "poses -t human thirteen.json",
                     {"thirteen.json: found 13 joints, template `human` has 15"}});
    // With the template chosen from the drawing: none fits, and the closest says where the drawing differs.
    cases.push_back({"13 joints, template auto",
                     "thirteen.json",
                     FigureText(j, b),
                     "poses thirteen.json",
                     {"the drawings fit none of the templates (human, quadruped, stick); the closest, `human`: "
                      "thirteen.json: the limb ending in the ankle has 1 joint; template `human`'s has 3: hip, knee "
                      "and ankle"}});
  }
  {
    // 15 joints in one chain: a tree, but not the human's.
    std::vector<std::pair<int, int>> chain;
    for (int i = 0; i < 14; ++i) chain.emplace_back(i, i + 1);
    cases.push_back({"no template match",
                     "chain.json",
                     FigureText(joints, chain),
                     "poses -t human chain.json",
                     {"chain.json: its bones do not match template `human`"}});
    cases.push_back({"no template match, template auto",
                     "chain.json",
                     FigureText(joints, chain),
                     "poses chain.json",
                     {"the closest, `human`: chain.json: the figure does not branch yet"}});
  }
  cases.push_back({"file that does not exist", "", "", "poses absent.json", {"absent.json: cannot open the file"}});
  cases.push_back({"folder", "", "", "poses .", {".: is a folder, not a file"}});
  cases.push_back(
      {"unknown template name",
       "",
       "",
       "poses -t robot stand.json",
       {std::string("unknown template 'robot' (no ") + KEYSKETCH_TEMPLATE_DIR + "/robot.json, nor one of yours in ",
        "user-data/keysketch/templates)"}});
  {
    json human = json::parse(ReadText(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json"));
    human["colour"] = "red";
    cases.push_back({"template file with an unknown field",
                     "colour.json",
                     human.dump(1),
                     "poses -t colour.json stand.json",
                     {"colour.json: /colour: unknown field"}});
  }
  cases.push_back({"bad --scale",
                   "",
                   "",
                   "poses stand.json --scale big",
                   {"--scale: 'big' is not auto, taylor, robust or a positive number"}});
  cases.push_back({"zero --scale", "", "", "poses stand.json --scale 0", {"--scale: '0'"}});
  cases.push_back({"bad --pin direction",
                   "",
                   "",
                   "poses stand.json --pin l_forearm=up",
                   {"--pin 'l_forearm=up': expected BONE=toward or BONE=away with a bone of template `human`"}});
  cases.push_back({"bad --pin bone", "", "", "poses stand.json --pin l_arm=toward", {"--pin 'l_arm=toward'"}});
  cases.push_back({"bad --lengths file",
                   "",
                   "",
                   "poses stand.json --lengths rest.json",
                   {"--lengths: rest.json: cannot open the file"}});
  cases.push_back(
      {"--margin out of range", "", "", "poses stand.json --margin 100", {"--margin", "(see keysketch poses --help)"}});
  cases.push_back({"no figure", "", "", "poses", {"figure is required"}});
  cases.push_back({"no subcommand", "", "", "", {"give a command: poses, export, reconstruct"}});
  // Issue 13, items 5-7: numbers out of range, keys given twice, and what a message may quote.
  {
    std::string text = HumanText();
    text.replace(text.find("555.0"), 5, "1e308");
    cases.push_back({"drawn coordinate out of range",
                     "far.json",
                     text,
                     "poses far.json",
                     {"far.json: /joints/5/0: 1e+308 is out of range: a drawn coordinate (pixels) is at most 1e+08"}});
  }
  {
    json human = json::parse(ReadText(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json"));
    human["bones"][3]["length"] = 1e308;
    cases.push_back({"template bone length out of range",
                     "long.json",
                     human.dump(1),
                     "poses -t long.json stand.json",
                     {"long.json: /bones/3/length: length 1e+308 is out of range: bone lengths are 1e-06 to 1e+06"}});
  }
  cases.push_back({"--scale out of range",
                   "",
                   "",
                   "poses stand.json --scale 1e-300",
                   {"--scale: 1e-300 pixels per template unit is out of range (1e-06 to 1e+12)"}});
  cases.push_back({"key given twice",
                   "twice.json",
                   "{\"keysketch_figure\": 1,\n \"joints\": [],\n  \"joints\": [[0, 0]], \"bones\": []}",
                   "poses twice.json",
                   {"twice.json:3:3: key \"joints\" appears twice in one object"}});
  cases.push_back({"pin given twice",
                   "pins.json",
                   R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 0, "pins": {"neck": "away", )"
                   R"("neck": "toward"}}]})",
                   "reconstruct stand.json --choices pins.json",
                   {"pins.json:1:81: key \"neck\" appears twice in one object"}});
  {
    // A number of a million digits: the message quotes 60 characters of it.
    std::string text = HumanText();
    text.replace(text.find("555"), 3, "1" + std::string(1'000'000, '0'));
    cases.push_back({"a million digits",
                     "digits.json",
                     text,
                     "poses digits.json",
                     {": number 1" + std::string(59, '0') + "… is out of range (not a finite number)"}});
  }
  cases.push_back({"bad figure in a sequence",
                   "nobones.json",
                   R"({"keysketch_figure": 1, "joints": []})",
                   "reconstruct nobones.json",
                   {"nobones.json: /bones: missing"}});
  cases.push_back({"bad choices file",
                   "choices.json",
                   R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 0, "pins": {"neck": "up"}}]})",
                   "reconstruct stand.json --choices choices.json",
                   {"choices.json: /keyframes/0/pins/neck: expected \"toward\" or \"away\", not \"up\""}});
  return cases;
}

TEST(CliTest, EachBadInputGivesOneLine) {
  for (const BadInput& c : BadInputs()) {
    SCOPED_TRACE(c.name);
    testing::TempDir dir;
    dir.Write("stand.json", HumanText());
    if (!c.file.empty()) dir.Write(c.file, c.text);
    const Output o = Keysketch(dir, c.args);
    ExpectOneLineError(o, c.parts);
    EXPECT_LT(o.err.size(), 400u);  // what is quoted of the file is cut short
  }
}

TEST(CliTest, ChoicesFileErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 0, "pins": {"tail": "away"}}]})",
       "choices.json: /keyframes/0/pins/tail: unknown bone 'tail'"},
      {R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 2}]})",
       "choices.json: /keyframes/0/keyframe: keyframe 2 does not exist (there are 2)"},
      {R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 1}, {"keyframe": 1}]})",
       "choices.json: /keyframes/1/keyframe: keyframe 1 appears twice"},
      {R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 0, "labels": ["head"]}]})",
       "choices.json: /keyframes/0/labels: 1 labels; template `human` has 15 joints"},
      {R"({"keysketch_choices": 1, "template": "quadruped", "keyframes": []})",
       "choices.json: /template: choices for template `quadruped`, not `human`"},
      {"{\"keysketch_choices\": 1,", "choices.json:1:25: not valid JSON"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    testing::TempDir dir;
    dir.Write("a.json", HumanText());
    dir.Write("b.json", RaisedArmText());
    dir.Write("choices.json", text);
    ExpectOneLineError(Keysketch(dir, "reconstruct a.json b.json --choices choices.json"), {message});
  }
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  ExpectOneLineError(Keysketch(dir, "reconstruct a.json --choices none.json"), {"none.json: cannot open the file"});
}

TEST(CliTest, ReconstructWritesOneKeyframePerFigure) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("b.json", RaisedArmText());
  dir.Write("c.json", HumanText());
  dir.Write(
      "choices.json",
      R"({"keysketch_choices": 1, "template": "human", "keyframes": [{"keyframe": 1, "pins": {"neck": "away"}}]})");
  const Output o = Keysketch(dir, "reconstruct a.json b.json c.json --choices choices.json -o out.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, IsEmpty());
  EXPECT_THAT(o.out, HasSubstr("a.json: template human"));
  EXPECT_THAT(o.out, HasSubstr("b.json: template human"));
  EXPECT_THAT(o.out, HasSubstr("wrote 3 keyframes to out.json"));
  EXPECT_FALSE(fs::exists(dir / "out.json.tmp"));
  const json poses = json::parse(ReadText(dir / "out.json"));
  EXPECT_EQ(poses["keysketch_poses"], 1);
  EXPECT_EQ(poses["template"], "human");
  ASSERT_EQ(poses["keyframes"].size(), 3u);
  EXPECT_EQ(poses["keyframes"][0]["figure"], "a.json");
  EXPECT_EQ(poses["keyframes"][1]["figure"], "b.json");
  EXPECT_EQ(poses["keyframes"][2]["figure"], "c.json");
  EXPECT_EQ(poses["keyframes"][1]["pinned"], json({{"neck", "away"}}));
  EXPECT_EQ(poses["keyframes"][1]["bones"]["neck"], "away");
  for (const json& key : poses["keyframes"]) EXPECT_EQ(key["joints"].size(), 15u);
  // Only the figures, the choices and the poses file are in the folder.
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir.path())) files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"a.json", "b.json", "c.json", "choices.json", "out.json"}));
}

// The tables `reconstruct` prints show the joints it wrote: the optimized ones, not the chosen poses'.
TEST(CliTest, ReconstructPrintsTheOptimizedJointsItWrites) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("b.json", RaisedArmText());
  const Output o = Keysketch(dir, "reconstruct a.json b.json -o out.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const json poses = json::parse(ReadText(dir / "out.json"));
  ASSERT_TRUE(poses["optimization"]["converged"].get<bool>());
  // Each keyframe's table: rows "bone points depth joint X Y Z", after the figure's header line.
  int rows = 0;
  double moved = 0;  // the largest difference between a written joint and its unoptimized place
  for (size_t k = 0; k < 2; ++k) {
    const std::string name = k == 0 ? "a.json" : "b.json";
    const size_t header = o.out.find(name + ": template human");
    ASSERT_NE(header, std::string::npos) << o.out;
    EXPECT_NE(o.out.find("after the optimization", header), std::string::npos);
    std::istringstream table(o.out.substr(header));
    std::string line;
    const json& key = poses["keyframes"][k];
    while (std::getline(table, line)) {
      std::istringstream row(line);
      std::string bone, points, joint;
      double depth, x, y, z;
      if (!(row >> bone >> points >> depth >> joint >> x >> y >> z) || !key["joints"].contains(joint)) continue;
      const json& written = key["joints"][joint];
      const json& chosen = key["joints_unoptimized"][joint];
      EXPECT_NEAR(x, written[0].get<double>(), 6e-4) << name << " " << joint;
      EXPECT_NEAR(y, written[1].get<double>(), 6e-4) << name << " " << joint;
      EXPECT_NEAR(z, written[2].get<double>(), 6e-4) << name << " " << joint;
      for (int c = 0; c < 3; ++c) moved = std::max(moved, std::abs(written[c].get<double>() - chosen[c].get<double>()));
      ++rows;
      if (rows == 14 * static_cast<int>(k + 1)) break;
    }
  }
  EXPECT_EQ(rows, 28);
  EXPECT_GT(moved, 0.005);  // the optimization moved some joint visibly: the check above tells them apart
}

TEST(CliTest, ReconstructToStdout) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  const Output o = Keysketch(dir, "reconstruct a.json -o -");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const json poses = json::parse(o.out);  // nothing but the poses file
  EXPECT_EQ(poses["keyframes"].size(), 1u);
  const Output quiet = Keysketch(dir, "reconstruct -q a.json -o out.json");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_THAT(quiet.out, IsEmpty());
  EXPECT_TRUE(fs::exists(dir / "out.json"));
}

TEST(CliTest, UnwritableOutputLeavesNoFile) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  // Into a folder that does not exist.
  ExpectOneLineError(Keysketch(dir, "reconstruct -q a.json -o nowhere/out.json"),
                     {"nowhere/out.json: the folder nowhere does not exist"});
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
  // Onto a folder: refused before any work, saying so (the rename would fail with "Device or resource busy").
  fs::create_directory(dir / "taken");
  ExpectOneLineError(Keysketch(dir, "reconstruct -q a.json -o taken"), {"taken: is a folder; give a file name"});
  EXPECT_TRUE(fs::is_directory(dir / "taken"));
  EXPECT_TRUE(fs::is_empty(dir / "taken"));
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"a.json", "taken"}));  // no temporary left
}

TEST(CliTest, KeyframesOverTheLimitAreRefusedBeforeAnyIsRead) {
  // keysketch/core/limits.h: kMaxKeyframes = 10000. The 10001st figure is named; none is read (they do not exist).
  testing::TempDir dir;
  std::string args = "reconstruct -q -o out.json";
  for (int k = 0; k < 10'000; ++k) args += " f" + std::to_string(k) + ".json";
  // At the limit the count passes and the first file is read.
  ExpectOneLineError(Keysketch(dir, args), {"f0.json: cannot open the file"});
  args += " f10000.json";
  ExpectOneLineError(Keysketch(dir, args), {"f10000.json: keyframe 10001 is over the limit of 10000 keyframes"});
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(CliTest, FailedWriteKeepsTheOldFile) {
  // A file size limit of 1 KiB (SIGXFSZ ignored, so write fails with EFBIG as on a full disk): the poses file does
  // not fit, the old one stays whole and the temporary is removed.
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("out.json", "old");
  ExpectOneLineError(
      Keysketch(dir, "reconstruct -q a.json -o out.json", "bash -c 'trap \"\" XFSZ; ulimit -f 1; exec \"$0\" \"$@\"'"),
      {"out.json: cannot write the file (File too large)"});
  EXPECT_EQ(ReadText(dir / "out.json"), "old");
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"a.json", "out.json"}));
}

// Issue 13: the temporary was the fixed name OUT.tmp, opened with O_CREAT | O_TRUNC, so a link planted there made
// the write overwrite the file it named. Now the temporary is new for every write and nothing planted is followed.
TEST(CliTest, LinkPlantedAtTheOldTemporaryNameIsNotFollowed) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("victim.txt", "precious");
  fs::create_symlink(dir / "victim.txt", dir / "out.json.tmp");
  fs::create_symlink(dir / "victim.txt", dir / ".out.json.tmp");
  const Output o = Keysketch(dir, "reconstruct -q a.json -o out.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(ReadText(dir / "victim.txt"), "precious");
  EXPECT_EQ(json::parse(ReadText(dir / "out.json"))["keyframes"].size(), 1u);
  EXPECT_TRUE(fs::is_symlink(dir / "out.json.tmp"));
  EXPECT_EQ(Listing(dir),
            (std::vector<std::string>{".out.json.tmp", "a.json", "out.json", "out.json.tmp", "victim.txt"}));
}

// The temporary is made 0600; the file written gets the old file's permissions, or a new file's under the umask.
TEST(CliTest, OutputKeepsItsPermissions) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("old.json", "old");
  fs::permissions(dir / "old.json", fs::perms(0640));
  ASSERT_EQ(Keysketch(dir, "reconstruct -q a.json -o old.json").exit_code, 0);
  EXPECT_EQ(fs::status(dir / "old.json").permissions(), fs::perms(0640));
  ASSERT_EQ(Keysketch(dir, "reconstruct -q a.json -o new.json", "bash -c 'umask 027; exec \"$0\" \"$@\"'").exit_code,
            0);
  EXPECT_EQ(fs::status(dir / "new.json").permissions(), fs::perms(0640));
  ASSERT_EQ(Keysketch(dir, "reconstruct -q a.json -o new2.json", "bash -c 'umask 022; exec \"$0\" \"$@\"'").exit_code,
            0);
  EXPECT_EQ(fs::status(dir / "new2.json").permissions(), fs::perms(0644));
}

// "prlimit --as=BYTES --" to cap a run's memory, or nothing under AddressSanitizer, which reserves terabytes of
// address space for its shadow memory and cannot start under a cap.
std::string AddressSpaceCap(long long bytes) {
#if defined(__SANITIZE_ADDRESS__)
  (void)bytes;
  return "";
#else
  return "prlimit --as=" + std::to_string(bytes) + " --";
#endif
}

// Every reader is bounded, but memory can still run out: std::bad_alloc is one line and status 2, not an abort.
TEST(CliTest, OutOfMemoryIsOneLine) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "no address-space cap under AddressSanitizer";
#endif
  testing::TempDir dir;
  json figure = json::parse(HumanText());
  figure["source"] = std::string(60'000'000, 'x');  // within the 64 MiB a JSON file may have
  dir.Write("big.json", figure.dump());
  // keysketch starts in about 60 MB of address space and reads and parses this file in 300 MB; measured, 150 to
  // 250 MB end in bad_alloc while it runs (under 150, reading the file is refused with its own message).
  const Output o = Keysketch(dir, "poses big.json", AddressSpaceCap(200'000'000));
  if (o.exit_code == 127 && o.err.find("error while loading shared libraries") != std::string::npos) {
    GTEST_SKIP() << "200 MB of address space are too few to start keysketch here: " << o.err;
  }
  ExpectOneLineError(o, {"keysketch: out of memory while running `keysketch poses`"});
}

// Issue 13: `scan /dev/zero` grew past 6 GB and a FIFO blocked forever. Each is refused before it is opened; the
// timeout and the address-space cap only keep a regression from taking the machine with it.
TEST(CliTest, DevicesAndPipesAreRefusedUnread) {
  testing::TempDir dir;
  dir.Write("stand.json", HumanText());
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir / "fifo.png").c_str(), 0600), 0);
  const std::string bounded = "timeout 20 " + AddressSpaceCap(4'000'000'000);
  ExpectOneLineError(Keysketch(dir, "scan /dev/zero", bounded), {"/dev/zero: is a device, not a file"});
  ExpectOneLineError(Keysketch(dir, "scan fifo.png -o out.json", bounded), {"fifo.png: is a pipe (FIFO), not a file"});
  ExpectOneLineError(Keysketch(dir, "poses fifo.json", bounded), {"fifo.json: is a pipe (FIFO), not a file"});
  ExpectOneLineError(Keysketch(dir, "reconstruct stand.json fifo.png -o out.json", bounded),
                     {"fifo.png: is a pipe (FIFO), not a file"});
  ExpectOneLineError(Keysketch(dir, "poses stand.json -t /dev/zero", bounded), {"/dev/zero: is a device, not a file"});
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

// Issue 13: a write error on standard output was ignored (`reconstruct ... -o - > /dev/full` exited 0). What a
// command prints must arrive; when it cannot, one line and status 2.
TEST(CliTest, WriteErrorsOnStandardOutputAreReported) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  for (const std::string command :
       {"reconstruct a.json -o -", "reconstruct a.json -o out.json", "poses a.json", "poses --json a.json"}) {
    SCOPED_TRACE(command);
    const Output full = Keysketch(dir, command + " >/dev/full");
    EXPECT_EQ(full.exit_code, 2);
    EXPECT_EQ(full.err, "keysketch: cannot write to standard output (No space left on device)\n");
    const Output closed = Keysketch(dir, command + " >&-");
    EXPECT_EQ(closed.exit_code, 2);
    EXPECT_EQ(closed.err, "keysketch: cannot write to standard output (Bad file descriptor)\n");
  }
  // scan -o - and eval print too (eval on one clip of the shared motion capture, when it is there).
  const std::string page = std::string(KEYSKETCH_SOURCE_DIR) + "/examples/scans/a4-ballpoint.jpg";
  std::vector<std::string> more = {"scan " + Quoted(page) + " -o -"};
  const std::string mocap = std::string(KEYSKETCH_SHARED_DATA_DIR) + "/mocap";
  if (fs::is_directory(mocap)) more.push_back("eval " + Quoted(mocap) + " --max-clips 1 --keyframes 4 -q");
  for (const std::string& command : more) {
    SCOPED_TRACE(command);
    const Output full = Keysketch(dir, command + " >/dev/full");
    EXPECT_EQ(full.exit_code, 2);
    EXPECT_EQ(full.err, "keysketch: cannot write to standard output (No space left on device)\n");
  }
  // With stdout closed, the poses file opened for writing must not become descriptor 1 and take the tables.
  const Output quiet = Keysketch(dir, "reconstruct -q a.json -o out.json >&-");
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;  // nothing to print, nothing lost
  EXPECT_EQ(json::parse(ReadText(dir / "out.json"))["keyframes"].size(), 1u);
  const Output tables = Keysketch(dir, "reconstruct a.json -o tables.json >&-");
  EXPECT_EQ(tables.exit_code, 2);
  EXPECT_EQ(json::parse(ReadText(dir / "tables.json"))["keyframes"].size(), 1u);
}

// A name with control bytes is printed escaped on standard output as in messages: it cannot drive the terminal.
TEST(CliTest, ControlBytesInANameAreEscapedOnStandardOutput) {
  testing::TempDir dir;
  dir.Write("a\x1b[31m.json", HumanText());
  const Output o = Keysketch(dir, "poses 'a\x1b[31m.json'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("a\\x1b[31m.json: template human"));
  EXPECT_EQ(o.out.find('\x1b'), std::string::npos);
}

// A command line the parser refuses exits 2 like every other bad input (README), not with the parser's own codes
// (105, 106, 109), and names what is wrong in words.
TEST(CliTest, UsageErrorsExitWithTwo) {
  testing::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bogus", "'bogus' is not a command; the commands are poses, export, reconstruct"},
      {"", "give a command"},
      {"reconstruct --fps 0 a.json", "--fps: Value 0 not in range 1 to 1000"},
      {"reconstruct --fps nan a.json", "--fps: Value nan not in range 1 to 1000"},  // NaN is below no bound
      {"poses a.json --drawing-error nan", "--drawing-error: Value nan not in range 0 to 0.5"},
      {"poses", "figure is required"},
  };
  for (const auto& [command, message] : cases) {
    SCOPED_TRACE(command);
    const Output o = Keysketch(dir, command);
    EXPECT_EQ(o.exit_code, 2);
    ExpectOneLineError(o, {message});
  }
}

// Issue 13: `reconstruct a.json b.json -o a.json` replaced a drawing with the poses. Every input of every command
// that writes is refused as its output, also through a link; nothing is read or written.
TEST(CliTest, AnOutputThatIsAnInputIsRefused) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("b.json", RaisedArmText());
  dir.Write("choices.json", R"({"keysketch_choices": 1, "keyframes": []})");
  dir.Write("human.json", ReadText(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json"));
  dir.Write("prior.json", "{}");
  dir.Write("page.png", "not really a page");
  dir.Write("poses.bvh", "{}");
  dir.Write("clip.bvh", "HIERARCHY");
  fs::create_symlink("a.json", dir / "link.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"reconstruct a.json b.json -o a.json", "a.json: is also an input; writing it would replace what is read"},
      {"reconstruct a.json b.json -o b.json --force", "b.json: is also an input"},
      {"reconstruct a.json -o link.json", "link.json: is also an input (a.json)"},
      {"reconstruct ./a.json -o a.json", "a.json: is also an input (./a.json)"},
      {"reconstruct a.json --choices choices.json -o choices.json", "choices.json: is also an input"},
      {"reconstruct a.json --lengths b.json -o b.json", "b.json: is also an input"},
      {"reconstruct a.json -t human.json --prior none -o human.json", "human.json: is also an input"},
      {"reconstruct a.json --prior prior.json -o prior.json", "prior.json: is also an input"},
      {"reconstruct page.png -o page.png", "page.png: is also an input"},
      {"scan page.png -o page.png", "page.png: is also an input"},
      {"scan page.png --debug page.png", "page.png: is also an input"},
      {"scan page.png -t human.json -o human.json", "human.json: is also an input"},
      {"export poses.bvh -t human -o poses.bvh", "poses.bvh: is also an input"},
      {"fit-prior clip.bvh -o clip.bvh", "clip.bvh: is also an input"},
      {"eval clip.bvh --json clip.bvh", "clip.bvh: is also an input"},
      {"eval clip.bvh --json report.txt --markdown ./report.txt", "report.txt: given for both --json and --markdown"},
  };
  std::vector<std::pair<std::string, std::string>> before;
  for (const std::string& name : Listing(dir)) before.emplace_back(name, ReadText(dir / name));
  for (const auto& [command, message] : cases) {
    SCOPED_TRACE(command);
    ExpectOneLineError(Keysketch(dir, command), {message});
  }
  std::vector<std::pair<std::string, std::string>> after;
  for (const std::string& name : Listing(dir)) after.emplace_back(name, ReadText(dir / name));
  EXPECT_EQ(after, before);  // every file as it was, and no new one
}

// A read-only output (no write bit, so also as root) is not replaced without --force; with it, it is, and keeps
// its mode.
TEST(CliTest, AReadOnlyOutputNeedsForce) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  dir.Write("out.json", "old");
  fs::permissions(dir / "out.json", fs::perms(0444));
  ExpectOneLineError(Keysketch(dir, "reconstruct -q a.json -o out.json"),
                     {"out.json: is read-only; pass --force to replace it"});
  EXPECT_EQ(ReadText(dir / "out.json"), "old");
  const Output forced = Keysketch(dir, "reconstruct -q a.json -o out.json --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(json::parse(ReadText(dir / "out.json"))["keyframes"].size(), 1u);
  EXPECT_EQ(fs::status(dir / "out.json").permissions(), fs::perms(0444));
  // The same helper guards every command that writes.
  dir.Write("anim.bvh", "old");
  fs::permissions(dir / "anim.bvh", fs::perms(0444));
  ExpectOneLineError(Keysketch(dir, "export out.json -o anim.bvh"), {"anim.bvh: is read-only; pass --force"});
  EXPECT_EQ(ReadText(dir / "anim.bvh"), "old");
  ASSERT_EQ(Keysketch(dir, "export out.json -q -o anim.bvh --force").exit_code, 0);
  EXPECT_THAT(ReadText(dir / "anim.bvh"), StartsWith("HIERARCHY"));
}

// Issue 13: a poses joint at 1e308 made `export` write "-nan" into a BVH with exit status 0. Refused where it
// stands, and no file is written.
TEST(CliTest, APosesJointOutOfRangeIsNotExported) {
  testing::TempDir dir;
  dir.Write("a.json", HumanText());
  ASSERT_EQ(Keysketch(dir, "reconstruct -q a.json -o poses.json").exit_code, 0);
  json poses = json::parse(ReadText(dir / "poses.json"));
  poses["keyframes"][0]["joints"]["head"][1] = 1e308;
  dir.Write("far.json", poses.dump(1));
  for (const char* animation : {"anim.bvh", "anim.glb"}) {
    ExpectOneLineError(Keysketch(dir, std::string("export far.json -o ") + animation),
                       {"far.json: /keyframes/0/joints/head/1: 1e+308 is out of range: a joint coordinate (template "
                        "units) is at most 1e+15 from 0"});
    EXPECT_FALSE(fs::exists(dir / animation));
  }
}

// The prior as shipped is scored with --prior shipped or a file, for clips it was not fitted on; the default
// leave-one-out fits one per clip on the other clips, which for one clip alone leaves nothing to learn from.
TEST(CliTest, EvalScoresTheShippedPriorOrAGivenOne) {
  const std::string mocap = std::string(KEYSKETCH_SHARED_DATA_DIR) + "/mocap";
  if (!fs::is_directory(mocap)) GTEST_SKIP() << "no shared motion capture in " << mocap;
  testing::TempDir dir;
  const std::string eval = "eval " + Quoted(mocap) + " --max-clips 1 --keyframes 4 -q ";
  auto table = [&](const std::string& prior) {
    const Output o = Keysketch(dir, eval + prior);
    EXPECT_EQ(o.exit_code, 0) << o.err;
    const size_t all = o.out.find("| **all** |");
    if (all == std::string::npos) return std::string();
    const std::string row = o.out.substr(all, o.out.find('\n', all) - all);
    return row.substr(0, row.rfind('|', row.size() - 2));  // without the last cell, the time per keyframe
  };
  const std::string shipped = table("--prior shipped");
  ASSERT_THAT(shipped, StartsWith("| **all** | 32 |"));
  EXPECT_EQ(table("--prior " + Quoted(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.prior.json")), shipped);
  EXPECT_EQ(table(""), table("--prior leave-one-out"));
  EXPECT_NE(table(""), shipped);
  EXPECT_EQ(table("--preferences paper"), table("--preferences both"));  // leave-one-out of one clip: no prior
  ExpectOneLineError(Keysketch(dir, eval + "--prior shipped --preferences paper"),
                     {"--prior shipped: --preferences paper ranks without a prior; use both or prior"});
  ExpectOneLineError(Keysketch(dir, eval + "--prior missing.json"), {"--prior: missing.json: cannot open the file"});
  ExpectOneLineError(Keysketch(dir, eval + "--prior shipped -t quadruped"),
                     {"--prior shipped: template `quadruped` ships no prior"});
  // The prior given is an input: a report is never written over it.
  dir.Write("mine.prior.json", ReadText(fs::path(KEYSKETCH_TEMPLATE_DIR) / "human.prior.json"));
  ExpectOneLineError(Keysketch(dir, eval + "--prior mine.prior.json --json mine.prior.json"),
                     {"mine.prior.json: is also an input"});
}

}  // namespace
}  // namespace keysketch
