// Brute force over all 2^n poses: the reference that PoseSearch must agree with, for tests and benchmarks of
// small skeletons (n ≤ kMaxBruteForceBones).
#pragma once

#include "keysketch/solve/pose_search.h"

namespace keysketch {

inline constexpr int kMaxBruteForceBones = 24;

// Same outputs as PoseSearch::Run, by scoring every pose with PoseModel::Score.
SearchResult BruteForceSearch(const PoseModel& model, const BonePins& pins);

}  // namespace keysketch
