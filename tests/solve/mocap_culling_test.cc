// Real people survive culling: every shared motion-capture clip, mapped to `human`, drawn orthographically from
// four views about the vertical axis. The ground-truth bone directions must pass the joint limits in ≥ 99.5% of
// keyframes drawn exactly, and in ≥ 98% drawn with careful-hand noise (joint jitter σ = 1% of the figure's
// height, bone lengths off by σ = 5%); a bone within 10° of the image plane counts as either direction. Also
// reports how much of 2^14 culling removes, as the paper does (about 95% of 2^11 there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "keysketch/solve/pose_search.h"
#include "mocap_fixture.h"
#include "synthetic.h"

namespace keysketch {
namespace {

struct Tally {
  int keyframes = 0;
  int survived = 0;
  double culled = 0;  // sum over keyframes of the culled share of 2^n
};

struct Drawing {
  const char* label;
  ScaleOptions scale;
  bool noisy;
};

void DrawAndCull(const Skeleton& human, const testing::MocapClipPoses& clip, const Drawing& drawing, double azimuth_deg,
                 std::mt19937* random, Tally* tally, Tally* clip_tally) {
  const double px_per_m = 400;
  std::normal_distribution<double> normal;
  for (const auto& frame : clip.frames) {
    const auto joints = testing::RotateAboutY(frame, azimuth_deg * M_PI / 180);
    Figure f = testing::Draw(human, joints, px_per_m);
    std::vector<double> lengths = clip.bone_lengths;
    if (drawing.noisy) {
      const double jitter = 0.01 * FigureHeightPx(f);
      for (auto& p : f.joints_px) p += jitter * Eigen::Vector2d(normal(*random), normal(*random));
      for (double& l : lengths) l *= 1 + 0.05 * normal(*random);
    }
    Result<Reconstruction> r = Reconstruct(human, f.joints_px, lengths, drawing.scale);
    ASSERT_TRUE(r.ok()) << r.error();
    const PoseModel model(human, *r, ScoringOptions{});
    Result<PoseSearch> search = PoseSearch::Create(model);
    ASSERT_TRUE(search.ok()) << search.error();
    BonePins truth(human.bone_count(), Pin::kFree);
    for (int b = 0; b < human.bone_count(); ++b) {
      const Eigen::Vector3d v = joints[human.bones[b].child_joint] - joints[human.bones[b].parent_joint];
      const double elevation = std::asin(std::abs(v.z()) / v.norm()) * 180 / M_PI;
      if (elevation > 10) truth[b] = v.z() > 0 ? Pin::kToward : Pin::kAway;
    }
    const bool survived = search->Run(truth).best.within_limits;
    const double culled =
        1 - search->Run(BonePins(human.bone_count(), Pin::kFree)).valid_count / std::ldexp(1.0, human.bone_count());
    for (Tally* t : {tally, clip_tally}) {
      ++t->keyframes;
      t->survived += survived;
      t->culled += culled;
    }
  }
}

TEST(MocapCullingTest, TruthSurvivesCullingFromFourViews) {
  const Skeleton human = testing::LoadBundled("human");
  std::string why;
  const auto clips = testing::LoadSharedMocap(human, 60, &why);
  if (clips.empty()) GTEST_SKIP() << why;
  std::mt19937 random(2003);
  for (const Drawing& drawing : {Drawing{"exact, true scale", {ScaleMode::kGiven, 400}, false},
                                 Drawing{"exact, robust scale", {ScaleMode::kRobust}, false},
                                 Drawing{"careful, robust scale", {ScaleMode::kRobust}, true}}) {
    const char* label = drawing.label;
    Tally all;
    for (const auto& clip : clips) {
      Tally one;
      for (double azimuth : {0.0, 45.0, 90.0, 135.0}) DrawAndCull(human, clip, drawing, azimuth, &random, &all, &one);
      std::printf("  %-48s %-22s truth survives %5.1f%%, culled %4.1f%% of 2^14\n", clip.name.c_str(), label,
                  100.0 * one.survived / one.keyframes, 100.0 * one.culled / one.keyframes);
    }
    const double survival = static_cast<double>(all.survived) / all.keyframes;
    std::printf("%s: %d keyframes, truth survives %.2f%%, culling removes %.1f%% of 2^14 on average\n", label,
                all.keyframes, 100 * survival, 100 * all.culled / all.keyframes);
    ::testing::Test::RecordProperty(std::string(label) + " survival", std::to_string(survival));
    EXPECT_GE(survival, drawing.noisy ? 0.98 : 0.995) << label;
  }
}

}  // namespace
}  // namespace keysketch
