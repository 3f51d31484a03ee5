#include "keysketch/io/choices_file.h"

#include <set>

#include "keysketch/io/json_file.h"
#include "keysketch/io/limits.h"
#include "pins_json.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

Result<std::vector<KeyframeChoice>> FromJson(const json& j, const std::string& name, const Skeleton& skeleton,
                                             int keyframe_count) {
  JsonReader r(name);
  auto fail = [&]() { return Error{r.error()}; };
  if (!r.Object(j, "") || !r.OnlyKnown(j, "", {"keysketch_choices", "template", "keyframes"})) return fail();
  if (!r.Version(j, "keysketch_choices", 1)) return fail();
  if (const json* t = r.Member(j, "", "template", false)) {
    std::string name_in_file;
    if (!r.String(*t, "/template", &name_in_file)) return fail();
    if (name_in_file != skeleton.name) {
      r.Fail("/template", "choices for template `" + name_in_file + "`, not `" + skeleton.name + "`");
      return fail();
    }
  }
  const json* keyframes = r.Member(j, "", "keyframes", true);
  if (!keyframes || !r.Array(*keyframes, "/keyframes")) return fail();
  if (keyframes->size() > static_cast<size_t>(kMaxKeyframes)) {
    r.Fail("/keyframes", std::to_string(keyframes->size()) + " keyframes; at most " + std::to_string(kMaxKeyframes));
    return fail();
  }
  std::vector<KeyframeChoice> choices(std::max(keyframe_count, 0));
  std::set<long long> seen;
  for (size_t i = 0; i < keyframes->size(); ++i) {
    const std::string place = "/keyframes/" + std::to_string(i);
    const json& k = (*keyframes)[i];
    if (!r.Object(k, place) || !r.OnlyKnown(k, place, {"keyframe", "labels", "pins", "turn_around"})) return fail();
    const json* index = r.Member(k, place, "keyframe", true);
    long long key = 0;
    if (!index || !r.Integer(*index, place + "/keyframe", &key)) return fail();
    if (key < 0 || key >= keyframe_count) {
      r.Fail(place + "/keyframe",
             "keyframe " + std::to_string(key) + " does not exist (there are " + std::to_string(keyframe_count) + ")");
      return fail();
    }
    if (!seen.insert(key).second) {
      r.Fail(place + "/keyframe", "keyframe " + std::to_string(key) + " appears twice");
      return fail();
    }
    KeyframeChoice& choice = choices[key];
    if (const json* labels = r.Member(k, place, "labels", false)) {
      if (!r.Array(*labels, place + "/labels")) return fail();
      if (static_cast<int>(labels->size()) != skeleton.joint_count()) {
        r.Fail(place + "/labels", std::to_string(labels->size()) + " labels; template `" + skeleton.name + "` has " +
                                      std::to_string(skeleton.joint_count()) + " joints");
        return fail();
      }
      Labeling labeling;
      for (size_t l = 0; l < labels->size(); ++l) {
        std::string joint;
        if (!r.String((*labels)[l], place + "/labels/" + std::to_string(l), &joint)) return fail();
        const int index_of = skeleton.FindJoint(joint);
        if (index_of < 0) {
          r.Fail(place + "/labels/" + std::to_string(l), "unknown joint '" + joint + "'");
          return fail();
        }
        for (size_t earlier = 0; earlier < labeling.size(); ++earlier) {
          if (labeling[earlier] == index_of) {
            r.Fail(place + "/labels/" + std::to_string(l),
                   "joint '" + joint + "' is already the label of figure joint " + std::to_string(earlier));
            return fail();
          }
        }
        labeling.push_back(index_of);
      }
      choice.labeling = labeling;
    }
    if (const json* turn = r.Member(k, place, "turn_around", false)) {
      if (!r.Bool(*turn, place + "/turn_around", &choice.turn_around)) return fail();
      if (choice.turn_around && choice.labeling) {
        r.Fail(place + "/turn_around", "given with labels, which already say which side is left");
        return fail();
      }
    }
    if (const json* pins = r.Member(k, place, "pins", false)) {
      if (!ReadPins(r, *pins, place + "/pins", skeleton, &choice.pins)) return fail();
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
