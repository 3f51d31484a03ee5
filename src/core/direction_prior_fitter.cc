#include "keysketch/core/direction_prior_fitter.h"

#include <cmath>

namespace keysketch {

DirectionPriorFitter::DirectionPriorFitter(const Skeleton& skeleton, double kernel_deg, double uniform_share)
    : skeleton_(skeleton), layout_(PriorLayout(skeleton)), uniform_share_(uniform_share) {
  const double sigma = kernel_deg * M_PI / 180;
  kappa_ = 1 / (sigma * sigma);
  const SphericalDensity grid;
  for (int c = 0; c < grid.polar_bins * grid.azimuth_bins; ++c) centres_.push_back(grid.CellCentre(c));
}

void DirectionPriorFitter::AddDirection(int density, const Eigen::Vector3d& d, int group) {
  if (group >= static_cast<int>(sums_.size())) {
    sums_.resize(group + 1,
                 std::vector<std::vector<double>>(layout_.densities.size(), std::vector<double>(centres_.size(), 0.0)));
    counts_.resize(group + 1, std::vector<double>(layout_.densities.size(), 0.0));
  }
  std::vector<double>& sum = sums_[group][density];
  // Cells more than ~5σ away add nothing measurable: skip the exp there.
  const double cutoff = 1 - 12.5 / kappa_;
  for (size_t c = 0; c < centres_.size(); ++c) {
    const double cosine = centres_[c].dot(d);
    if (cosine > cutoff) sum[c] += std::exp(kappa_ * (cosine - 1));
  }
  counts_[group][density] += 1;
}

void DirectionPriorFitter::AddPose(const std::vector<Eigen::Vector3d>& joints, int group) {
  std::vector<Eigen::Vector3d> bv(skeleton_.bone_count()), mirrored(skeleton_.bone_count());
  for (int b = 0; b < skeleton_.bone_count(); ++b) {
    bv[b] = joints[skeleton_.bones[b].child_joint] - joints[skeleton_.bones[b].parent_joint];
  }
  // The mirror image: x negated and left and right swapped.
  std::vector<Eigen::Vector3d> mirror_joints(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const Eigen::Vector3d& p = joints[skeleton_.mirror_joint[j]];
    mirror_joints[j] = {-p.x(), p.y(), p.z()};
  }
  for (int b = 0; b < skeleton_.bone_count(); ++b) {
    mirrored[b] = mirror_joints[skeleton_.bones[b].child_joint] - mirror_joints[skeleton_.bones[b].parent_joint];
  }
  for (const DirectionPriorTerm& term : layout_.terms) {
    for (const auto* vectors : {&bv, &mirrored}) {
      const Eigen::Vector3d d = PriorDirection(skeleton_, term, *vectors);
      if (d.norm() > 0.5) AddDirection(term.density, d, group);
    }
  }
}

DirectionPrior DirectionPriorFitter::Fit(int excluded_group) const {
  DirectionPrior prior = layout_;
  const double kernel_mass = 2 * M_PI * (1 - std::exp(-2 * kappa_)) / kappa_;
  for (size_t d = 0; d < prior.densities.size(); ++d) {
    SphericalDensity& density = prior.densities[d];
    std::vector<double> sum(centres_.size(), 0.0);
    double count = 0;
    for (size_t g = 0; g < sums_.size(); ++g) {
      if (static_cast<int>(g) == excluded_group) continue;
      for (size_t c = 0; c < sum.size(); ++c) sum[c] += sums_[g][d][c];
      count += counts_[g][d];
    }
    density.log_density.resize(centres_.size());
    for (size_t c = 0; c < sum.size(); ++c) {
      const double kde = count > 0 ? sum[c] / (count * kernel_mass) : 1 / (4 * M_PI);
      density.log_density[c] = static_cast<float>(std::log((1 - uniform_share_) * kde + uniform_share_ / (4 * M_PI)));
    }
  }
  return prior;
}

}  // namespace keysketch
