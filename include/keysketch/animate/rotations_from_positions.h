// Joint rotations from joint positions, by the twist convention of docs/export.md: each bone's rotation takes its
// rest direction to its posed one, and its turn about itself is fixed by
//   - the root: the body frame whose lateral joints are nearest the root (human: the hip line and the spine);
//   - a bone along a body frame's up vector: that frame's lateral line (the spine: the shoulder line);
//   - a bone along a body frame's lateral vector: that frame's up vector (clavicles, pelvis bones: the spine);
//   - a bone whose child joint is a hinge (a bone with a rest-pose bend axis): the bend plane, so the hinge
//     bone's own rotation is about the bend-plane normal alone (upper arms, thighs); near-straight hinges blend
//     into the next rule;
//   - every other bone: no twist relative to its parent (the shortest turn from where the parent carries it).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::animate {

// Hinges bent less than this (radians) take the no-twist reference; from here to kBendPlaneFull they blend.
inline constexpr double kBendPlaneNone = 3 * 0.017453292519943295;
inline constexpr double kBendPlaneFull = 20 * 0.017453292519943295;

// The pose (rotations and bone lengths) whose forward kinematics gives back `joints` (J points, world, template
// order). The skeleton must have a rest pose. A bone of zero length keeps the direction its parent carries it in.
AnimationPose RotationsFromPositions(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& joints);

}  // namespace keysketch::animate
