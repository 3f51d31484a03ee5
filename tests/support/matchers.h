// Domain checks shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "keysketch/core/skeleton.h"
#include "keysketch/solve/reconstruction.h"

namespace keysketch::testing {

// Every joint of the pose projects back onto its drawn point: s·(X, −Y) = (u, v), within `tolerance_px`.
inline ::testing::AssertionResult ProjectsOnto(const std::vector<Eigen::Vector3d>& joints,
                                               const std::vector<Eigen::Vector2d>& drawn_px, double scale,
                                               double tolerance_px = 1e-9) {
  for (size_t j = 0; j < joints.size(); ++j) {
    const Eigen::Vector2d q(scale * joints[j].x(), -scale * joints[j].y());
    if ((q - drawn_px[j]).norm() > tolerance_px) {
      return ::testing::AssertionFailure()
             << "joint " << j << " projects to (" << q.transpose() << "), drawn at (" << drawn_px[j].transpose() << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

// Every bone of the pose has the length `lengths[b]`, within `tolerance`.
inline ::testing::AssertionResult PreservesBoneLengths(const Skeleton& skeleton,
                                                       const std::vector<Eigen::Vector3d>& joints,
                                                       const std::vector<double>& lengths, double tolerance = 1e-9) {
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const double l = (joints[skeleton.bones[b].child_joint] - joints[skeleton.bones[b].parent_joint]).norm();
    if (std::abs(l - lengths[b]) > tolerance) {
      return ::testing::AssertionFailure()
             << "bone " << skeleton.bones[b].name << " is " << l << " long, not " << lengths[b];
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace keysketch::testing
