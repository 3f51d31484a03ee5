// Choices files: each kind of bad choice is refused with one message naming the file, the JSON pointer and the
// reason; a valid file gives the right labelings and pins.
#include "keysketch/io/choices_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "synthetic.h"
#include "temp_dir.h"

namespace keysketch::io {
namespace {

using ::testing::StartsWith;

const Skeleton& Human() {
  static const Skeleton human = testing::LoadBundled("human");
  return human;
}

// The 15 joints of `human` in template order, as a JSON array.
std::string HumanLabels() {
  std::string labels = "[";
  for (int j = 0; j < Human().joint_count(); ++j) labels += (j ? ", \"" : "\"") + Human().joint_names[j] + "\"";
  return labels + "]";
}

std::string ChoicesText(const std::string& keyframes) {
  return R"({"keysketch_choices": 1, "template": "human", "keyframes": )" + keyframes + "}";
}

// The message ParseChoices gives for `text` as "c.json" with two keyframes; fails the test when it is accepted.
std::string ErrorOf(const std::string& text, int keyframes = 2) {
  Result<std::vector<KeyframeChoice>> choices = ParseChoices(text, "c.json", Human(), keyframes);
  EXPECT_FALSE(choices.ok()) << "accepted: " << text;
  return choices.error();
}

TEST(ChoicesFileTest, ValidFileGivesTheRightPins) {
  const std::string text = ChoicesText(R"([
      {"keyframe": 1, "pins": {"l_forearm": "toward", "r_shin": "away"}},
      {"keyframe": 0, "labels": )" + HumanLabels() +
                                       "}]");
  Result<std::vector<KeyframeChoice>> choices = ParseChoices(text, "c.json", Human(), 3);
  ASSERT_TRUE(choices.ok()) << choices.error();
  ASSERT_EQ(choices->size(), 3u);
  // Keyframe 0: the labels, no pins.
  ASSERT_TRUE((*choices)[0].labeling.has_value());
  Labeling identity(Human().joint_count());
  for (int j = 0; j < Human().joint_count(); ++j) identity[j] = j;
  EXPECT_EQ(*(*choices)[0].labeling, identity);
  EXPECT_TRUE((*choices)[0].pins.empty());
  // Keyframe 1: two pinned bones, every other bone free.
  const KeyframeChoice& one = (*choices)[1];
  EXPECT_FALSE(one.labeling.has_value());
  ASSERT_EQ(one.pins.size(), static_cast<size_t>(Human().bone_count()));
  for (int b = 0; b < Human().bone_count(); ++b) {
    const std::string& bone = Human().bones[b].name;
    const Pin expected = bone == "l_forearm" ? Pin::kToward : bone == "r_shin" ? Pin::kAway : Pin::kFree;
    EXPECT_EQ(one.pins[b], expected) << bone;
  }
  // Keyframe 2: not mentioned, no choices.
  EXPECT_FALSE((*choices)[2].labeling.has_value());
  EXPECT_TRUE((*choices)[2].pins.empty());
}

TEST(ChoicesFileTest, LabelsAreReadInFigureOrder) {
  // Figure joint 0 is the template's head, figure joint 2 its pelvis.
  std::string labels = HumanLabels();
  const std::string template_order = R"(["pelvis", "neck", "head")";
  ASSERT_EQ(labels.rfind(template_order, 0), 0u) << labels;
  labels.replace(0, template_order.size(), R"(["head", "neck", "pelvis")");
  Result<std::vector<KeyframeChoice>> choices =
      ParseChoices(ChoicesText(R"([{"keyframe": 0, "labels": )" + labels + "}]"), "c.json", Human(), 1);
  ASSERT_TRUE(choices.ok()) << choices.error();
  EXPECT_EQ((*(*choices)[0].labeling)[0], Human().FindJoint("head"));
  EXPECT_EQ((*(*choices)[0].labeling)[2], Human().FindJoint("pelvis"));
}

TEST(ChoicesFileTest, TurnAroundIsReadAndNotGivenWithLabels) {
  Result<std::vector<KeyframeChoice>> choices =
      ParseChoices(ChoicesText(R"([{"keyframe": 1, "turn_around": true}])"), "c.json", Human(), 3);
  ASSERT_TRUE(choices.ok()) << choices.error();
  EXPECT_FALSE((*choices)[0].turn_around);
  EXPECT_TRUE((*choices)[1].turn_around);
  EXPECT_FALSE((*choices)[1].labeling);
  EXPECT_THAT(ErrorOf(ChoicesText(R"([{"keyframe": 0, "turn_around": "yes"}])")),
              ::testing::HasSubstr("c.json: /keyframes/0/turn_around: "));
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "turn_around": true, "labels": )" + HumanLabels() + "}]")),
            "c.json: /keyframes/0/turn_around: given with labels, which already say which side is left");
}

TEST(ChoicesFileTest, MalformedJson) {
  EXPECT_THAT(ErrorOf("{\"keysketch_choices\": 1,\n \"keyframes\": [}"),
              StartsWith("c.json:2:16: not valid JSON: syntax error while parsing value - unexpected '}'"));
}

TEST(ChoicesFileTest, WrongVersionAndUnknownField) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_choices": 2, "keyframes": []})"),
            "c.json: /keysketch_choices: version 2 is not supported (1 is)");
  EXPECT_EQ(ErrorOf(R"({"keysketch_choices": 1, "keyframes": [], "pins": {}})"), "c.json: /pins: unknown field");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "pin": {}}])")), "c.json: /keyframes/0/pin: unknown field");
  EXPECT_EQ(ErrorOf(R"({"keysketch_choices": 1})"), "c.json: /keyframes: missing");
}

TEST(ChoicesFileTest, UnknownBoneInPins) {
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "pins": {"l_arm": "toward"}}])")),
            "c.json: /keyframes/0/pins/l_arm: unknown bone 'l_arm'");
}

TEST(ChoicesFileTest, BadDirection) {
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "pins": {"l_forearm": "up"}}])")),
            "c.json: /keyframes/0/pins/l_forearm: expected \"toward\" or \"away\", not \"up\"");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "pins": {"l_forearm": true}}])")),
            "c.json: /keyframes/0/pins/l_forearm: expected a string");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "pins": ["l_forearm"]}])")),
            "c.json: /keyframes/0/pins: expected an object");
}

TEST(ChoicesFileTest, KeyframeIndexOutOfRange) {
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 2}])")),
            "c.json: /keyframes/0/keyframe: keyframe 2 does not exist (there are 2)");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0}, {"keyframe": -1}])")),
            "c.json: /keyframes/1/keyframe: keyframe -1 does not exist (there are 2)");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 1.0}])")), "c.json: /keyframes/0/keyframe: expected an integer");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"pins": {}}])")), "c.json: /keyframes/0/keyframe: missing");
}

TEST(ChoicesFileTest, KeyframeListedTwice) {
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 1}, {"keyframe": 0}, {"keyframe": 1}])")),
            "c.json: /keyframes/2/keyframe: keyframe 1 appears twice");
}

TEST(ChoicesFileTest, WrongNumberOfLabels) {
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "labels": ["head", "neck"]}])")),
            "c.json: /keyframes/0/labels: 2 labels; template `human` has 15 joints");
}

TEST(ChoicesFileTest, UnknownJointInLabels) {
  std::string labels = HumanLabels();
  labels.replace(labels.find("\"l_elbow\""), 9, "\"l_elbo\"");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "labels": )" + labels + "}]")),
            "c.json: /keyframes/0/labels/4: unknown joint 'l_elbo'");
}

TEST(ChoicesFileTest, JointLabeledTwice) {
  std::string labels = HumanLabels();
  labels.replace(labels.find("\"l_elbow\""), 9, "\"head\"");
  EXPECT_EQ(ErrorOf(ChoicesText(R"([{"keyframe": 0, "labels": )" + labels + "}]")),
            "c.json: /keyframes/0/labels/4: joint 'head' is already the label of figure joint 2");
}

TEST(ChoicesFileTest, TemplateMismatch) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_choices": 1, "template": "quadruped", "keyframes": []})"),
            "c.json: /template: choices for template `quadruped`, not `human`");
}

TEST(ChoicesFileTest, ReadChoicesNamesThePath) {
  testing::TempDir dir;
  const std::string path = dir.Write("c.json", ChoicesText(R"([{"keyframe": 0, "pins": {"l_forearm": "up"}}])"));
  EXPECT_EQ(ReadChoices(path, Human(), 1).error(),
            path + ": /keyframes/0/pins/l_forearm: expected \"toward\" or \"away\", not \"up\"");
  EXPECT_EQ(ReadChoices(dir / "none.json", Human(), 1).error(), dir / "none.json" + ": cannot open the file");
  const std::string good = dir.Write("good.json", ChoicesText(R"([{"keyframe": 0, "pins": {"neck": "away"}}])"));
  Result<std::vector<KeyframeChoice>> choices = ReadChoices(good, Human(), 1);
  ASSERT_TRUE(choices.ok()) << choices.error();
  EXPECT_EQ((*choices)[0].pins[Human().FindBone("neck")], Pin::kAway);
}

}  // namespace
}  // namespace keysketch::io
