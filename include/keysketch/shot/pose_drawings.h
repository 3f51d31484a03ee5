// Drawn keyframes posed in one go, as `keysketch reconstruct` and `keysketch poses` pose figure files and pages:
// each labeled, reconstructed and ranked with coherence to the one before, honouring the given choices, then the
// chosen poses optimized together. A Shot does the same for a project, recomputing only what an edit changed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "keysketch/solve/sequence.h"

namespace keysketch {

struct PosedDrawings {
  std::vector<Keyframe> keyframes;                 // one per figure
  std::optional<OptimizationResult> optimization;  // when optimized: the solve (converged or not, and why)
};

// `names` name the figures in messages. Without `optimizer` the chosen poses are left as ranked. Fails on the
// first figure that cannot be labeled or reconstructed, or on a problem the optimizer cannot be set up for.
Result<PosedDrawings> PoseDrawings(const Skeleton& skeleton, const std::vector<Figure>& figures,
                                   const std::vector<std::string>& names, const std::vector<KeyframeChoice>& choices,
                                   const SequenceOptions& options, const std::optional<OptimizerOptions>& optimizer);

}  // namespace keysketch
