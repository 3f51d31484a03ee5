// Template files: ParseTemplate and BuildSkeleton refuse each kind of bad template with one message naming the
// file, the JSON pointer and the reason; the bundled templates load, and every limit in them cites its source.
#include "keysketch/io/template_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "keysketch/core/skeleton_builder.h"
#include "keysketch/io/data_folder.h"
#include "temp_dir.h"

namespace keysketch::io {
namespace {

using nlohmann::json;
using ::testing::StartsWith;

// A small valid template: a trunk with a head and two legs, one frame, a swing limit on the legs (mirrored), a
// hinge on the head.
json Tiny() {
  return json::parse(R"({
    "keysketch_template": 1,
    "name": "tiny",
    "joints": ["root", "top", "head", "l_foot", "r_foot"],
    "root": "root",
    "bones": [
      {"name": "trunk",  "parent": "root", "child": "top",    "length": 1.0},
      {"name": "neck",   "parent": "top",  "child": "head",   "length": 0.3},
      {"name": "l_leg",  "parent": "root", "child": "l_foot", "length": 0.8},
      {"name": "r_leg",  "parent": "root", "child": "r_foot", "length": 0.8}
    ],
    "pairs": [["l_foot", "r_foot"]],
    "frames": [{"name": "body", "up": ["root", "top"], "lateral": ["r_foot", "l_foot"]}],
    "limits": [
      {"type": "swing", "joint": "hip", "bones": ["l_leg", "r_leg"], "frame": "body",
       "ranges": [[10, -90, 90], [90, -60, 60]], "source": "made up"},
      {"type": "hinge", "joint": "neck", "bones": ["neck"], "flexion": [0, 90], "source": "made up"}
    ]
  })");
}

// ParseTemplate, then BuildSkeleton, of `j` as "t.json": the first failure's message, or "" when both succeed.
std::string ErrorOf(const json& j) {
  Result<RawTemplate> raw = ParseTemplate(j.dump(), "t.json");
  if (!raw) return raw.error();
  Result<Skeleton> skeleton = BuildSkeleton(*raw, "t.json");
  return skeleton ? "" : skeleton.error();
}

TEST(TemplateFileTest, TinyTemplateBuilds) {
  EXPECT_EQ(ErrorOf(Tiny()), "");
  Result<RawTemplate> raw = ParseTemplate(Tiny().dump(), "t.json");
  ASSERT_TRUE(raw.ok());
  Result<Skeleton> skeleton = BuildSkeleton(*raw, "t.json");
  ASSERT_TRUE(skeleton.ok()) << skeleton.error();
  EXPECT_EQ(skeleton->joint_count(), 5);
  EXPECT_EQ(skeleton->bone_count(), 4);
  EXPECT_EQ(skeleton->limits.size(), 3u);  // the swing once per leg, and the hinge
}

TEST(TemplateFileTest, MalformedJson) {
  // An unquoted name: the reader sees "t", expects "true", and stops at the "i" in column 11.
  EXPECT_THAT(ParseTemplate("{\"keysketch_template\": 1,\n \"name\": tiny}", "t.json").error(),
              StartsWith("t.json:2:11: not valid JSON: syntax error while parsing value - invalid literal"));
}

TEST(TemplateFileTest, WrongVersion) {
  json j = Tiny();
  j["keysketch_template"] = 3;
  EXPECT_EQ(ErrorOf(j), "t.json: /keysketch_template: version 3 is not supported (1 is)");
}

TEST(TemplateFileTest, UnknownTopLevelField) {
  json j = Tiny();
  j["limit"] = json::array();
  EXPECT_EQ(ErrorOf(j), "t.json: /limit: unknown field");
}

TEST(TemplateFileTest, UnknownFieldInABone) {
  json j = Tiny();
  j["bones"][1]["lenght"] = 0.3;
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/1/lenght: unknown field");
}

TEST(TemplateFileTest, UnknownFieldInALimit) {
  json j = Tiny();
  j["limits"][0]["rnages"] = j["limits"][0]["ranges"];
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/rnages: unknown field");
  // A field of another limit type is unknown too: a hinge has no ranges.
  j = Tiny();
  j["limits"][1]["ranges"] = json::array();
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/1/ranges: unknown field");
}

TEST(TemplateFileTest, UnknownFieldInAFrame) {
  json j = Tiny();
  j["frames"][0]["lateal"] = j["frames"][0]["lateral"];
  EXPECT_EQ(ErrorOf(j), "t.json: /frames/0/lateal: unknown field");
}

TEST(TemplateFileTest, MissingRoot) {
  json j = Tiny();
  j.erase("root");
  EXPECT_EQ(ErrorOf(j), "t.json: /root: missing");
}

TEST(TemplateFileTest, RootThatIsNotAJoint) {
  json j = Tiny();
  j["root"] = "pelvis";
  EXPECT_EQ(ErrorOf(j), "t.json: /root: unknown joint 'pelvis'");
}

TEST(TemplateFileTest, UnknownJointInABone) {
  json j = Tiny();
  j["bones"][1]["child"] = "skull";
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/1/child: unknown joint 'skull'");
  j = Tiny();
  j["bones"][2]["parent"] = "hip";
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/2/parent: unknown joint 'hip'");
}

TEST(TemplateFileTest, MissingFieldInABone) {
  json j = Tiny();
  j["bones"][3].erase("child");
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/3/child: missing");
}

TEST(TemplateFileTest, DuplicateJoint) {
  json j = Tiny();
  j["joints"][4] = "top";
  EXPECT_EQ(ErrorOf(j), "t.json: /joints/4: duplicate joint 'top'");
}

TEST(TemplateFileTest, DuplicateBoneName) {
  json j = Tiny();
  j["bones"][3]["name"] = "l_leg";
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/3/name: duplicate bone 'l_leg'");
}

TEST(TemplateFileTest, CycleApartFromTheRoot) {
  // top → head → l_foot → top: four bones for five joints, each joint a child once, yet a loop hangs apart from
  // the root.
  json j = Tiny();
  j["bones"] = json::parse(R"([
      {"name": "a", "parent": "root",   "child": "r_foot", "length": 1},
      {"name": "b", "parent": "top",    "child": "head",   "length": 1},
      {"name": "c", "parent": "head",   "child": "l_foot", "length": 1},
      {"name": "d", "parent": "l_foot", "child": "top",    "length": 1}])");
  j.erase("limits");
  EXPECT_EQ(ErrorOf(j),
            "t.json: /bones: joint 'top' is not connected to the root 'root' (the bones form a cycle or a separate "
            "piece)");
}

TEST(TemplateFileTest, JointWithTwoParents) {
  json j = Tiny();
  j["bones"][3]["child"] = "l_foot";
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/3/child: joint 'l_foot' is already the child of bone 'l_leg'");
}

TEST(TemplateFileTest, RootAsAChild) {
  json j = Tiny();
  j["bones"][1]["child"] = "root";
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/1/child: the root 'root' cannot be a child");
}

TEST(TemplateFileTest, BoneCountIsNotJointsMinusOne) {
  json j = Tiny();
  j["bones"].erase(3);
  j.erase("limits");
  EXPECT_EQ(ErrorOf(j), "t.json: /bones: 3 bones for 5 joints; a tree of 5 joints has 4");
  j = Tiny();
  j["bones"].push_back({{"name", "extra"}, {"parent", "head"}, {"child", "top"}, {"length", 1}});
  EXPECT_EQ(ErrorOf(j), "t.json: /bones: 5 bones for 5 joints; a tree of 5 joints has 4");
}

TEST(TemplateFileTest, NonPositiveLength) {
  json j = Tiny();
  j["bones"][1]["length"] = 0;
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/1/length: length must be a positive finite number");
  j["bones"][1]["length"] = -0.3;
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/1/length: length must be a positive finite number");
  j["bones"][1]["length"] = "0.3";
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/1/length: expected a number");
}

TEST(TemplateFileTest, HalfTheBonesWithLengths) {
  json j = Tiny();
  j["bones"][2].erase("length");
  j["bones"][3].erase("length");
  EXPECT_EQ(ErrorOf(j), "t.json: /bones/2/length: missing: give every bone a length, or none");
  // None at all is fine: lengths then come from the drawings.
  for (json& bone : j["bones"]) bone.erase("length");
  EXPECT_EQ(ErrorOf(j), "");
}

TEST(TemplateFileTest, UnknownLimitType) {
  json j = Tiny();
  j["limits"][1]["type"] = "ball";
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/1/type: unknown limit type 'ball' (swing, hinge, twist or angle)");
  // BuildSkeleton says the same of a RawTemplate made in code.
  Result<RawTemplate> raw = ParseTemplate(Tiny().dump(), "t.json");
  ASSERT_TRUE(raw.ok());
  raw->limits[1].type = "ball";
  EXPECT_EQ(BuildSkeleton(*raw, "code").error(),
            "code: /limits/1/type: unknown limit type 'ball' (swing, hinge, twist or angle)");
}

TEST(TemplateFileTest, UnknownBoneInALimit) {
  json j = Tiny();
  j["limits"][0]["bones"][1] = "r_thigh";
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/bones/1: unknown bone 'r_thigh'");
}

TEST(TemplateFileTest, UnknownFrameInALimit) {
  json j = Tiny();
  j["limits"][0]["frame"] = "chest";
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/frame: unknown frame 'chest'");
  j["limits"][0].erase("frame");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/frame: a frame is required");
}

TEST(TemplateFileTest, UnknownJointInAFrame) {
  json j = Tiny();
  j["frames"][0]["lateral"][1] = "l_hand";
  EXPECT_EQ(ErrorOf(j), "t.json: /frames/0/lateral/1: unknown joint 'l_hand'");
}

TEST(TemplateFileTest, SwingRangesUnsorted) {
  json j = Tiny();
  j["limits"][0]["ranges"] = json::parse("[[90, -60, 60], [10, -90, 90]]");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/ranges/1/0: rows must be sorted by polar angle");
  j["limits"][0]["ranges"] = json::parse("[[10, -60, 60], [10, -90, 90]]");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/ranges/1/0: rows must be sorted by polar angle");
}

TEST(TemplateFileTest, SwingRowWithMinAboveMax) {
  json j = Tiny();
  j["limits"][0]["ranges"][1] = json::parse("[90, 60, -60]");
  EXPECT_EQ(ErrorOf(j),
            "t.json: /limits/0/ranges/1: azimuth min must not exceed max, and they may span at most 360 degrees");
}

TEST(TemplateFileTest, SwingRowOfTheWrongSize) {
  json j = Tiny();
  j["limits"][0]["ranges"][1] = json::parse("[90, -60]");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/0/ranges/1: expected 3 numbers");
}

TEST(TemplateFileTest, HingeWithMinAboveMax) {
  json j = Tiny();
  j["limits"][1]["flexion"] = json::parse("[90, 0]");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/1/flexion: min must be less than max");
  j["limits"][1]["flexion"] = json::parse("[0, 190]");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/1/flexion: must lie within [0, 180] degrees");
}

TEST(TemplateFileTest, AngleAndTwistRanges) {
  json j = Tiny();
  j["limits"].push_back(json::parse(
      R"({"type": "angle", "joint": "legs", "a": ["root", "l_foot"], "b": ["root", "r_foot"], "range": [120, 30]})"));
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/2/range: min must be less than max");
  j["limits"][2]["range"] = json::parse("[30, 120]");
  j["limits"][2]["b"] = json::parse(R"(["root", "root"])");
  EXPECT_EQ(ErrorOf(j), "t.json: /limits/2/b: a vector needs two different joints");
}

TEST(TemplateFileTest, PairWithTheSameJointTwice) {
  json j = Tiny();
  j["pairs"][0] = json::parse(R"(["l_foot", "l_foot"])");
  EXPECT_EQ(ErrorOf(j), "t.json: /pairs/0: a joint cannot be its own left/right partner");
}

TEST(TemplateFileTest, JointInTwoPairs) {
  json j = Tiny();
  j["pairs"].push_back(json::parse(R"(["head", "r_foot"])"));
  EXPECT_EQ(ErrorOf(j), "t.json: /pairs/1: joint already in another left/right pair");
}

TEST(TemplateFileTest, ReadTemplateNamesThePath) {
  testing::TempDir dir;
  json j = Tiny();
  j["colour"] = "red";
  const std::string path = dir.Write("bad.json", j.dump(2));
  EXPECT_EQ(ReadTemplate(path).error(), path + ": /colour: unknown field");
  EXPECT_EQ(LoadSkeleton(path, "unused").error(), path + ": /colour: unknown field");
  EXPECT_EQ(ReadTemplate(dir / "none.json").error(), dir / "none.json" + ": cannot open the file");
  // BuildSkeleton's messages name the path too.
  j = Tiny();
  j["pairs"][0][1] = "l_foot";
  const std::string pair = dir.Write("pair.json", j.dump(2));
  EXPECT_EQ(LoadSkeleton(pair, "unused").error(), pair + ": /pairs/0: a joint cannot be its own left/right partner");
}

// One rule for a template file rather than a name, in any case: the project reader, the app and --template agree.
TEST(TemplateFileTest, ATemplateFileNameEndsInJsonInAnyCase) {
  EXPECT_TRUE(IsTemplateFileName("hero.json"));
  EXPECT_TRUE(IsTemplateFileName("characters/HERO.JSON"));
  EXPECT_FALSE(IsTemplateFileName("hero"));
  EXPECT_FALSE(IsTemplateFileName("hero.json.bak"));
  EXPECT_FALSE(IsTemplateFileName(".json"));
  EXPECT_EQ(TemplateFilePath("Hero.JSON", KEYSKETCH_TEMPLATE_DIR), "Hero.JSON");  // a file, not a name
  EXPECT_EQ(PriorFilePath("Hero.JSON", KEYSKETCH_TEMPLATE_DIR), "Hero.prior.json");
}

TEST(TemplateFileTest, UnknownTemplateName) {
  EXPECT_EQ(LoadSkeleton("robot", KEYSKETCH_TEMPLATE_DIR).error(),
            std::string("unknown template 'robot' (no ") + KEYSKETCH_TEMPLATE_DIR +
                "/robot.json, nor one of yours in " + UserTemplateFolder() + ")");
}

TEST(TemplateFileTest, BundledTemplatesLoad) {
  for (const char* name : {"human", "quadruped"}) {
    Result<Skeleton> skeleton = LoadSkeleton(name, KEYSKETCH_TEMPLATE_DIR);
    ASSERT_TRUE(skeleton.ok()) << skeleton.error();
    EXPECT_EQ(skeleton->name, name);
    EXPECT_EQ(skeleton->bone_count(), skeleton->joint_count() - 1);
    EXPECT_TRUE(skeleton->HasRestLengths()) << name;
    EXPECT_FALSE(skeleton->limits.empty()) << name;
  }
}

TEST(TemplateFileTest, HumanHasTheFifteenRequiredJoints) {
  Result<Skeleton> human = LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(human.ok()) << human.error();
  EXPECT_EQ(human->joint_count(), 15);
  for (const char* joint : {"head", "neck", "pelvis", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_wrist",
                            "r_wrist", "l_hip", "r_hip", "l_knee", "r_knee", "l_ankle", "r_ankle"}) {
    EXPECT_GE(human->FindJoint(joint), 0) << joint;
  }
}

TEST(TemplateFileTest, EveryBundledLimitCitesASource) {
  for (const char* name : {"human", "quadruped"}) {
    const std::string path = std::string(KEYSKETCH_TEMPLATE_DIR) + "/" + name + ".json";
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    std::stringstream text;
    text << in.rdbuf();
    const json j = json::parse(text.str());
    ASSERT_TRUE(j.contains("limits") && j["limits"].is_array() && !j["limits"].empty()) << path;
    for (size_t l = 0; l < j["limits"].size(); ++l) {
      const json& limit = j["limits"][l];
      ASSERT_TRUE(limit.contains("source")) << path << ": /limits/" << l << " has no source";
      ASSERT_TRUE(limit["source"].is_string()) << path << ": /limits/" << l;
      EXPECT_FALSE(limit["source"].get<std::string>().empty()) << path << ": /limits/" << l << " has an empty source";
    }
  }
}

}  // namespace
}  // namespace keysketch::io
