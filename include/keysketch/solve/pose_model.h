// PoseModel: how good each of a keyframe's 2^n poses is, as a sum of factors that each read only a few bones —
// joint limits (cull), preferred angles, balance and coherence with the previous keyframe (rank). Poses compare
// first by penalty (pins broken, then degrees outside the limits), then by the product of preferences.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/joint_limits.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/reconstruction.h"

namespace keysketch {

struct ScoringOptions {
  // How far a drawn joint may be off, as a fraction of the figure's size, and the slack added to every joint
  // limit. Chosen on the shared motion capture (tests/solve/mocap_culling_test.cc, keysketch eval,
  // docs/joint-limits.md): with the measured share below, the truth survives in 99.7% of exact, 99.5% of careful
  // and 97.0% of sloppy drawings in the evaluation while culling removes 60%, 58% and 56% of 2^14.
  double drawing_error = 0.0025;
  // The drawing error is at least this share of the figure's own measured error: the mean length by which its
  // stretched bones (drawn longer than the template's, Reconstruction::stretched) exceed the template. A careless
  // drawing then culls less; an exact one stretches nothing and culls as hard as the fixed error alone.
  double measured_error_share = 0.75;
  double limit_margin_deg = 3;
  double preferred_weight = 1;  // exponent on each preferred-angle preference
  double balance_weight = 1;    // exponent on the balance preference
  double coherence_weight = 1;  // exponent on each bone's coherence with the previous keyframe
  double prior_weight = 1;      // exponent on each bone's learned direction density (when a prior is given)
  bool Validate(std::string* error) const;
};

// Lexicographic score: smaller penalty wins, then larger log preference. Penalty units: micro-degrees outside
// limits (an integer so that sums are exact), plus kPinPenalty for each pinned bone pointing the other way.
struct PoseScore {
  int64_t penalty = 0;
  double log_preference = 0;
  bool within_limits() const { return penalty == 0; }
  PoseScore& operator+=(const PoseScore& o) {
    penalty += o.penalty;
    log_preference += o.log_preference;
    return *this;
  }
  PoseScore operator+(const PoseScore& o) const { return PoseScore(*this) += o; }
  PoseScore operator-(const PoseScore& o) const { return {penalty - o.penalty, log_preference - o.log_preference}; }
  // True when this score is strictly better than `o`.
  bool Beats(const PoseScore& o) const {
    return penalty != o.penalty ? penalty < o.penalty : log_preference > o.log_preference;
  }
};

inline constexpr int64_t kPinPenalty = 1'000'000'000'000'000;  // above any sum of limit violations

enum class FactorKind { kLimit, kBalance, kCoherence, kPrior };

struct Factor {
  FactorKind kind;
  int index;               // limit index for kLimit, bone for kCoherence, term for kPrior
  std::vector<int> scope;  // the bones it reads, sorted
};

// Keeps references to the skeleton and the reconstruction: both must outlive it.
class PoseModel {
 public:
  // previous_directions: the previous keyframe's chosen unit bone directions (one per bone), or empty.
  // prior: learned bone-direction densities for this skeleton (core/direction_prior.h), or null; it must outlive
  // the model.
  PoseModel(const Skeleton& skeleton, const Reconstruction& reconstruction, const ScoringOptions& options,
            std::vector<Eigen::Vector3d> previous_directions = {}, const DirectionPrior* prior = nullptr);
  // The model of another labeling of the same keyframe: `same_keyframe`'s skeleton, options, pose before and
  // prior, with this reconstruction; its factors are shared, not made again.
  PoseModel(const PoseModel& same_keyframe, const Reconstruction& reconstruction);
  PoseModel(const PoseModel&) = delete;  // tolerance_ points into the model itself
  PoseModel& operator=(const PoseModel&) = delete;

  const Skeleton& skeleton() const { return skeleton_; }
  const Reconstruction& reconstruction() const { return reconstruction_; }
  const std::vector<Factor>& factors() const { return terms_->factors; }
  int bone_count() const { return skeleton_.bone_count(); }

  // Every bone's vector pointing toward the viewer (BoneVectors with every sign true), template units.
  const std::vector<Eigen::Vector3d>& toward() const { return toward_; }

  // One factor's contribution for the pose whose bone vectors are given (only the factor's scope is read).
  PoseScore Evaluate(int factor, const std::vector<Eigen::Vector3d>& bone_vectors) const;
  // What a factor's values depend on beyond what the models of one keyframe's labelings share (skeleton, options,
  // pose before, prior): the drawing error the limits allow for, and the scope's bones pointing toward the viewer.
  // Two such models whose keys are equal bit for bit give the factor the same value for every pose.
  // Written into `key`, whose storage is reused.
  void FactorKey(int factor, std::vector<double>* key) const;
  // The whole pose's score, pins ignored (the brute-force definition the search must agree with).
  PoseScore Score(const BoneSigns& signs) const;
  // Each limit's violation in degrees for a pose (0 inside), for reports.
  std::vector<double> LimitViolationsDeg(const BoneSigns& signs) const;

 private:
  const Skeleton& skeleton_;
  const Reconstruction& reconstruction_;
  ScoringOptions options_;
  // What the models of one keyframe's labelings share.
  struct Terms {
    std::vector<Eigen::Vector3d> previous;
    std::vector<double> prior_peak;  // per density: its largest log density
    std::vector<Factor> factors;
  };
  PoseModel(const Skeleton& skeleton, const Reconstruction& reconstruction, const ScoringOptions& options,
            const DirectionPrior* prior, std::shared_ptr<const Terms> terms);

  const DirectionPrior* prior_;
  std::vector<Eigen::Vector3d> toward_;
  LimitTolerance tolerance_;
  std::vector<double> bone_uncertainty_;
  VectorUncertaintyCache vector_uncertainty_;
  std::shared_ptr<const Terms> terms_;
};

}  // namespace keysketch
