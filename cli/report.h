// Readable tables of a keyframe's poses for the terminal.
#pragma once

#include <ostream>
#include <string>

#include "keysketch/core/skeleton.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::cli {

// The keyframe's labeling, scale, valid count, best pose (bone directions and joints) and, when `flips`, the
// single-bone flips.
void PrintKeyframe(std::ostream& out, const Skeleton& skeleton, const Keyframe& key, const std::string& source,
                   bool flips);

}  // namespace keysketch::cli
