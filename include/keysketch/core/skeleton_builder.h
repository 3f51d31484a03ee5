// BuildSkeleton: validates a RawTemplate once and turns it into a Skeleton.
#pragma once

#include <string>

#include "keysketch/core/raw_template.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch {

// Checks names, the tree (one root, every other joint reached by exactly one bone, no cycles), lengths (positive,
// finite), left/right pairs, frames and limits (known bones and frames, finite ranges with min < max).
// `source` names the template in messages: "human.json: /limits/2/bones/0: unknown bone 'l_uper_arm'".
Result<Skeleton> BuildSkeleton(const RawTemplate& raw, const std::string& source);

}  // namespace keysketch
