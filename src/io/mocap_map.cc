// Joint maps: reading the JSON files (format in docs/mocap-maps.md), choosing one for a clip by its joint names,
// and turning a frame into template joint positions in metres, Y up.
#include "keysketch/io/mocap_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_set>

#include "json_file.h"

namespace keysketch::io {
namespace {

using Json = nlohmann::ordered_json;  // Keeps the file's joint order, so maps list joints as their authors wrote them.

Error MapError(const std::string& path, const std::string& pointer, const std::string& reason) {
  return Error{path + ": " + pointer + ": " + reason};
}

Result<std::string> RequiredString(const Json& json, const std::string& key, const std::string& path) {
  const auto it = json.find(key);
  if (it == json.end()) return MapError(path, "/" + key, "missing");
  if (!it->is_string() || it->get<std::string>().empty()) {
    return MapError(path, "/" + key, "must be a non-empty string");
  }
  return it->get<std::string>();
}

Result<MocapMap> JointsFromJson(const Json& json, const std::string& path, MocapMap map);

// A rig's map (`units_required` false) may leave out the unit, up axis and translation rule: the rig's own rest
// pose gives its size and axes (retarget/bone_map.h).
Result<MocapMap> MapFromJson(const Json& json, const std::string& path, bool units_required) {
  if (!json.is_object()) return MapError(path, "", "must be a JSON object");
  static const std::set<std::string> kKeys = {
      "name", "template", "metres_per_unit", "up_axis", "non_root_translation", "joints", "notes"};
  for (const auto& [key, value] : json.items()) {
    // Unknown keys are usually typos ("metre_per_unit"); silently ignoring one would change the figure.
    if (!kKeys.contains(key)) return MapError(path, "/" + key, "unknown key");
  }
  if (const auto it = json.find("notes"); it != json.end() && !it->is_string()) {
    return MapError(path, "/notes", "must be a string");
  }

  MocapMap map;
  Result<std::string> name = RequiredString(json, "name", path);
  if (!name) return Error{name.error()};
  map.name = *name;
  Result<std::string> template_name = RequiredString(json, "template", path);
  if (!template_name) return Error{template_name.error()};
  map.template_name = *template_name;

  if (!units_required && !json.contains("metres_per_unit") && !json.contains("up_axis") &&
      !json.contains("non_root_translation")) {
    return JointsFromJson(json, path, std::move(map));
  }
  const auto unit = json.find("metres_per_unit");
  if (unit == json.end()) return MapError(path, "/metres_per_unit", "missing");
  if (!unit->is_number() || !std::isfinite(unit->get<double>()) || unit->get<double>() <= 0) {
    return MapError(path, "/metres_per_unit", "must be a positive number");
  }
  map.metres_per_unit = unit->get<double>();

  Result<std::string> up = RequiredString(json, "up_axis", path);
  if (!up) return Error{up.error()};
  if (*up != "Y" && *up != "Z") return MapError(path, "/up_axis", "must be \"Y\" or \"Z\", not \"" + *up + "\"");
  map.up_axis = (*up)[0];

  Result<std::string> non_root = RequiredString(json, "non_root_translation", path);
  if (!non_root) return Error{non_root.error()};
  if (*non_root == "replace_offset") {
    map.non_root = NonRootTranslation::kReplaceOffset;
  } else if (*non_root == "ignore") {
    map.non_root = NonRootTranslation::kIgnore;
  } else {
    return MapError(path, "/non_root_translation",
                    "must be \"replace_offset\" or \"ignore\", not \"" + *non_root + "\"");
  }
  return JointsFromJson(json, path, std::move(map));
}

// The "joints" object: template joint → source joint, each source used once.
Result<MocapMap> JointsFromJson(const Json& json, const std::string& path, MocapMap map) {
  const auto joints = json.find("joints");
  if (joints == json.end()) return MapError(path, "/joints", "missing");
  if (!joints->is_object() || joints->empty()) {
    return MapError(path, "/joints", "must be a non-empty object (template joint: source joint)");
  }
  std::unordered_set<std::string> sources;
  for (const auto& [template_joint, source] : joints->items()) {
    const std::string pointer = "/joints/" + template_joint;
    if (!source.is_string() || source.get<std::string>().empty()) {
      return MapError(path, pointer, "must be a non-empty string (a source joint name)");
    }
    // Two template joints on one source joint would give a zero-length bone.
    if (!sources.insert(source.get<std::string>()).second) {
      return MapError(path, pointer, "source joint \"" + source.get<std::string>() + "\" is used twice");
    }
    map.joints.emplace_back(template_joint, source.get<std::string>());
  }
  return map;
}

// Index of the first non-End-Site joint with this name, or -1.
int FindJoint(const BvhClip& clip, const std::string& name) {
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    if (!clip.joints[j].end_site && clip.joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

Result<MocapMap> ParseMap(const std::string& text, const std::string& name, bool units_required) {
  // The shared parser first: it says where (line and column) and why, names a number that is not finite and
  // refuses a key given twice. Maps are small; the ordered parse below keeps the file's order.
  if (Result<nlohmann::json> checked = ParseJson(text, name); !checked) return Error{checked.error()};
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::exception&) {  // Caught here: no exception leaves the module.
    return Error{name + ": not valid JSON"};
  }
  return MapFromJson(json, name, units_required);
}

Result<MocapMap> ReadMap(const std::string& path, bool units_required) {
  Result<std::string> text = ReadJsonText(path);  // with the size limit of every JSON file
  if (!text) return Error{text.error()};
  return ParseMap(*text, path, units_required);
}

Result<std::vector<MocapMap>> ReadMaps(const std::string& folder, bool units_required) {
  std::error_code ec;
  std::vector<std::filesystem::path> paths;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".json" && it->is_regular_file()) paths.push_back(it->path());
  }
  if (ec) return Error{folder + ": cannot list joint maps (" + ec.message() + ")"};
  if (paths.empty()) return Error{folder + ": no joint maps (*.json)"};
  std::sort(paths.begin(), paths.end());
  std::vector<MocapMap> maps;
  for (const auto& path : paths) {
    Result<MocapMap> map = ReadMap(path.string(), units_required);
    if (!map) return Error{map.error()};
    for (const MocapMap& other : maps) {
      if (other.name == map->name) return Error{path.string() + ": /name: \"" + map->name + "\" is used twice"};
    }
    maps.push_back(std::move(*map));
  }
  return maps;
}

}  // namespace

Result<MocapMap> ReadMocapMap(const std::string& path) { return ReadMap(path, true); }
Result<MocapMap> ParseMocapMap(const std::string& text, const std::string& name) { return ParseMap(text, name, true); }
Result<std::vector<MocapMap>> ReadMocapMaps(const std::string& folder) { return ReadMaps(folder, true); }
Result<MocapMap> ReadRigMap(const std::string& path) { return ReadMap(path, false); }
Result<MocapMap> ParseRigMap(const std::string& text, const std::string& name) { return ParseMap(text, name, false); }
Result<std::vector<MocapMap>> ReadRigMaps(const std::string& folder) { return ReadMaps(folder, false); }

Result<MocapMap> SelectMocapMap(const std::vector<MocapMap>& maps, const BvhClip& clip, const std::string& clip_name) {
  std::unordered_set<std::string> clip_joints;
  for (const BvhJoint& joint : clip.joints) {
    if (!joint.end_site) clip_joints.insert(joint.name);
  }
  const MocapMap* best = nullptr;
  const MocapMap* tied = nullptr;
  const MocapMap* nearest = nullptr;  // For the message when none fits: the map missing the fewest joints.
  std::vector<std::string> nearest_missing;
  for (const MocapMap& map : maps) {
    std::vector<std::string> missing;
    for (const auto& [template_joint, source] : map.joints) {
      if (!clip_joints.contains(source)) missing.push_back(source);
    }
    if (missing.empty()) {
      if (best == nullptr || map.joints.size() > best->joints.size()) {
        best = &map;
        tied = nullptr;
      } else if (map.joints.size() == best->joints.size()) {
        tied = &map;
      }
    } else if (nearest == nullptr || missing.size() < nearest_missing.size()) {
      nearest = &map;
      nearest_missing = std::move(missing);
    }
  }
  if (best != nullptr && tied != nullptr) {
    return Error{clip_name + ": joint maps " + best->name + " and " + tied->name +
                 " both fit this skeleton with as many joints; make their joint names tell the conventions apart"};
  }
  if (best != nullptr) return *best;

  std::string message = clip_name + ": no joint map fits skeleton (";
  int shown = 0;
  for (const BvhJoint& joint : clip.joints) {
    if (joint.end_site) continue;
    if (shown == 6) {
      message += ", ...";
      break;
    }
    message += (shown++ > 0 ? ", " : "") + joint.name;
  }
  message += "; " + std::to_string(clip_joints.size()) + " joints)";
  if (nearest != nullptr) {
    message += "; nearest is " + nearest->name + ", which lacks ";
    for (size_t k = 0; k < nearest_missing.size() && k < 4; ++k) message += (k > 0 ? ", " : "") + nearest_missing[k];
    if (nearest_missing.size() > 4) message += ", ...";
  }
  return Error{message};
}

Eigen::Vector3d MetresYUpFromFile(const MocapMap& map, const Eigen::Vector3d& file_point) {
  const Eigen::Vector3d metres = file_point * map.metres_per_unit;
  // Z up → Y up is a -90° turn about X: (x, y, z) → (x, z, −y). A rotation, not a mirror, so left stays left.
  if (map.up_axis == 'Z') return {metres.x(), metres.z(), -metres.y()};
  return metres;
}

Result<std::vector<Eigen::Vector3d>> MapFrame(const BvhClip& clip, const MocapMap& map, int frame,
                                              const std::vector<std::string>& template_joints) {
  if (frame < 0 || frame >= clip.frame_count()) {
    return Error{"joint map " + map.name + ": frame " + std::to_string(frame) + " is out of range (the clip has " +
                 std::to_string(clip.frame_count()) + " frames)"};
  }
  std::vector<int> source_indices;
  source_indices.reserve(template_joints.size());
  for (const std::string& template_joint : template_joints) {
    const auto it = std::find_if(map.joints.begin(), map.joints.end(),
                                 [&](const auto& pair) { return pair.first == template_joint; });
    if (it == map.joints.end()) {
      return Error{"joint map " + map.name + " has no source joint for template joint '" + template_joint + "'"};
    }
    const int index = FindJoint(clip, it->second);
    if (index < 0) {
      return Error{"joint map " + map.name + ": the clip has no joint '" + it->second + "' (for template joint '" +
                   template_joint + "')"};
    }
    source_indices.push_back(index);
  }
  const std::vector<Eigen::Vector3d> file_positions = BvhWorldPositions(clip, frame, map.non_root);
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(source_indices.size());
  for (int index : source_indices) positions.push_back(MetresYUpFromFile(map, file_positions[index]));
  return positions;
}

Result<std::vector<std::string>> ListBvhClips(const std::string& path) {
  namespace fs = std::filesystem;
  std::vector<std::string> clips;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    clips.push_back(path);
  } else if (fs::is_directory(path, ec)) {
    for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (it->is_regular_file() && it->path().extension() == ".bvh") clips.push_back(it->path().string());
    }
    if (ec) return Error{path + ": cannot read the folder (" + ec.message() + ")"};
  } else {
    return Error{path + ": no such file or folder"};
  }
  std::sort(clips.begin(), clips.end());
  if (clips.empty()) return Error{path + ": no .bvh clips found"};
  return clips;
}

}  // namespace keysketch::io
