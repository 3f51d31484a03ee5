#include "keysketch/label/template_choice.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "synthetic.h"

namespace keysketch {
namespace {

using ::testing::HasSubstr;

class TemplateChoice : public ::testing::Test {
 protected:
  Skeleton human_ = testing::LoadBundled("human");
  Skeleton stick_ = testing::LoadBundled("stick");
  Skeleton quadruped_ = testing::LoadBundled("quadruped");
  std::vector<const Skeleton*> all_ = {&human_, &quadruped_, &stick_};
  std::mt19937 random_{7};

  Figure DrawRandom(const Skeleton& skeleton) {
    return testing::Draw(skeleton, testing::RandomPose(skeleton, testing::RestLengths(skeleton), &random_, 1.0), 200);
  }
};

TEST_F(TemplateChoice, PicksTheTemplateEachFigureWasDrawnFrom) {
  for (const Skeleton* drawn : all_) {
    for (int trial = 0; trial < 5; ++trial) {
      Result<int> chosen = ChooseTemplate(all_, {DrawRandom(*drawn), DrawRandom(*drawn)}, {"a", "b"});
      ASSERT_TRUE(chosen.ok()) << chosen.error();
      EXPECT_EQ(all_[*chosen]->name, drawn->name);
    }
  }
}

TEST_F(TemplateChoice, EveryFigureMustFit) {
  // A stick figure beside a human: neither template fits both, and the message says which figure fails each.
  Result<int> chosen = ChooseTemplate({&human_, &stick_}, {DrawRandom(stick_), DrawRandom(human_)}, {"key 1", "key 2"});
  ASSERT_FALSE(chosen.ok());
  EXPECT_THAT(chosen.error(), HasSubstr("fit no template"));
  EXPECT_THAT(chosen.error(), HasSubstr("human: key 1: "));
  EXPECT_THAT(chosen.error(), HasSubstr("stick: key 2: "));
  EXPECT_EQ(chosen.error().find('{'), std::string::npos) << "no JSON in a message a person reads";
}

TEST_F(TemplateChoice, AStickFigureMissingAForearmSaysWhereItDiffers) {
  Figure figure = DrawRandom(stick_);
  // Drop the left wrist (joint 4) and its bone: the left arm has one joint, the template's two.
  const int wrist = stick_.FindJoint("l_wrist");
  Figure cut;
  std::vector<int> renumber(figure.joints_px.size(), -1);
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    if (static_cast<int>(j) == wrist) continue;
    renumber[j] = static_cast<int>(cut.joints_px.size());
    cut.joints_px.push_back(figure.joints_px[j]);
  }
  for (const auto& [a, b] : figure.bones) {
    if (a != wrist && b != wrist) cut.bones.emplace_back(renumber[a], renumber[b]);
  }
  figure = cut;
  Result<int> chosen = ChooseTemplate({&human_, &stick_}, {figure}, {"sketch.json"});
  ASSERT_FALSE(chosen.ok());
  EXPECT_THAT(chosen.error(), HasSubstr("stick: sketch.json: "));
  EXPECT_THAT(chosen.error(), HasSubstr("elbow"));
}

TEST_F(TemplateChoice, WithNoFigureTheFirstTemplate) {
  Result<int> chosen = ChooseTemplate(all_, {}, {});
  ASSERT_TRUE(chosen.ok());
  EXPECT_EQ(*chosen, 0);
}

}  // namespace
}  // namespace keysketch
