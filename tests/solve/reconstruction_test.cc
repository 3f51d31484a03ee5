#include "keysketch/solve/reconstruction.h"

#include <gtest/gtest.h>

#include <random>

#include "matchers.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::LoadBundled;
using testing::PreservesBoneLengths;
using testing::ProjectsOnto;
using testing::RestLengths;

TEST(ReconstructionTest, EveryCandidateProjectsOntoItsDrawingAndKeepsItsLengths) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(1);
  std::uniform_int_distribution<uint32_t> pose(0, (1u << human.bone_count()) - 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Figure f = testing::Draw(human, testing::RandomPose(human, RestLengths(human), &random, M_PI), 250);
    Result<Reconstruction> r = Reconstruct(human, f.joints_px, RestLengths(human), {ScaleMode::kGiven, 250});
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_TRUE(r->StretchedBones().empty());
    for (int k = 0; k < 20; ++k) {
      const uint32_t bits = pose(random);
      BoneSigns signs(human.bone_count());
      for (int b = 0; b < human.bone_count(); ++b) signs[b] = bits >> b & 1;
      const std::vector<Eigen::Vector3d> joints = JointPositions(*r, human, signs);
      EXPECT_TRUE(ProjectsOnto(joints, f.joints_px, r->scale, 1e-9));
      EXPECT_TRUE(PreservesBoneLengths(human, joints, RestLengths(human), 1e-9));
    }
  }
}

TEST(ReconstructionTest, TrueSignsGiveBackTheTruePose) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(2);
  const auto truth = testing::RandomPose(human, RestLengths(human), &random, M_PI);
  const Figure f = testing::Draw(human, truth, 250, {0, 0});
  Result<Reconstruction> r = Reconstruct(human, f.joints_px, RestLengths(human), {ScaleMode::kGiven, 250});
  ASSERT_TRUE(r.ok());
  const auto joints = JointPositions(*r, human, testing::TrueSigns(human, truth));
  for (int j = 0; j < human.joint_count(); ++j) {
    EXPECT_LT((joints[j] - (truth[j] - Eigen::Vector3d(0, 0, truth[human.root_joint].z()))).norm(), 1e-9);
  }
}

TEST(ReconstructionTest, BonesDrawnTooLongAreStretchedInThePlane) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(3);
  const Figure f = testing::Draw(human, testing::RandomPose(human, RestLengths(human), &random, 0.3), 200);
  std::vector<double> lengths = RestLengths(human);
  const int thigh = human.FindBone("l_thigh");
  const double drawn =
      (f.joints_px[human.bones[thigh].child_joint] - f.joints_px[human.bones[thigh].parent_joint]).norm();
  lengths[thigh] = 0.8 * drawn / 200;
  Result<Reconstruction> r = Reconstruct(human, f.joints_px, lengths, {ScaleMode::kGiven, 200});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->StretchedBones(), std::vector<int>{thigh});
  EXPECT_EQ(r->depth_offset[thigh], 0);
  EXPECT_NEAR(r->length[thigh], drawn / 200, 1e-12);
  const auto joints = JointPositions(*r, human, BoneSigns(human.bone_count(), true));
  EXPECT_TRUE(ProjectsOnto(joints, f.joints_px, 200));
  EXPECT_TRUE(PreservesBoneLengths(human, joints, r->length));
}

TEST(ReconstructionTest, TaylorScaleIsTheLargestRatioAndRobustScaleIgnoresOneOutlier) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(4);
  const Figure f = testing::Draw(human, testing::RandomPose(human, RestLengths(human), &random, 0.4), 200);
  std::vector<double> lengths = RestLengths(human);
  double largest = 0;
  for (int b = 0; b < human.bone_count(); ++b) {
    const Bone& bone = human.bones[b];
    largest = std::max(largest, (f.joints_px[bone.child_joint] - f.joints_px[bone.parent_joint]).norm() / lengths[b]);
  }
  Result<Reconstruction> taylor = Reconstruct(human, f.joints_px, lengths, {ScaleMode::kTaylor});
  ASSERT_TRUE(taylor.ok());
  EXPECT_NEAR(taylor->scale, largest, 1e-9);
  EXPECT_TRUE(taylor->StretchedBones().empty());  // by construction nothing is longer than s·l
  // One bone drawn 60% too long drags Taylor's scale up; the robust scale stays near the true 200.
  Figure long_arm = f;
  const int wrist = human.FindJoint("l_wrist"), elbow = human.FindJoint("l_elbow");
  long_arm.joints_px[wrist] = f.joints_px[elbow] + 1.6 * (f.joints_px[wrist] - f.joints_px[elbow]);
  Result<Reconstruction> t2 = Reconstruct(human, long_arm.joints_px, lengths, {ScaleMode::kTaylor});
  Result<Reconstruction> robust = Reconstruct(human, long_arm.joints_px, lengths, {ScaleMode::kRobust});
  ASSERT_TRUE(t2.ok() && robust.ok());
  const double forearm_ratio =
      (long_arm.joints_px[wrist] - long_arm.joints_px[elbow]).norm() / lengths[human.FindBone("l_forearm")];
  EXPECT_NEAR(t2->scale, std::max(largest, forearm_ratio), 1e-9);
  EXPECT_GT(t2->scale, robust->scale);
  EXPECT_LT(std::abs(robust->scale - 200), 0.25 * 200) << robust->scale;
}

TEST(ReconstructionTest, RejectsBadInput) {
  const Skeleton human = LoadBundled("human");
  std::vector<Eigen::Vector2d> joints(human.joint_count(), Eigen::Vector2d::Zero());
  std::vector<double> lengths = RestLengths(human);
  Result<Reconstruction> r = Reconstruct(human, joints, lengths, {ScaleMode::kGiven, -1});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "scale must be a positive finite number");
  r = Reconstruct(human, joints, lengths, {ScaleMode::kTaylor});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "reconstruct: the drawing has no extent to scale");
  lengths[human.FindBone("l_upper_arm")] = 0;
  r = Reconstruct(human, joints, lengths, {ScaleMode::kGiven, 1});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "reconstruct: bone 'l_upper_arm' has no positive length");
}

TEST(ReconstructionTest, LengthsFromDrawings) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(5);
  std::vector<std::vector<Eigen::Vector2d>> keys;
  for (int k = 0; k < 5; ++k) {
    keys.push_back(testing::Draw(human, testing::RandomPose(human, RestLengths(human), &random, M_PI), 100).joints_px);
  }
  const std::vector<double> longest = LengthsFromLongestDrawn(human, keys);
  for (int b = 0; b < human.bone_count(); ++b) {
    double expected = 0;
    for (const auto& k : keys)
      expected = std::max(expected, (k[human.bones[b].child_joint] - k[human.bones[b].parent_joint]).norm());
    EXPECT_DOUBLE_EQ(longest[b], expected);
    EXPECT_LE(longest[b], 100 * human.bones[b].rest_length + 1e-9);  // foreshortening only shortens
  }
}

}  // namespace
}  // namespace keysketch
