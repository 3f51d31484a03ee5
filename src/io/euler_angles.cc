#include "keysketch/io/euler_angles.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace keysketch::io {

std::array<double, 3> ContinuousEulerAngles(const Eigen::Matrix3d& r, const std::array<int, 3>& axes,
                                            const std::array<double, 3>& previous) {
  constexpr double kPi = std::numbers::pi;
  const Eigen::Vector3d e = r.eulerAngles(axes[0], axes[1], axes[2]);
  // The other decomposition: (e0 + π, π − e1, e2 + π) for three different axes, (e0 + π, −e1, e2 + π) for X Y X.
  const bool proper = axes[0] == axes[2];
  const std::array<std::array<double, 3>, 2> candidates = {
      std::array<double, 3>{e[0], e[1], e[2]},
      std::array<double, 3>{e[0] + kPi, proper ? -e[1] : kPi - e[1], e[2] + kPi}};
  std::array<double, 3> best{};
  double best_distance = INFINITY;
  for (std::array<double, 3> c : candidates) {
    double distance = 0;
    for (int i = 0; i < 3; ++i) {
      c[i] -= 2 * kPi * std::round((c[i] - previous[i]) / (2 * kPi));
      distance += (c[i] - previous[i]) * (c[i] - previous[i]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  return best;
}

}  // namespace keysketch::io
