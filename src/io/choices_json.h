// The artist's choices as choices files and project files both hold them: `labels` (a template joint's name per
// drawn joint) and `pins` (bone name → "toward" or "away").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "json_file.h"
#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Reads the `labels` array (at `place`, its size already checked by the caller) into a labeling: each name a joint
// of `skeleton`, each once. False, with the failure recorded in `r`, on an unknown or repeated joint.
bool ReadLabels(JsonReader& r, const nlohmann::json& labels, const std::string& place, const Skeleton& skeleton,
                Labeling* out);

// Reads `pins` (at `place`) into one pin per bone of `skeleton`; false, with the failure recorded in `r`, on a
// value that is not an object, an unknown bone or a direction other than "toward" and "away".
bool ReadPins(JsonReader& r, const nlohmann::json& pins, const std::string& place, const Skeleton& skeleton,
              BonePins* out);

}  // namespace keysketch::io
