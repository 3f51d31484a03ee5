// Reconstructed keyframes as a poses file's content (keysketch/core/poses.h): what `keysketch reconstruct` and
// `keysketch poses` write, for figure files and projects alike.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/poses.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "keysketch/solve/sequence.h"

namespace keysketch {

// One keyframe; `figure` names the drawing it was read from.
PosedKeyframe ToPosedKeyframe(const Skeleton& skeleton, const Keyframe& keyframe, const std::string& figure);

// A sequence, one figure name per keyframe; with `optimized`, what the solve did (`options` as it was given) and,
// when it converged, each keyframe's optimized joints.
Poses ToPoses(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes, const std::vector<std::string>& figures,
              const OptimizationResult* optimized, const OptimizerOptions& options);

}  // namespace keysketch
