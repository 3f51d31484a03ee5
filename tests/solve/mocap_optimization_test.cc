// The optimizer on real motion: every shared motion-capture clip, 8 keyframes evenly spaced, mapped to `human`
// (bone lengths: the clip's own), drawn orthographically from 30° about the vertical with careful-hand noise (each
// joint off by σ = 1% of the figure's height), reconstructed with the true bone directions pinned (this tests the
// optimizer, not the ranking) and optimized with the default options. Against the ground truth, after removing
// what an orthographic drawing cannot show (each keyframe's position: both poses centred on their mean joint):
//   error  = mean over joints and keyframes of the 3D distance to the truth;
//   jitter = mean over joints and neighbouring keyframes of |ΔZ − ΔZ_true|, the wobble in depth from one
//            keyframe to the next beyond the true motion.
// Both must be lower after optimization on average and on most clips. Skips when the shared data is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "keyframes_fixture.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "mocap_fixture.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::Poses;

Poses Centred(const Poses& poses) {
  Poses out = poses;
  for (auto& pose : out) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pose) mean += p;
    mean /= static_cast<double>(pose.size());
    for (auto& p : pose) p -= mean;
  }
  return out;
}

struct Errors {
  double error = 0, jitter = 0;
};

Errors Compare(const Poses& estimate, const Poses& truth) {
  const Poses e = Centred(estimate), t = Centred(truth);
  Errors out;
  int points = 0, steps = 0;
  for (size_t k = 0; k < e.size(); ++k) {
    for (size_t j = 0; j < e[k].size(); ++j) {
      out.error += (e[k][j] - t[k][j]).norm();
      ++points;
      if (k + 1 < e.size()) {
        out.jitter += std::abs((e[k + 1][j].z() - e[k][j].z()) - (t[k + 1][j].z() - t[k][j].z()));
        ++steps;
      }
    }
  }
  out.error /= points;
  out.jitter /= std::max(1, steps);
  return out;
}

struct Drawing {
  const char* label;
  bool robust_scale;
};

TEST(MocapOptimizationTest, OptimizationLowersErrorAndDepthJitterOnRealMotion) {
  const Skeleton human = testing::LoadBundled("human");
  std::string why;
  const auto clips = testing::LoadSharedMocap(human, 8, &why);
  if (clips.empty()) GTEST_SKIP() << why;
  for (const Drawing& drawing : {Drawing{"true scale", false}, Drawing{"robust scale", true}}) {
    std::mt19937 random(2003);
    Errors before_all, after_all;
    int error_improved = 0, jitter_improved = 0, count = 0;
    double seconds = 0;
    std::printf("%s:\n", drawing.label);
    for (const auto& clip : clips) {
      Skeleton skeleton = human;
      for (int b = 0; b < skeleton.bone_count(); ++b) skeleton.bones[b].rest_length = clip.bone_lengths[b];
      Poses truth;
      for (const auto& frame : clip.frames) truth.push_back(testing::RotateAboutY(frame, 30 * M_PI / 180));
      testing::DrawOptions draw;
      draw.scale_px = 400;
      draw.jitter = 0.01;
      draw.robust_scale = drawing.robust_scale;
      Result<std::vector<Keyframe>> keys = testing::ReconstructWithTrueSigns(skeleton, truth, draw, &random);
      ASSERT_TRUE(keys.ok()) << clip.name << ": " << keys.error();
      // Template units are the clip's metres only at the true scale; compare at the scale each drawing was read at.
      Poses truth_scaled = truth;
      for (size_t k = 0; k < truth.size(); ++k) {
        for (auto& p : truth_scaled[k]) p *= draw.scale_px / (*keys)[k].reconstruction.scale;
      }
      Poses unoptimized;
      for (const Keyframe& key : *keys) unoptimized.push_back(key.JointPositions(skeleton));
      Result<OptimizationResult> optimized = OptimizeKeyframes(skeleton, *keys, OptimizerOptions{});
      ASSERT_TRUE(optimized.ok()) << optimized.error();
      EXPECT_TRUE(optimized->converged) << clip.name << ": " << optimized->message;
      seconds += optimized->seconds;
      const double height = testing::FigureHeight(*keys);
      const Errors before = Compare(unoptimized, truth_scaled), after = Compare(optimized->joints, truth_scaled);
      std::printf("  %-48s error %5.2f%% → %5.2f%%   jitter %5.2f%% → %5.2f%% of height   (%d iterations)\n",
                  clip.name.c_str(), 100 * before.error / height, 100 * after.error / height,
                  100 * before.jitter / height, 100 * after.jitter / height, optimized->iterations);
      before_all.error += before.error / height;
      before_all.jitter += before.jitter / height;
      after_all.error += after.error / height;
      after_all.jitter += after.jitter / height;
      error_improved += after.error < before.error;
      jitter_improved += after.jitter < before.jitter;
      ++count;
    }
    std::printf(
        "%s, %d clips: mean error %.2f%% → %.2f%% of figure height (lower on %d), depth jitter %.2f%% → "
        "%.2f%% (lower on %d); %.1f ms per 8-keyframe solve\n",
        drawing.label, count, 100 * before_all.error / count, 100 * after_all.error / count, error_improved,
        100 * before_all.jitter / count, 100 * after_all.jitter / count, jitter_improved, 1e3 * seconds / count);
    EXPECT_LT(after_all.error, before_all.error) << drawing.label;
    EXPECT_LT(after_all.jitter, before_all.jitter) << drawing.label;
    EXPECT_GT(2 * error_improved, count) << drawing.label;
    EXPECT_GT(2 * jitter_improved, count) << drawing.label;
  }
}

}  // namespace
}  // namespace keysketch
