// Poses files (docs/poses.md): the reconstructed keyframes — per keyframe the labels, the scale, the chosen
// pose's 3D joints and bone directions, how many poses were valid, and the single-bone flips.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::io {

// One keyframe as JSON (`source` is the figure it came from).
nlohmann::json KeyframeToJson(const Skeleton& skeleton, const Keyframe& keyframe, const std::string& source);
// A whole sequence as a poses file.
nlohmann::json PosesToJson(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                           const std::vector<std::string>& sources);

}  // namespace keysketch::io
