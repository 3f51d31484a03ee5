// The simulated user of `keysketch eval` (docs/evaluation.md), for one view of one clip: each keyframe is drawn
// with noise, labeled and posed as the app would; the user corrects it as an artist would (right-clicks until the
// labeling is right, after a turn around when that is fewer actions; then the thumbnail that helps most, while it
// helps by more than the click gain), and the view's keyframes are optimized together.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/eval/evaluation.h"

namespace keysketch::eval::internal {

using Joints = std::vector<Eigen::Vector3d>;

struct View {
  const Skeleton& skeleton;
  const EvaluationOptions& options;
  const DirectionPrior& prior;         // learned without the clip's own frames; empty when not learned
  const std::string& clip_name;        // for messages
  const std::vector<double>& lengths;  // the clip's median bone lengths, metres
  double height = 1;                   // the figure's size (head to ankle), metres: errors are fractions of it
  std::vector<Joints> truth;           // the keyframes' true poses turned to the view, metres, in time order
  std::vector<int> error_joints;       // the joints errors are measured on (EvaluationOptions::error_joints)
};

// The view's tally; the drawings' noise is drawn from `random`, keyframe by keyframe.
Result<Tally> SimulateView(const View& view, std::mt19937* random);

}  // namespace keysketch::eval::internal
