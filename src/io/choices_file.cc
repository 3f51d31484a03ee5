#include "keysketch/io/choices_file.h"

#include <set>

#include "choices_json.h"
#include "json_file.h"
#include "keysketch/core/limits.h"
#include "keysketch/io/message_text.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

// A template joint's name per drawn joint, one per joint of the template.
bool ReadTemplateLabels(JsonReader& r, const json& labels, const std::string& place, const Skeleton& skeleton,
                        Labeling* labeling) {
  if (!r.Array(labels, place)) return false;
  if (static_cast<int>(labels.size()) != skeleton.joint_count()) {
    return r.Fail(place, std::to_string(labels.size()) + " labels; template `" + skeleton.name + "` has " +
                             std::to_string(skeleton.joint_count()) + " joints");
  }
  return ReadLabels(r, labels, place, skeleton, labeling);
}

// One keyframe's entry: which keyframe (each once), its labels or turn around, its pins.
bool ReadChoice(JsonReader& r, const json& k, const std::string& place, const Skeleton& skeleton,
                std::set<long long>* seen, std::vector<KeyframeChoice>* choices) {
  if (!r.Object(k, place) || !r.OnlyKnown(k, place, {"keyframe", "labels", "pins", "turn_around"})) return false;
  const json* index = r.Member(k, place, "keyframe", true);
  long long key = 0;
  if (!index || !r.Integer(*index, place + "/keyframe", &key)) return false;
  const long long count = static_cast<long long>(choices->size());
  if (key < 0 || key >= count) {
    return r.Fail(place + "/keyframe",
                  "keyframe " + std::to_string(key) + " does not exist (there are " + std::to_string(count) + ")");
  }
  if (!seen->insert(key).second)
    return r.Fail(place + "/keyframe", "keyframe " + std::to_string(key) + " appears twice");
  KeyframeChoice& choice = (*choices)[key];
  if (const json* labels = r.Member(k, place, "labels", false)) {
    Labeling labeling;
    if (!ReadTemplateLabels(r, *labels, place + "/labels", skeleton, &labeling)) return false;
    choice.labeling = std::move(labeling);
  }
  if (const json* turn = r.Member(k, place, "turn_around", false)) {
    if (!r.Bool(*turn, place + "/turn_around", &choice.turn_around)) return false;
    if (choice.turn_around && choice.labeling) {
      return r.Fail(place + "/turn_around", "given with labels, which already say which side is left");
    }
  }
  if (const json* pins = r.Member(k, place, "pins", false)) {
    if (!ReadPins(r, *pins, place + "/pins", skeleton, &choice.pins)) return false;
  }
  return true;
}

Result<std::vector<KeyframeChoice>> FromJson(const json& j, const std::string& name, const Skeleton& skeleton,
                                             int keyframe_count) {
  JsonReader r(name);
  if (!r.Object(j, "") || !r.OnlyKnown(j, "", {"keysketch_choices", "template", "keyframes"}) ||
      !r.Version(j, "keysketch_choices", 1)) {
    return Error{r.error()};
  }
  if (const json* t = r.Member(j, "", "template", false)) {
    std::string name_in_file;
    if (!r.String(*t, "/template", &name_in_file)) return Error{r.error()};
    if (name_in_file != skeleton.name) {
      r.Fail("/template", "choices for template `" + name_in_file + "`, not `" + skeleton.name + "`");
      return Error{r.error()};
    }
  }
  const json* keyframes = r.Member(j, "", "keyframes", true);
  if (!keyframes || !r.Array(*keyframes, "/keyframes")) return Error{r.error()};
  if (keyframes->size() > static_cast<size_t>(kMaxKeyframes)) {
    r.Fail("/keyframes", std::to_string(keyframes->size()) + " keyframes; at most " + std::to_string(kMaxKeyframes));
    return Error{r.error()};
  }
  std::vector<KeyframeChoice> choices(std::max(keyframe_count, 0));
  std::set<long long> seen;
  for (size_t i = 0; i < keyframes->size(); ++i) {
    if (!ReadChoice(r, (*keyframes)[i], "/keyframes/" + std::to_string(i), skeleton, &seen, &choices)) {
      return Error{r.error()};
    }
  }
  return choices;
}

}  // namespace

Result<std::vector<KeyframeChoice>> ParseChoices(const std::string& json_text, const std::string& name,
                                                 const Skeleton& skeleton, int keyframe_count) {
  Result<json> j = ParseJson(json_text, name);
  if (!j) return Error{j.error()};
  return FromJson(*j, name, skeleton, keyframe_count);
}

Result<std::vector<KeyframeChoice>> ReadChoices(const std::string& path, const Skeleton& skeleton, int keyframe_count) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  return FromJson(*j, path, skeleton, keyframe_count);
}

}  // namespace keysketch::io
