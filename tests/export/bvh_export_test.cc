#include "keysketch/io/bvh_export.h"

#include <gtest/gtest.h>

#include <random>

#include "export_matchers.h"
#include "keysketch/animate/inbetween.h"
#include "keysketch/io/bvh.h"
#include "mocap_fixture.h"
#include "synthetic.h"

namespace keysketch::io {
namespace {

using testing::MaxDistance;

// Joint positions (template order) of a read-back clip's frame.
std::vector<Eigen::Vector3d> ReadBack(const BvhClip& clip, const std::vector<std::string>& names, int frame) {
  const std::vector<Eigen::Vector3d> all = BvhWorldPositions(clip, frame);
  std::vector<Eigen::Vector3d> out;
  for (const std::string& name : names) {
    for (size_t j = 0; j < clip.joints.size(); ++j) {
      if (clip.joints[j].name == name) out.push_back(all[j]);
    }
  }
  return out;
}

// Exports, reads the text back with the project's BVH reader, and returns the largest joint position error over
// every frame, as a fraction of the figure's height.
double RoundTripError(const animate::Animation& a) {
  const std::string text = AnimationToBvh(a);
  Result<BvhClip> clip = ParseBvh(text, "export.bvh");
  EXPECT_TRUE(clip) << clip.error();
  if (!clip) return INFINITY;
  EXPECT_EQ(clip->frame_count(), a.key_frames.back() - a.key_frames.front() + 1);
  EXPECT_DOUBLE_EQ(clip->frame_time_s, 1 / a.fps);
  const std::vector<std::string> names = BvhJointNames(a);
  double worst = 0;
  for (int i = 0; i < clip->frame_count(); ++i) {
    const auto expected = JointPositions(a.skeleton, animate::SampleAnimation(a, a.key_frames.front() + i));
    worst = std::max(worst, MaxDistance(ReadBack(*clip, names, i), expected));
  }
  return worst / a.FigureHeight();
}

TEST(BvhExportTest, RoundTripThroughTheProjectsReader) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(11);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 5; ++k) keys.push_back(testing::RandomStandingHuman(s, &random, 2.5));
  for (animate::RootPath path : {animate::RootPath::kLinear, animate::RootPath::kSpline}) {
    animate::AnimationOptions options;
    options.root_path = path;
    options.fps = 30;
    options.key_frames = {3, 10, 22, 23, 40};
    Result<animate::Animation> a = animate::MakeAnimation(s, keys, options);
    ASSERT_TRUE(a) << a.error();
    EXPECT_LT(RoundTripError(*a), 1e-9);
  }
}

TEST(BvhExportTest, StatesTheRotationOrderAndHasNoOffsetChannelsForFixedLengths) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(12);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 3; ++k) keys.push_back(testing::RandomStandingHuman(s, &random, 1.0));
  Result<animate::Animation> a = animate::MakeAnimation(s, keys, animate::AnimationOptions{});
  ASSERT_TRUE(a);
  const std::string text = AnimationToBvh(*a);
  EXPECT_NE(text.find("ROOT pelvis"), std::string::npos);
  EXPECT_NE(text.find("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"), std::string::npos);
  EXPECT_NE(text.find("JOINT l_upper_arm"), std::string::npos);
  EXPECT_EQ(text.find("CHANNELS 6", text.find("JOINT")), std::string::npos) << "only the root moves";
  EXPECT_NE(text.find("Frames: 25"), std::string::npos);
}

// Keyframes whose bone lengths differ (stretched bones, a squashy optimization): the offsets below those bones
// get position channels, leaves a JOINT of their own, and the positions still come back exactly.
TEST(BvhExportTest, VaryingBoneLengthsRoundTripExactly) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(13);
  std::uniform_real_distribution<double> stretch(0.8, 1.25);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 4; ++k) {
    auto joints = testing::RandomStandingHuman(s, &random, 2.0);
    std::vector<Eigen::Vector3d> stretched = joints;
    for (const Bone& b : s.bones) {
      stretched[b.child_joint] =
          stretched[b.parent_joint] + stretch(random) * (joints[b.child_joint] - joints[b.parent_joint]);
    }
    keys.push_back(stretched);
  }
  Result<animate::Animation> a = animate::MakeAnimation(s, keys, animate::AnimationOptions{});
  ASSERT_TRUE(a);
  const std::string text = AnimationToBvh(*a);
  EXPECT_NE(text.find("JOINT l_wrist"), std::string::npos);
  EXPECT_LT(RoundTripError(*a), 1e-9);
}

TEST(BvhExportTest, RealMotionRoundTrips) {
  const Skeleton s = testing::LoadBundled("human");
  std::string why;
  const auto clips = testing::LoadSharedMocap(s, 9, &why);
  if (clips.empty()) GTEST_SKIP() << why;
  double worst = 0;
  for (const auto& clip : clips) {
    Result<animate::Animation> a = animate::MakeAnimation(s, clip.frames, animate::AnimationOptions{});
    ASSERT_TRUE(a) << a.error();
    worst = std::max(worst, RoundTripError(*a));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(BvhExportTest, QuadrupedRoundTrips) {
  const Skeleton s = testing::LoadBundled("quadruped");
  std::mt19937 random(14);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 3; ++k) keys.push_back(testing::RandomPose(s, testing::RestLengths(s), &random, 1.0));
  Result<animate::Animation> a = animate::MakeAnimation(s, keys, animate::AnimationOptions{});
  ASSERT_TRUE(a);
  EXPECT_LT(RoundTripError(*a), 1e-9);
}

}  // namespace
}  // namespace keysketch::io
