// Euler angles for BVH files: a rotation as three turns about the axes a joint's CHANNELS line names, kept
// continuous from frame to frame so that curves have no jumps.
#pragma once

#include <Eigen/Core>
#include <array>

namespace keysketch::io {

// Angles (radians) with R = R_axes[0](e0) · R_axes[1](e1) · R_axes[2](e2) (axes 0 = X, 1 = Y, 2 = Z; Tait-Bryan
// such as Z X Y, or proper such as X Y X), of the two decompositions the one nearest `previous`, each angle moved
// by whole turns to lie within π of its previous value.
std::array<double, 3> ContinuousEulerAngles(const Eigen::Matrix3d& r, const std::array<int, 3>& axes,
                                            const std::array<double, 3>& previous);

}  // namespace keysketch::io
