// Keyframes drawn from known 3D poses and reconstructed with their true bone directions pinned: for tests of the
// keyframe optimizer, which starts where the user's choices leave off.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <random>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::testing {

using Poses = std::vector<std::vector<Eigen::Vector3d>>;  // per keyframe, J joints (template units, Y up)

struct DrawOptions {
  double scale_px = 300;      // pixels per template unit
  double jitter = 0;          // σ of each drawn joint's error, as a fraction of the figure's drawn height
  bool robust_scale = false;  // reconstruct with the robust scale (default pipeline) instead of the true one
};

// Draws every pose (orthographic, along −Z), jitters the drawn joints, and reconstructs the sequence with each
// bone pinned to its true towards/away direction. `edit`, when given, may move drawn points (pixels) before
// reconstruction, e.g. to draw two joints touching.
Result<std::vector<Keyframe>> ReconstructWithTrueSigns(
    const Skeleton& skeleton, const Poses& poses, const DrawOptions& options, std::mt19937* random,
    const std::function<void(int keyframe, std::vector<Eigen::Vector2d>* joints_px)>& edit = nullptr);

// Joints from a root position and one direction per bone (normalised here), lengths from the skeleton.
std::vector<Eigen::Vector3d> PoseFromDirections(const Skeleton& skeleton, const Eigen::Vector3d& root,
                                                const std::vector<Eigen::Vector3d>& directions);

// Bone directions of `human` standing facing the viewer, arms and legs a little off the image plane.
std::vector<Eigen::Vector3d> StandingDirections(const Skeleton& human);

// Two-bone inverse kinematics: the middle joint for a chain from `start` reaching `end` with lengths a and b,
// bending towards `hint`.
Eigen::Vector3d MiddleJoint(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double a, double b,
                            const Eigen::Vector3d& hint);

// A smooth motion of `human`, `count` keyframes: every bone's direction turning steadily (slerp) between random
// standing poses four keyframes apart, the root drifting slowly — a stand-in for a drawn sequence.
Poses SmoothMotion(const Skeleton& human, int count, uint32_t seed);

// The drawn height (template units) of a sequence: the median over keyframes of bounding-box height / scale.
double FigureHeight(const std::vector<Keyframe>& keyframes);

}  // namespace keysketch::testing
