// Readable tables of a keyframe's poses for the terminal.
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::cli {

// The keyframe's labeling, scale, valid count, best pose (bone directions and joints) and, when `flips`, the
// single-bone flips. With `optimized` (the keyframe's joints after the optimization), the table shows those joints
// and their bones' depth offsets — what the poses file holds — instead of the chosen pose's.
void PrintKeyframe(std::ostream& out, const Skeleton& skeleton, const Keyframe& key, const std::string& source,
                   bool flips, const std::vector<Eigen::Vector3d>* optimized = nullptr);

}  // namespace keysketch::cli
