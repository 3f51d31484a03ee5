#include "keysketch/animate/inbetween.h"

#include <gtest/gtest.h>

#include <random>

#include "export_matchers.h"
#include "synthetic.h"

namespace keysketch::animate {
namespace {

using testing::AngleBetween;
using testing::SamePoints;

Animation Make(RootPath path, std::vector<int> frames, int seed = 1) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(seed);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (size_t k = 0; k < frames.size(); ++k) {
    auto joints = testing::RandomStandingHuman(s, &random, 1.5);
    for (auto& p : joints) p += Eigen::Vector3d(0.4 * k, 0.1 * (k % 2), -0.2 * k * k);
    keys.push_back(joints);
  }
  AnimationOptions options;
  options.key_frames = frames;
  options.root_path = path;
  Result<Animation> a = MakeAnimation(s, keys, options);
  EXPECT_TRUE(a) << a.error();
  return *a;
}

TEST(InbetweenTest, PassesThroughEveryKey) {
  for (RootPath path : {RootPath::kLinear, RootPath::kSpline}) {
    const Animation a = Make(path, {0, 12, 20, 45, 46});
    for (int k = 0; k < a.key_count(); ++k) {
      const AnimationPose p = SampleAnimation(a, a.key_frames[k]);
      EXPECT_TRUE(SamePoints(JointPositions(a.skeleton, p), JointPositions(a.skeleton, a.keys[k]), 1e-12));
    }
  }
}

TEST(InbetweenTest, LocalRotationsAreSlerped) {
  const Animation a = Make(RootPath::kLinear, {0, 10});
  for (double t : {0.1, 0.25, 0.5, 0.9}) {
    const AnimationPose p = SampleAnimation(a, 10 * t);
    for (size_t b = 0; b < p.bone_rotation.size(); ++b) {
      const double whole = AngleBetween(a.keys[0].bone_rotation[b], a.keys[1].bone_rotation[b]);
      // Constant angular speed along the shortest arc.
      EXPECT_NEAR(AngleBetween(a.keys[0].bone_rotation[b], p.bone_rotation[b]), t * whole, 1e-9);
      EXPECT_NEAR(AngleBetween(p.bone_rotation[b], a.keys[1].bone_rotation[b]), (1 - t) * whole, 1e-9);
    }
  }
}

TEST(InbetweenTest, LinearRootRunsStraight) {
  const Animation a = Make(RootPath::kLinear, {0, 8, 24});
  const Eigen::Vector3d p = SampleAnimation(a, 16).root_position;
  EXPECT_TRUE(p.isApprox(0.5 * (a.keys[1].root_position + a.keys[2].root_position), 1e-12));
}

TEST(InbetweenTest, SplineRootIsSmoothAtTheKeys) {
  const Animation a = Make(RootPath::kSpline, {0, 8, 24, 30});
  const std::vector<Eigen::Vector3d> m = RootTangents(a);
  const double h = 1e-5;
  for (int k = 1; k + 1 < a.key_count(); ++k) {
    const double f = a.key_frames[k];
    const Eigen::Vector3d before = (SampleAnimation(a, f).root_position - SampleAnimation(a, f - h).root_position) / h;
    const Eigen::Vector3d after = (SampleAnimation(a, f + h).root_position - SampleAnimation(a, f).root_position) / h;
    EXPECT_LT((before - m[k]).norm(), 1e-4);
    EXPECT_LT((after - m[k]).norm(), 1e-4);
  }
  // Central differences inside.
  EXPECT_TRUE(m[1].isApprox((a.keys[2].root_position - a.keys[0].root_position) / 24.0, 1e-12));
}

TEST(InbetweenTest, HoldsBeforeTheFirstAndAfterTheLastKey) {
  const Animation a = Make(RootPath::kSpline, {5, 9});
  EXPECT_TRUE(SampleAnimation(a, 0).root_position.isApprox(a.keys[0].root_position));
  EXPECT_TRUE(SampleAnimation(a, 99).root_position.isApprox(a.keys[1].root_position));
}

TEST(AnimationTest, TimingDefaultsAndErrors) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(2);
  std::vector<std::vector<Eigen::Vector3d>> keys(3, testing::RandomStandingHuman(s, &random, 1.0));
  Result<Animation> a = MakeAnimation(s, keys, AnimationOptions{});
  ASSERT_TRUE(a) << a.error();
  EXPECT_EQ(a->key_frames, (std::vector<int>{0, 12, 24}));
  EXPECT_EQ(a->fps, 24);
  AnimationOptions bad;
  bad.key_frames = {0, 10, 10};
  EXPECT_NE(MakeAnimation(s, keys, bad).error().find("must increase"), std::string::npos);
  bad.key_frames = {0, 10};
  EXPECT_NE(MakeAnimation(s, keys, bad).error().find("2 frame numbers for 3 keyframes"), std::string::npos);
  bad = AnimationOptions{};
  bad.fps = 0;
  EXPECT_FALSE(MakeAnimation(s, keys, bad));
  keys[1][4].x() = NAN;
  EXPECT_NE(MakeAnimation(s, keys, AnimationOptions{}).error().find("not a finite point"), std::string::npos);
}

TEST(AnimationTest, StandsOnTheGroundAtTheOrigin) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(6);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 3; ++k) {
    keys.push_back(testing::RandomStandingHuman(s, &random, 1.0));
    for (auto& p : keys.back()) p += Eigen::Vector3d(2.0 + k, -3.0, 0.5);  // where it was drawn on the page
  }
  Result<Animation> a = MakeAnimation(s, keys, AnimationOptions{});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->keys[0].root_position.x(), 0, 1e-12);
  EXPECT_NEAR(a->keys[0].root_position.z(), 0, 1e-12);
  double lowest = INFINITY;
  for (const AnimationPose& key : a->keys) {
    for (const Eigen::Vector3d& p : JointPositions(s, key)) lowest = std::min(lowest, p.y());
  }
  EXPECT_NEAR(lowest, 0, 1e-12);
  // The shift is one vector: the keys keep their places relative to each other.
  EXPECT_TRUE((a->keys[2].root_position - a->keys[0].root_position)
                  .isApprox(keys[2][s.root_joint] - keys[0][s.root_joint], 1e-12));
  AnimationOptions keep;
  keep.place_on_ground = false;
  Result<Animation> kept = MakeAnimation(s, keys, keep);
  ASSERT_TRUE(kept);
  EXPECT_TRUE(kept->keys[1].root_position.isApprox(keys[1][s.root_joint], 1e-12));
}

TEST(AnimationTest, PixelPosesComeOutAtTheTemplatesSize) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(4);
  auto joints = testing::RandomStandingHuman(s, &random, 1.0);
  for (auto& p : joints) p *= 300;  // as if measured on a drawing in pixels
  Result<Animation> a = MakeAnimation(s, {joints}, AnimationOptions{});
  ASSERT_TRUE(a) << a.error();
  for (int b = 0; b < s.bone_count(); ++b) EXPECT_NEAR(a->rest_lengths[b], s.bones[b].rest_length, 1e-12);
  EXPECT_NEAR(a->FigureHeight(), 0.21 + 0.5 + 0.09 * std::sqrt(0.2) + 0.86, 1e-12);
}

}  // namespace
}  // namespace keysketch::animate
