// A reconstructed sequence as plain data, what a poses file holds (docs/poses.md): per keyframe its labels and
// scale, the chosen pose's bone directions and 3D joints, how many poses kept the limits, and the best pose with
// each single bone flipped; and, when the chosen poses were optimized together, what the solve did.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/keyframe_choice.h"

namespace keysketch {

// The depth direction of each bone: toward[b] is true when bone b's child joint is nearer the viewer (+Z) than
// its parent joint.
using BoneSigns = std::vector<bool>;

// The best pose with one bone flipped, the other pins kept.
struct PosedFlip {
  int bone = -1;
  bool within_limits = false;
  double log_preference = 0;
  BoneSigns signs;
};

struct PosedKeyframe {
  std::string figure;          // the drawing it was read from, as named on the command line or in the project
  Labeling labels;             // the template joint of each figure joint
  int labelings = 0;           // how many labelings the figure has
  double scale = 0;            // pixels per template unit
  std::vector<int> stretched;  // bones drawn longer than the template's, in bone order
  double valid_poses = 0;      // poses within the limits and pins
  bool within_limits = false;
  double log_preference = 0;
  BonePins pins;                           // empty (none pinned) or one per bone
  BoneSigns signs;                         // the chosen pose
  std::vector<Eigen::Vector3d> joints;     // the chosen pose's, template units (X right, Y up, Z to the viewer)
  std::vector<Eigen::Vector3d> optimized;  // after the optimization converged; else empty
  std::vector<PosedFlip> flips;            // one per bone, in bone order
};

// What the optimization of the chosen poses did (docs/optimization.md).
struct PosesOptimization {
  double squashiness = 0;
  double coincidence_epsilon = 0;
  double touch_epsilon = 0;
  bool converged = false;
  std::string message;  // why not, when !converged
  double cost_before = 0;
  double cost_after = 0;
  int iterations = 0;
};

struct Poses {
  std::vector<PosedKeyframe> keyframes;
  std::optional<PosesOptimization> optimization;  // none when the poses were not optimized
};

}  // namespace keysketch
