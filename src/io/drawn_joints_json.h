// Drawn joints in JSON, as figure files and projects hold them: an array of [x, y] pixel pairs.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "json_file.h"

namespace keysketch::io {

// The member `joints` of `object` (at `place`, required): at most `max_joints` pairs, each coordinate within
// kMaxDrawnCoordinate. False, with the reason recorded in `r`, otherwise.
bool ReadDrawnJoints(JsonReader& r, const nlohmann::json& object, const std::string& place, int max_joints,
                     std::vector<Eigen::Vector2d>* out);

}  // namespace keysketch::io
