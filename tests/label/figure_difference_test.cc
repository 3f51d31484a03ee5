#include "keysketch/label/figure_difference.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "keysketch/label/labeling.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

// The stick figure people draw by habit: arms from the neck, both legs from one hip point, no collar bones.
// 0 head, 1 neck, 2 pelvis, 3/4 elbows, 5/6 wrists, 7/8 knees, 9/10 ankles.
Figure HabitStickFigure() {
  Figure f;
  f.joints_px = {{500, 100}, {500, 180}, {500, 400}, {430, 260}, {570, 260}, {400, 340},
                 {600, 340}, {460, 520}, {540, 520}, {450, 650}, {550, 650}};
  f.bones = {{1, 0}, {1, 2}, {1, 3}, {3, 5}, {1, 4}, {4, 6}, {2, 7}, {7, 9}, {2, 8}, {8, 10}};
  return f;
}

TEST(CompareWithTemplate, TheTemplateItselfHasNoDifference) {
  const Skeleton human = testing::LoadBundled("human");
  std::mt19937 random(1);
  const Figure figure = testing::Draw(human, testing::RandomStandingHuman(human, &random, 0.3), 300);
  EXPECT_TRUE(CompareWithTemplate(human, figure).empty());
  ASSERT_TRUE(EnumerateLabelings(human, figure, "f").ok());
}

TEST(CompareWithTemplate, AHabitStickFigureSaysWhichLimbsAreShort) {
  const Skeleton human = testing::LoadBundled("human");
  const std::vector<FigureDifference> d = CompareWithTemplate(human, HabitStickFigure());
  ASSERT_EQ(d.size(), 2u);
  std::vector<std::string> messages = {d[0].message, d[1].message};
  EXPECT_THAT(
      messages,
      UnorderedElementsAre(
          "the 2 limbs ending in the wrists have 2 joints each; template `human`'s have 3: shoulder, elbow and wrist",
          "the 2 limbs ending in the ankles have 2 joints each; template `human`'s have 3: hip, knee and ankle"));
  for (const FigureDifference& one : d) {
    if (one.message.find("wrist") != std::string::npos) {
      EXPECT_THAT(one.joints, UnorderedElementsAre(3, 4, 5, 6));  // the drawn elbows and wrists
      EXPECT_EQ(one.bones.size(), 4u);
    }
  }
}

TEST(CompareWithTemplate, OneLegShortIsNamed) {
  const Skeleton human = testing::LoadBundled("human");
  std::mt19937 random(2);
  Figure figure = testing::Draw(human, testing::RandomStandingHuman(human, &random, 0.3), 300);
  // Drop the left knee: the thigh and shin become one bone from the hip to the ankle.
  const int knee = human.FindJoint("l_knee"), hip = human.FindJoint("l_hip"), ankle = human.FindJoint("l_ankle");
  Figure cut;
  std::vector<int> index(figure.joints_px.size(), -1);
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    if (static_cast<int>(j) == knee) continue;
    index[j] = static_cast<int>(cut.joints_px.size());
    cut.joints_px.push_back(figure.joints_px[j]);
  }
  for (auto [a, b] : figure.bones) {
    if (a == knee || b == knee) continue;
    cut.bones.emplace_back(index[a], index[b]);
  }
  cut.bones.emplace_back(index[hip], index[ankle]);
  const std::vector<FigureDifference> d = CompareWithTemplate(human, cut);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].message, "the limb ending in the ankle has 2 joints; template `human`'s has 3: hip, knee and ankle");
  EXPECT_THAT(d[0].joints, UnorderedElementsAre(index[hip], index[ankle]));
}

TEST(CompareWithTemplate, APieceNotJoinedIsMarked) {
  const Skeleton human = testing::LoadBundled("human");
  Figure f = HabitStickFigure();
  f.joints_px.push_back({800, 800});
  f.joints_px.push_back({850, 900});
  f.bones.emplace_back(11, 12);
  const std::vector<FigureDifference> d = CompareWithTemplate(human, f);
  ASSERT_GE(d.size(), 1u);
  EXPECT_THAT(d[0].message, HasSubstr("this stroke is not joined to the figure"));
  EXPECT_THAT(d[0].joints, UnorderedElementsAre(11, 12));
  EXPECT_THAT(d[0].bones, ElementsAre(10));
}

TEST(CompareWithTemplate, NoMessageQuotesAFileOrAJsonPlace) {
  const Skeleton human = testing::LoadBundled("human"), quadruped = testing::LoadBundled("quadruped");
  std::mt19937 random(3);
  const Figure person = testing::Draw(human, testing::RandomStandingHuman(human, &random, 0.3), 300);
  for (const auto& [skeleton, figure] : {std::pair{&quadruped, person}, std::pair{&human, HabitStickFigure()}}) {
    const std::vector<FigureDifference> d = CompareWithTemplate(*skeleton, figure);
    ASSERT_FALSE(d.empty());
    for (const FigureDifference& one : d) {
      EXPECT_EQ(one.message.find('/'), std::string::npos) << one.message;
      EXPECT_EQ(one.message.find(".json"), std::string::npos) << one.message;
    }
  }
}

}  // namespace
}  // namespace keysketch
