// The drawing error that widens joint limits grows with the figure's own measured error (ScoringOptions::
// measured_error_share): an exact drawing culls as the fixed error alone does, a careless one keeps its true pose
// more often. Counted by brute force over all 2^14 poses, against the poses the drawings were made from.
#include <gtest/gtest.h>

#include <random>

#include "keysketch/io/prior_file.h"
#include "keysketch/solve/brute_force.h"
#include "keysketch/solve/pose_model.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::Draw;
using testing::LoadBundled;
using testing::RandomStandingHuman;
using testing::RestLengths;
using testing::TrueSigns;

ScoringOptions FixedErrorOnly() {
  ScoringOptions options;
  options.measured_error_share = 0;
  return options;
}

double ValidCount(const Skeleton& skeleton, const Reconstruction& r, const ScoringOptions& options) {
  const PoseModel model(skeleton, r, options);
  return BruteForceSearch(model, BonePins(skeleton.bone_count(), Pin::kFree)).valid_count;
}

TEST(PoseModelTest, AnExactDrawingCullsAsTheFixedErrorAlone) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(11);
  for (int k = 0; k < 10; ++k) {
    const Figure figure = Draw(human, RandomStandingHuman(human, &random, 0.6), 200);
    Result<Reconstruction> r = Reconstruct(human, figure.joints_px, RestLengths(human), {ScaleMode::kGiven, 200});
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(ValidCount(human, *r, ScoringOptions{}), ValidCount(human, *r, FixedErrorOnly())) << "drawing " << k;
  }
}

TEST(PoseModelTest, ACarelessDrawingKeepsItsTruePoseMoreOften) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(12);
  std::normal_distribution<double> jitter(0, 0.02 * 200 * 1.7);  // 2% of a figure 1.7 units tall at 200 px a unit
  int kept_fixed = 0, kept_measured = 0, drawings = 0;
  double culled = 0;
  for (int k = 0; k < 60; ++k) {
    const std::vector<Eigen::Vector3d> pose = RandomStandingHuman(human, &random, 0.6);
    Figure figure = Draw(human, pose, 200);
    for (Eigen::Vector2d& p : figure.joints_px) p += Eigen::Vector2d(jitter(random), jitter(random));
    Result<Reconstruction> r = Reconstruct(human, figure.joints_px, RestLengths(human), {});
    ASSERT_TRUE(r.ok()) << r.error();
    const BoneSigns truth = TrueSigns(human, pose);
    const bool fixed = PoseModel(human, *r, FixedErrorOnly()).Score(truth).within_limits();
    const bool measured = PoseModel(human, *r, ScoringOptions{}).Score(truth).within_limits();
    EXPECT_TRUE(measured || !fixed) << "drawing " << k << ": a wider tolerance culled the truth";
    const double valid = ValidCount(human, *r, ScoringOptions{});
    EXPECT_GE(valid, ValidCount(human, *r, FixedErrorOnly())) << "drawing " << k;
    kept_fixed += fixed;
    kept_measured += measured;
    culled += 1 - valid / (1 << human.bone_count());
    ++drawings;
  }
  EXPECT_GT(kept_measured, kept_fixed) << "the measured error kept no true pose the fixed one culled";
  // Culling still works: most poses are still impossible.
  EXPECT_GT(culled / drawings, 0.3);
  std::printf("truth kept: %d of %d with the fixed error, %d with the measured one; %.1f%% culled\n", kept_fixed,
              drawings, kept_measured, 100 * culled / drawings);
}

// A model made from another labeling's (PoseModel(same_keyframe, reconstruction)) shares its factors: it must
// score every pose as a model made afresh for its reconstruction, with the pose before and the prior.
TEST(PoseModelTest, AModelMadeFromAnotherLabelingsScoresAsOneMadeAfresh) {
  const Skeleton human = LoadBundled("human");
  Result<DirectionPrior> prior = io::ReadPrior(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.prior.json", human);
  ASSERT_TRUE(prior.ok()) << prior.error();
  std::mt19937 random(4);
  const Figure first = Draw(human, RandomStandingHuman(human, &random, 0.6), 200);
  const Figure second = Draw(human, RandomStandingHuman(human, &random, 0.6), 200);
  std::vector<Eigen::Vector3d> before;
  for (int b = 0; b < human.bone_count(); ++b) before.push_back(Eigen::Vector3d::Random().normalized());
  Result<Reconstruction> a = Reconstruct(human, first.joints_px, RestLengths(human), {ScaleMode::kRobust});
  Result<Reconstruction> b = Reconstruct(human, second.joints_px, RestLengths(human), {ScaleMode::kRobust});
  ASSERT_TRUE(a.ok() && b.ok());
  const PoseModel model_a(human, *a, ScoringOptions{}, before, &*prior);
  const PoseModel fresh(human, *b, ScoringOptions{}, before, &*prior);
  const PoseModel shared(model_a, *b);
  ASSERT_EQ(shared.factors().size(), fresh.factors().size());
  for (int i = 0; i < 200; ++i) {
    BoneSigns signs(human.bone_count());
    for (int bone = 0; bone < human.bone_count(); ++bone) signs[bone] = (random() & 1) != 0;
    const PoseScore s = shared.Score(signs), f = fresh.Score(signs);
    EXPECT_EQ(s.penalty, f.penalty);
    EXPECT_EQ(s.log_preference, f.log_preference);
  }
  EXPECT_NE(model_a.Score(BoneSigns(human.bone_count(), true)).log_preference,
            shared.Score(BoneSigns(human.bone_count(), true)).log_preference);  // the reconstruction is its own
}

}  // namespace
}  // namespace keysketch
