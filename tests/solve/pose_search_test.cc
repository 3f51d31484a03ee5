// The dynamic programme must agree with brute force over all 2^n poses: same best score (and pose, where it is
// unique), same number of valid poses, same best pose for every single-bone flip — on every shipped template and
// on synthetic skeletons of up to 16 bones, over many drawings, with and without pins and coherence.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "keysketch/core/direction_prior_fitter.h"
#include "keysketch/label/labeling.h"
#include "keysketch/solve/brute_force.h"
#include "keysketch/solve/pose_search.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::Build;
using testing::Centipede;
using testing::Draw;
using testing::LoadBundled;
using testing::RandomPose;
using testing::RestLengths;

PoseScore WithPins(const PoseModel& model, const BoneSigns& signs, const BonePins& pins, int overridden) {
  PoseScore s = model.Score(signs);
  for (size_t b = 0; b < pins.size(); ++b) {
    if (static_cast<int>(b) != overridden && pins[b] != Pin::kFree && static_cast<int>(pins[b]) != signs[b]) {
      s.penalty += kPinPenalty;
    }
  }
  return s;
}

void ExpectSameScore(const PoseScore& a, const PoseScore& b, const std::string& what) {
  EXPECT_EQ(a.penalty, b.penalty) << what;
  if (a.penalty == b.penalty) {
    EXPECT_NEAR(a.log_preference, b.log_preference, 1e-9) << what;
  }
}

struct Stats {
  int cases = 0;
  int within_limits = 0;
};

void Compare(const Skeleton& skeleton, std::mt19937* random, double max_angle, bool pins_on, bool coherence,
             Stats* stats, const DirectionPrior* prior = nullptr) {
  const std::vector<double> lengths = RestLengths(skeleton);
  const Figure figure = Draw(skeleton, RandomPose(skeleton, lengths, random, max_angle), 200);
  // Some bones drawn too long, as real drawings have them.
  std::vector<double> template_lengths = lengths;
  std::uniform_real_distribution<double> wobble(0.9, 1.1);
  for (double& l : template_lengths) l *= wobble(*random);
  Result<Reconstruction> r = Reconstruct(skeleton, figure.joints_px, template_lengths, {ScaleMode::kGiven, 200});
  ASSERT_TRUE(r.ok()) << r.error();
  std::vector<Eigen::Vector3d> previous;
  if (coherence) {
    const auto before = RandomPose(skeleton, lengths, random, max_angle);
    for (const Bone& b : skeleton.bones)
      previous.push_back((before[b.child_joint] - before[b.parent_joint]).normalized());
  }
  const PoseModel model(skeleton, *r, ScoringOptions{}, previous, prior);
  Result<PoseSearch> search = PoseSearch::Create(model);
  ASSERT_TRUE(search.ok()) << search.error();
  BonePins pins(skeleton.bone_count(), Pin::kFree);
  if (pins_on) {
    std::uniform_int_distribution<int> pick(0, 5);
    for (Pin& p : pins) p = pick(*random) == 0 ? Pin::kToward : (pick(*random) == 0 ? Pin::kAway : Pin::kFree);
  }
  const SearchResult dp = search->Run(pins);
  const SearchResult brute = BruteForceSearch(model, pins);
  const std::string where = skeleton.name + " case " + std::to_string(stats->cases);

  EXPECT_EQ(dp.valid_count, brute.valid_count) << where;
  ExpectSameScore(dp.best.score, brute.best.score, where + " best");
  ExpectSameScore(search->BestScore(pins), brute.best.score, where + " best score alone");
  // BestScore passes over torso states that cannot win: its score is Run's, bit for bit.
  EXPECT_EQ(search->BestScore(pins).penalty, dp.best.score.penalty) << where;
  EXPECT_EQ(search->BestScore(pins).log_preference, dp.best.score.log_preference) << where;
  // The pose the DP returns really has the score it claims.
  ExpectSameScore(WithPins(model, dp.best.signs, pins, -1), dp.best.score, where + " best rescored");
  EXPECT_EQ(dp.best.within_limits, brute.best.within_limits) << where;
  ASSERT_EQ(dp.flips.size(), brute.flips.size());
  for (size_t b = 0; b < dp.flips.size(); ++b) {
    const std::string flip = where + " flip " + skeleton.bones[b].name;
    EXPECT_EQ(dp.flips[b].bone, static_cast<int>(b));
    EXPECT_NE(dp.flips[b].pose.signs[b], dp.best.signs[b]) << flip;
    ExpectSameScore(dp.flips[b].pose.score, brute.flips[b].pose.score, flip);
    ExpectSameScore(WithPins(model, dp.flips[b].pose.signs, pins, static_cast<int>(b)), dp.flips[b].pose.score,
                    flip + " rescored");
    EXPECT_EQ(dp.flips[b].pose.within_limits, brute.flips[b].pose.within_limits) << flip;
  }
  ++stats->cases;
  stats->within_limits += dp.best.within_limits;
}

void CompareMany(const Skeleton& skeleton, int cases, const DirectionPrior* prior = nullptr) {
  std::mt19937 random(1234);
  Stats stats;
  for (int i = 0; i < cases; ++i) {
    const double max_angle[] = {M_PI, 1.2, 0.6, 0.25, 0.1};
    Compare(skeleton, &random, max_angle[i % 5], i % 2 == 1, (i / 2) % 2 == 1, &stats, prior);
    if (::testing::Test::HasFailure()) return;
  }
  // Both regimes were exercised: drawings with valid poses and drawings where every pose violates a limit.
  EXPECT_GT(stats.within_limits, 0) << skeleton.name;
  EXPECT_LT(stats.within_limits, stats.cases) << skeleton.name;
}

TEST(PoseSearchTest, HumanMatchesBruteForce) { CompareMany(LoadBundled("human"), 60); }
// A prior fitted on 200 random standing poses of `human`.
DirectionPrior StandingPrior(const Skeleton& human, std::mt19937* random) {
  DirectionPriorFitter fitter(human);
  for (int i = 0; i < 200; ++i) fitter.AddPose(testing::RandomStandingHuman(human, random, 0.6), 0);
  return fitter.Fit();
}

TEST(PoseSearchTest, HumanWithLearnedPriorMatchesBruteForce) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(21);
  const DirectionPrior prior = StandingPrior(human, &random);
  CompareMany(human, 30, &prior);
}
TEST(PoseSearchTest, QuadrupedMatchesBruteForce) { CompareMany(LoadBundled("quadruped"), 30); }
TEST(PoseSearchTest, SyntheticSkeletonsMatchBruteForce) {
  for (int bones : {7, 9, 12, 16}) CompareMany(Build(Centipede(bones)), 20);
}

// A keyframe's labelings share the tables their factors have in common (SharedFactorTables): each search must give
// what it gives alone, bit for bit, while the symmetric template's limbs are tabled once for two labelings.
TEST(PoseSearchTest, LabelingsSharingFactorTablesSearchAsEachAlone) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(5);
  const DirectionPrior prior = StandingPrior(human, &random);
  const std::vector<double> lengths = RestLengths(human);
  for (int i = 0; i < 12; ++i) {
    const Figure figure = Draw(human, RandomPose(human, lengths, &random, i % 2 ? 1.0 : 0.4), 200);
    std::vector<Eigen::Vector3d> previous;
    for (int b = 0; b < human.bone_count(); ++b) previous.push_back(Eigen::Vector3d::Random().normalized());
    Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, figure, "test");
    ASSERT_TRUE(labelings.ok()) << labelings.error();
    ASSERT_EQ(labelings->size(), 4u);  // arms and legs, each either way
    SharedFactorTables shared;
    size_t factors = 0;
    for (const Labeling& labeling : *labelings) {
      Result<Reconstruction> r = Reconstruct(human, LabeledJoints(figure, labeling), lengths, {ScaleMode::kRobust});
      ASSERT_TRUE(r.ok()) << r.error();
      const PoseModel model(human, *r, ScoringOptions{}, previous, &prior);
      factors += model.factors().size();
      Result<PoseSearch> alone = PoseSearch::Create(model);
      Result<PoseSearch> sharing = PoseSearch::Create(model, &shared);
      ASSERT_TRUE(alone.ok() && sharing.ok());
      BonePins pins(human.bone_count(), Pin::kFree);
      pins[i % human.bone_count()] = Pin::kAway;
      const SearchResult a = alone->Run(pins), b = sharing->Run(pins);
      EXPECT_EQ(a.best.signs, b.best.signs);
      EXPECT_EQ(a.best.score.penalty, b.best.score.penalty);
      EXPECT_EQ(a.best.score.log_preference, b.best.score.log_preference);
      EXPECT_EQ(a.valid_count, b.valid_count);
      ASSERT_EQ(a.flips.size(), b.flips.size());
      for (size_t f = 0; f < a.flips.size(); ++f) {
        EXPECT_EQ(a.flips[f].pose.signs, b.flips[f].pose.signs);
        EXPECT_EQ(a.flips[f].pose.score.log_preference, b.flips[f].pose.score.log_preference);
      }
    }
    // The legs' factors are the same under both arm labelings and the arms' under both leg labelings.
    EXPECT_LE(shared.size(), static_cast<int>(factors * 3 / 4)) << "drawing " << i;
  }
}

TEST(PoseSearchTest, HumanConditionsOnTheTorsoBonesOnly) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(7);
  const Figure f = Draw(human, RandomPose(human, RestLengths(human), &random, 0.5), 200);
  Result<Reconstruction> r = Reconstruct(human, f.joints_px, RestLengths(human), {ScaleMode::kGiven, 200});
  ASSERT_TRUE(r.ok());
  const PoseModel model(human, *r, {});
  Result<PoseSearch> search = PoseSearch::Create(model);
  ASSERT_TRUE(search.ok());
  std::vector<std::string> torso;
  for (int b : search->torso_bones()) torso.push_back(human.bones[b].name);
  std::sort(torso.begin(), torso.end());
  EXPECT_EQ(torso, (std::vector<std::string>{"l_clavicle", "l_pelvis", "r_clavicle", "r_pelvis", "spine"}));
}

TEST(PoseSearchTest, PinnedBonesKeepTheirDirection) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(11);
  for (int i = 0; i < 20; ++i) {
    const Figure f = Draw(human, RandomPose(human, RestLengths(human), &random, 1.0), 200);
    Result<Reconstruction> r = Reconstruct(human, f.joints_px, RestLengths(human), {ScaleMode::kGiven, 200});
    ASSERT_TRUE(r.ok());
    const PoseModel model(human, *r, {});
    Result<PoseSearch> search = PoseSearch::Create(model);
    ASSERT_TRUE(search.ok());
    const SearchResult free = search->Run(BonePins(human.bone_count(), Pin::kFree));
    // Pin each bone against its best direction: the new best keeps the pin.
    for (int b = 0; b < human.bone_count(); ++b) {
      BonePins pins(human.bone_count(), Pin::kFree);
      pins[b] = free.best.signs[b] ? Pin::kAway : Pin::kToward;
      const SearchResult pinned = search->Run(pins);
      EXPECT_EQ(pinned.best.signs[b], !free.best.signs[b]);
      // The pinned best is the flip suggestion the user clicked (the same pose, or one of equal score where a
      // bone drawn in the image plane may point either way).
      EXPECT_EQ(pinned.best.score.penalty, free.flips[b].pose.score.penalty);
      EXPECT_NEAR(pinned.best.score.log_preference, free.flips[b].pose.score.log_preference, 1e-9);
    }
  }
}

}  // namespace
}  // namespace keysketch
