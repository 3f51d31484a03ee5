// Test and benchmark fixtures: synthetic skeletons of any size, and figures drawn from 3D poses.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/raw_template.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/reconstruction.h"

namespace keysketch::testing {

// A "centipede" of exactly `bones` bones (≥ 7): a root with two pelvis bones spanning a body frame, a spine
// chain, and two-bone legs on every spine joint; swing limits on the first legs, angle limits between each leg and
// its segment and between consecutive segments, unsigned hinges at the knees, a rigid pelvis. Every limit reads
// one bone, its parent and the frame's bones, as PoseSearch needs.
RawTemplate Centipede(int bones);

// The template from templates/<name>.json; aborts the test on failure.
Skeleton LoadBundled(const std::string& name);
Skeleton Build(const RawTemplate& raw);

// Joint positions (template units, Y up) for random bone directions: each bone turned from `rest_direction`
// by up to `max_angle_rad` (π: uniform on the sphere).
std::vector<Eigen::Vector3d> RandomPose(const Skeleton& skeleton, const std::vector<double>& lengths,
                                        std::mt19937* random, double max_angle_rad,
                                        const Eigen::Vector3d& rest_direction = -Eigen::Vector3d::UnitY());

// A human (template `human`) standing and facing the viewer, each bone turned from its standing direction by up
// to `max_angle_rad` at random: spine and neck up, clavicles and pelvis bones out to their side (a little down for
// the pelvis), limbs down. Left joints end up at +X.
std::vector<Eigen::Vector3d> RandomStandingHuman(const Skeleton& human, std::mt19937* random, double max_angle_rad);

// Orthographic drawing of a 3D pose seen along −Z: pixels = scale·(X, −Y) + offset; joints in template order and
// bones as the template's (so the figure's labeling is the identity).
Figure Draw(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& joints, double scale_px,
            const Eigen::Vector2d& offset_px = {500, 500});

// The bones' true depth directions of a 3D pose: toward[b] when its child joint is nearer the viewer (+Z).
BoneSigns TrueSigns(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& joints);

// Rotates a pose about the vertical (Y) axis through the origin by `azimuth_rad`.
std::vector<Eigen::Vector3d> RotateAboutY(const std::vector<Eigen::Vector3d>& joints, double azimuth_rad);

std::vector<double> RestLengths(const Skeleton& skeleton);

}  // namespace keysketch::testing
