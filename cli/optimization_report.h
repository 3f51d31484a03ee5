// The keyframe optimization in `keysketch reconstruct`: its one-line summary or warning, the per-term costs for
// --verbose, and the optimized joints in the poses file (docs/poses.md).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "keysketch/core/skeleton.h"
#include "keysketch/solve/keyframe_optimizer.h"

namespace keysketch::cli {

// One line: what was solved and how the cost fell, or, when the solve failed or did not converge, a warning that
// the unoptimized poses are kept. `verbose` adds each term's cost before and after, the problem's size and Ceres'
// summary line.
void PrintOptimization(std::ostream& out, const OptimizationResult& result, const ProblemSize& size, bool verbose);

// Puts the optimized joints into a poses file made by io::PosesToJson: each keyframe's "joints" become the optimized
// ones and the chosen pose's move to "joints_unoptimized"; a top-level "optimization" says what was solved. When
// the solve did not converge the joints are left as they were and "optimization" says why.
void AddOptimization(nlohmann::json* poses, const Skeleton& skeleton, const OptimizationResult& result,
                     const OptimizerOptions& options);

}  // namespace keysketch::cli
