#include "keysketch/shot/pose_drawings.h"

namespace keysketch {

Result<PosedDrawings> PoseDrawings(const Skeleton& skeleton, const std::vector<Figure>& figures,
                                   const std::vector<std::string>& names, const std::vector<KeyframeChoice>& choices,
                                   const SequenceOptions& options, const std::optional<OptimizerOptions>& optimizer) {
  Result<std::vector<Keyframe>> keys = ReconstructSequence(skeleton, figures, names, choices, options);
  if (!keys) return Error{keys.error()};
  PosedDrawings posed;
  posed.keyframes = std::move(*keys);
  if (optimizer) {
    Result<OptimizationResult> solved = OptimizeKeyframes(skeleton, posed.keyframes, *optimizer);
    if (!solved) return Error{solved.error()};
    posed.optimization = std::move(*solved);
  }
  return posed;
}

}  // namespace keysketch
