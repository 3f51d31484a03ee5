// The keyframe optimization in `keysketch reconstruct`: its one-line summary or warning, and the per-term costs for
// --verbose.
#pragma once

#include <ostream>

#include "keysketch/core/skeleton.h"
#include "keysketch/solve/keyframe_optimizer.h"

namespace keysketch::cli {

// One line: what was solved and how the cost fell, or, when the solve failed or did not converge, a warning that
// the unoptimized poses are kept. `verbose` adds each term's cost before and after, the problem's size and Ceres'
// summary line.
void PrintOptimization(std::ostream& out, const OptimizationResult& result, bool verbose);

}  // namespace keysketch::cli
