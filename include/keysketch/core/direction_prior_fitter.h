// Fitting a DirectionPrior to example poses: a von Mises–Fisher kernel density of each term's bone direction,
// on the prior's grid, mixed with a little of the uniform density so that no direction is impossible. Poses come
// in groups (clips) so that a prior can leave out the group it will be scored on.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/skeleton.h"

namespace keysketch {

class DirectionPriorFitter {
 public:
  // kernel_deg: the kernel's angular spread (1/sqrt(κ)); uniform_share: the uniform density's weight in the mix.
  DirectionPriorFitter(const Skeleton& skeleton, double kernel_deg = 12, double uniform_share = 0.02);

  // Adds one pose: J joint positions, world axes with Y up (any units). Also adds its left–right mirror image,
  // so that the prior is symmetric.
  void AddPose(const std::vector<Eigen::Vector3d>& joints, int group);
  // The prior fitted to every group but `excluded_group` (−1: all of them).
  DirectionPrior Fit(int excluded_group = -1) const;
  int group_count() const { return static_cast<int>(sums_.size()); }

 private:
  void AddDirection(int density, const Eigen::Vector3d& d, int group);

  const Skeleton& skeleton_;
  DirectionPrior layout_;
  double kappa_, uniform_share_;
  std::vector<Eigen::Vector3d> centres_;
  // Per group, per density: kernel sums per cell, and the number of directions added.
  std::vector<std::vector<std::vector<double>>> sums_;
  std::vector<std::vector<double>> counts_;
};

}  // namespace keysketch
