#include "keysketch/solve/pose_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace keysketch {
namespace {

constexpr double kMicroDegreesPerRadian = 180.0 / M_PI * 1e6;

// How far a drawn joint may be off, template units: the fixed share of the figure's size, or the share of its
// measured error when that is more.
double DrawingError(const Skeleton& skeleton, const Reconstruction& r, const ScoringOptions& options) {
  double excess = 0;
  int stretched = 0;
  for (size_t b = 0; b < r.stretched.size(); ++b) {
    if (r.stretched[b]) excess += r.length[b] - r.template_length[b], ++stretched;
  }
  const double measured = stretched ? excess / stretched : 0;
  return std::max(options.drawing_error * skeleton.Diameter(r.length), options.measured_error_share * measured);
}

}  // namespace

bool ScoringOptions::Validate(std::string* error) const {
  const double values[] = {drawing_error,  measured_error_share, limit_margin_deg, preferred_weight,
                           balance_weight, coherence_weight,     prior_weight};
  for (double v : values) {
    if (!std::isfinite(v) || v < 0) {
      *error = "scoring options must be finite and not negative";
      return false;
    }
  }
  if (drawing_error > 0.5 || measured_error_share > 10 || limit_margin_deg > 90) {
    *error = "drawing error must be at most 0.5, its measured share at most 10 and the limit margin at most 90 degrees";
    return false;
  }
  return true;
}

PoseModel::PoseModel(const Skeleton& skeleton, const Reconstruction& reconstruction, const ScoringOptions& options,
                     std::vector<Eigen::Vector3d> previous_directions, const DirectionPrior* prior)
    : PoseModel(skeleton, reconstruction, options,
                prior && !prior->empty() && options.prior_weight > 0 ? prior : nullptr, nullptr) {
  auto terms = std::make_shared<Terms>();
  terms->previous = std::move(previous_directions);
  for (size_t l = 0; l < skeleton.limits.size(); ++l) {
    terms->factors.push_back({FactorKind::kLimit, static_cast<int>(l), LimitScope(skeleton, skeleton.limits[l])});
  }
  if (skeleton.has_balance && options.balance_weight > 0) {
    terms->factors.push_back({FactorKind::kBalance, 0, BalanceScope(skeleton.balance)});
  }
  if (!terms->previous.empty() && options.coherence_weight > 0) {
    for (int b = 0; b < skeleton.bone_count(); ++b) terms->factors.push_back({FactorKind::kCoherence, b, {b}});
  }
  if (prior_) {
    for (const SphericalDensity& d : prior_->densities) terms->prior_peak.push_back(d.MaxLogDensity());
    for (size_t t = 0; t < prior_->terms.size(); ++t) {
      terms->factors.push_back({FactorKind::kPrior, static_cast<int>(t), PriorScope(skeleton, prior_->terms[t])});
    }
  }
  terms_ = std::move(terms);
}

PoseModel::PoseModel(const PoseModel& same_keyframe, const Reconstruction& reconstruction)
    : PoseModel(same_keyframe.skeleton_, reconstruction, same_keyframe.options_, same_keyframe.prior_,
                same_keyframe.terms_) {}

PoseModel::PoseModel(const Skeleton& skeleton, const Reconstruction& reconstruction, const ScoringOptions& options,
                     const DirectionPrior* prior, std::shared_ptr<const Terms> terms)
    : skeleton_(skeleton),
      reconstruction_(reconstruction),
      options_(options),
      prior_(prior),
      toward_(BoneVectors(reconstruction, skeleton, BoneSigns(skeleton.bone_count(), true))),
      tolerance_{DrawingError(skeleton, reconstruction, options), options.limit_margin_deg * M_PI / 180.0},
      vector_uncertainty_(skeleton, toward_, tolerance_.drawing_error),
      terms_(std::move(terms)) {
  for (const Eigen::Vector3d& v : toward_)
    bone_uncertainty_.push_back(DirectionUncertainty(v, tolerance_.drawing_error));
  tolerance_.bone_uncertainty = &bone_uncertainty_;
  tolerance_.vector_uncertainty = &vector_uncertainty_;
}

PoseScore PoseModel::Evaluate(int factor, const std::vector<Eigen::Vector3d>& bone_vectors) const {
  const Factor& f = terms_->factors[factor];
  switch (f.kind) {
    case FactorKind::kLimit: {
      const LimitResult r = EvaluateLimit(skeleton_, skeleton_.limits[f.index], bone_vectors, tolerance_);
      return {static_cast<int64_t>(std::llround(r.violation * kMicroDegreesPerRadian)),
              options_.preferred_weight * std::log(r.preference)};
    }
    case FactorKind::kBalance:
      return {0, options_.balance_weight * std::log(EvaluateBalance(skeleton_.balance, bone_vectors))};
    case FactorKind::kCoherence: {
      const Eigen::Vector3d& v = bone_vectors[f.index];
      const Eigen::Vector3d& before = terms_->previous[f.index];
      if (v.norm() == 0 || before.norm() == 0) return {};
      const double angle = std::atan2(v.cross(before).norm(), v.dot(before));
      return {0, options_.coherence_weight * std::log(1.0 - 0.5 * angle / M_PI)};
    }
    case FactorKind::kPrior: {
      const DirectionPriorTerm& term = prior_->terms[f.index];
      const Eigen::Vector3d d = PriorDirection(skeleton_, term, bone_vectors);
      if (d.norm() < 0.5) return {};
      // A preference in (0, 1]: the density relative to its peak.
      return {0, options_.prior_weight *
                     (prior_->densities[term.density].LogDensity(d) - terms_->prior_peak[term.density])};
    }
  }
  return {};
}

void PoseModel::FactorKey(int factor, std::vector<double>* key) const {
  // Evaluate reads no more: the uncertainties in the tolerance are those of these vectors at this drawing error.
  key->assign(1, tolerance_.drawing_error);
  for (const int b : terms_->factors[factor].scope) key->insert(key->end(), toward_[b].data(), toward_[b].data() + 3);
}

PoseScore PoseModel::Score(const BoneSigns& signs) const {
  const std::vector<Eigen::Vector3d> vectors = BoneVectors(reconstruction_, skeleton_, signs);
  PoseScore total;
  for (size_t f = 0; f < terms_->factors.size(); ++f) total += Evaluate(static_cast<int>(f), vectors);
  return total;
}

std::vector<double> PoseModel::LimitViolationsDeg(const BoneSigns& signs) const {
  const std::vector<Eigen::Vector3d> vectors = BoneVectors(reconstruction_, skeleton_, signs);
  std::vector<double> violations;
  for (const JointLimit& limit : skeleton_.limits) {
    violations.push_back(EvaluateLimit(skeleton_, limit, vectors, tolerance_).violation * 180.0 / M_PI);
  }
  return violations;
}

}  // namespace keysketch
