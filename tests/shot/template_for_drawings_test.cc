// Which template a project that follows its drawings moves to, and what moving drops.
#include "keysketch/shot/template_for_drawings.h"

#include <gtest/gtest.h>

#include <random>

#include "synthetic.h"

namespace keysketch {
namespace {

class TemplateForDrawingsTest : public ::testing::Test {
 protected:
  Skeleton human_ = testing::LoadBundled("human");
  Skeleton stick_ = testing::LoadBundled("stick");
  Skeleton quadruped_ = testing::LoadBundled("quadruped");
  std::vector<const Skeleton*> all_ = {&stick_, &quadruped_, &human_};  // any order: the choice sorts them
  std::mt19937 random_{11};

  io::ProjectKeyframe Drawn(const Skeleton& s, int frame) {
    io::ProjectKeyframe k;
    k.frame = frame;
    k.figure = testing::Draw(s, testing::RandomPose(s, testing::RestLengths(s), &random_, 1.0), 200);
    return k;
  }
};

TEST_F(TemplateForDrawingsTest, WholeFiguresDecide) {
  io::Project p;  // human, following the drawings
  EXPECT_EQ(TemplateForDrawings(p, all_), "human") << "no drawing: the project's own";
  p.keyframes.push_back(Drawn(stick_, 0));
  io::ProjectKeyframe half = Drawn(human_, 10);
  half.figure.bones.pop_back();  // in two pieces: still being drawn
  p.keyframes.push_back(half);
  EXPECT_EQ(TemplateForDrawings(p, all_), "stick");
  p.template_name = "stick";
  p.keyframes.push_back(Drawn(quadruped_, 20));
  EXPECT_EQ(TemplateForDrawings(p, all_), "stick") << "none fits both: the project's own, for the canvas to mark";
  p.keyframes.erase(p.keyframes.begin());
  EXPECT_EQ(TemplateForDrawings(p, all_), "quadruped");
}

TEST_F(TemplateForDrawingsTest, MovingDropsTheOldTemplatesLabelingsAndPins) {
  io::Project p;
  p.keyframes.push_back(Drawn(human_, 0));
  p.keyframes[0].labeling = Labeling(human_.joint_count());
  p.keyframes[0].pins.assign(human_.bone_count(), Pin::kToward);
  MoveToTemplate(&p, "human");
  EXPECT_TRUE(p.keyframes[0].labeling.has_value()) << "the same template: nothing moves";
  MoveToTemplate(&p, "stick");
  EXPECT_EQ(p.template_name, "stick");
  EXPECT_FALSE(p.keyframes[0].labeling.has_value());
  EXPECT_TRUE(p.keyframes[0].pins.empty());
}

}  // namespace
}  // namespace keysketch
