// A model of how a hand draws a known 3D pose: per-bone length error (propagating down the limb as it does on
// paper), joint jitter, and a per-keyframe scale drift; `sloppy` adds squash and stretch. Seeded, so runs repeat.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"

namespace keysketch::eval {

struct DrawingNoise {
  double joint_jitter = 0;  // σ of each joint's 2D offset, fraction of the figure's drawn height
  double length_error = 0;  // σ of each drawn bone's relative length error
  double scale_drift = 0;   // σ of each keyframe's relative scale
  double squash = 0;        // amplitude of squash and stretch: limbs scaled together by 1 ± squash per keyframe
  // The presets: exact, careful (σ 1% jitter, 5% lengths, 2% scale), sloppy (twice that, plus 15% squash).
  static bool FromPreset(const std::string& name, DrawingNoise* out);
};

// Draws one keyframe: `view_joints` are the pose's joints already in the view (metres, X right, Y up, Z towards the
// viewer); returns J pixel points (y down) at `px_per_m`, offset so the figure sits on a page. Bones are drawn
// parent first, each with its own length error, so an error carries to the joints below it. Two joints
// never coincide (one would be drawn on the other).
std::vector<Eigen::Vector2d> DrawWithNoise(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& view_joints,
                                           double px_per_m, const DrawingNoise& noise, std::mt19937* random);

}  // namespace keysketch::eval
