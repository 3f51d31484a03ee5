// Checks shared by the export tests.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace keysketch::testing {

// Largest distance between matching points of two equally long lists.
inline double MaxDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return a.size() == b.size() ? worst : INFINITY;
}

// Angle of the rotation taking a to b, radians in [0, π].
inline double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2 * std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

inline ::testing::AssertionResult SamePoints(const std::vector<Eigen::Vector3d>& a,
                                             const std::vector<Eigen::Vector3d>& b, double tolerance) {
  const double d = MaxDistance(a, b);
  if (d <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "points differ by up to " << d << " (tolerance " << tolerance << ")";
}

}  // namespace keysketch::testing
