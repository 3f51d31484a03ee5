// The `pins` object that choices files and project files share: bone name → "toward" or "away".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "json_file.h"
#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Reads `pins` (at `place`) into one pin per bone of `skeleton`; false, with the failure recorded in `r`, on a
// value that is not an object, an unknown bone or a direction other than "toward" and "away".
inline bool ReadPins(JsonReader& r, const nlohmann::json& pins, const std::string& place, const Skeleton& skeleton,
                     BonePins* out) {
  if (!r.Object(pins, place)) return false;
  out->assign(skeleton.bone_count(), Pin::kFree);
  for (auto it = pins.begin(); it != pins.end(); ++it) {
    const std::string pin_place = place + "/" + it.key();
    const int bone = skeleton.FindBone(it.key());
    if (bone < 0) return r.Fail(pin_place, "unknown bone '" + it.key() + "'");
    std::string direction;
    if (!r.String(it.value(), pin_place, &direction)) return false;
    if (direction == "toward") {
      (*out)[bone] = Pin::kToward;
    } else if (direction == "away") {
      (*out)[bone] = Pin::kAway;
    } else {
      return r.Fail(pin_place, "expected \"toward\" or \"away\", not \"" + direction + "\"");
    }
  }
  return true;
}

}  // namespace keysketch::io
