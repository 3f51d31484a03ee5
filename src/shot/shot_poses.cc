#include "keysketch/shot/shot_poses.h"

namespace keysketch {

PosedKeyframe ToPosedKeyframe(const Skeleton& skeleton, const Keyframe& keyframe, const std::string& figure) {
  const RankedPose& best = keyframe.search.best;
  PosedKeyframe posed;
  posed.figure = figure;
  posed.labels = keyframe.labelings[keyframe.labeling];
  posed.labelings = static_cast<int>(keyframe.labelings.size());
  posed.scale = keyframe.reconstruction.scale;
  posed.stretched = keyframe.reconstruction.StretchedBones();
  posed.valid_poses = keyframe.search.valid_count;
  posed.within_limits = best.within_limits;
  posed.log_preference = best.score.log_preference;
  posed.pins = keyframe.pins;
  posed.signs = best.signs;
  posed.joints = keyframe.JointPositions(skeleton);
  for (const FlipSuggestion& flip : keyframe.search.flips) {
    posed.flips.push_back({flip.bone, flip.pose.within_limits, flip.pose.score.log_preference, flip.pose.signs});
  }
  return posed;
}

Poses ToPoses(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes, const std::vector<std::string>& figures,
              const OptimizationResult* optimized, const OptimizerOptions& options) {
  Poses poses;
  for (size_t k = 0; k < keyframes.size(); ++k)
    poses.keyframes.push_back(ToPosedKeyframe(skeleton, keyframes[k], figures[k]));
  if (!optimized) return poses;
  const OptimizationResult& r = *optimized;
  poses.optimization = PosesOptimization{r.squashiness,
                                         options.coincidence_epsilon,
                                         options.touch_epsilon,
                                         r.converged,
                                         r.converged ? "" : r.message,
                                         r.Total(r.cost_before),
                                         r.Total(r.cost_after),
                                         r.iterations};
  if (r.converged) {
    for (size_t k = 0; k < r.joints.size() && k < poses.keyframes.size(); ++k)
      poses.keyframes[k].optimized = r.joints[k];
  }
  return poses;
}

}  // namespace keysketch
