#include "choices_json.h"

#include "keysketch/io/message_text.h"

namespace keysketch::io {

bool ReadLabels(JsonReader& r, const nlohmann::json& labels, const std::string& place, const Skeleton& skeleton,
                Labeling* out) {
  out->clear();
  for (size_t l = 0; l < labels.size(); ++l) {
    const std::string at = place + "/" + std::to_string(l);
    std::string joint;
    if (!r.String(labels[l], at, &joint)) return false;
    const int index = skeleton.FindJoint(joint);
    if (index < 0) return r.Fail(at, "unknown joint " + QuoteForMessage(joint));
    for (size_t earlier = 0; earlier < out->size(); ++earlier) {
      if ((*out)[earlier] == index) {
        return r.Fail(
            at, "joint " + QuoteForMessage(joint) + " is already the label of figure joint " + std::to_string(earlier));
      }
    }
    out->push_back(index);
  }
  return true;
}

bool ReadPins(JsonReader& r, const nlohmann::json& pins, const std::string& place, const Skeleton& skeleton,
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
