// Choices files (docs/choices.md): the user's decisions per keyframe — the labeling and the pinned bones — so that
// a batch run reproduces what was chosen in the app.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Reads choices for `keyframe_count` keyframes of `skeleton`; keyframes not mentioned get no choices.
Result<std::vector<KeyframeChoice>> ReadChoices(const std::string& path, const Skeleton& skeleton, int keyframe_count);
Result<std::vector<KeyframeChoice>> ParseChoices(const std::string& json_text, const std::string& name,
                                                 const Skeleton& skeleton, int keyframe_count);

}  // namespace keysketch::io
