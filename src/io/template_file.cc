#include "keysketch/io/template_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include "json_file.h"
#include "keysketch/core/skeleton_builder.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/file_name.h"
#include "keysketch/io/message_text.h"
#include "keysketch/io/template_folders.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

class TemplateParser {
 public:
  explicit TemplateParser(const std::string& name) : r_(name) {}

  Result<RawTemplate> Parse(const json& j) {
    if (!Top(j)) return Error{r_.error()};
    return std::move(t_);
  }

 private:
  bool Strings(const json& j, const std::string& place, std::vector<std::string>* out) {
    if (!r_.Array(j, place)) return false;
    for (size_t i = 0; i < j.size(); ++i) {
      std::string s;
      if (!r_.String(j[i], place + "/" + std::to_string(i), &s)) return false;
      out->push_back(s);
    }
    return true;
  }

  template <size_t N>
  bool Fixed(const json& j, const std::string& place, std::array<std::string, N>* out) {
    if (!r_.Array(j, place)) return false;
    if (j.size() != N) return r_.Fail(place, "expected " + std::to_string(N) + " joint names");
    for (size_t i = 0; i < N; ++i) {
      if (!r_.String(j[i], place + "/" + std::to_string(i), &(*out)[i])) return false;
    }
    return true;
  }

  template <size_t N>
  bool Numbers(const json& j, const std::string& place, std::array<double, N>* out) {
    if (!r_.Array(j, place)) return false;
    if (j.size() != N) return r_.Fail(place, "expected " + std::to_string(N) + " numbers");
    for (size_t i = 0; i < N; ++i) {
      if (!r_.Number(j[i], place + "/" + std::to_string(i), &(*out)[i])) return false;
    }
    return true;
  }

  bool OptionalString(const json& j, const std::string& place, const char* key, std::string* out) {
    const json* m = r_.Member(j, place, key, false);
    return !m || r_.String(*m, place + "/" + key, out);
  }

  bool Top(const json& j) {
    if (!r_.Object(j, "")) return false;
    if (!r_.OnlyKnown(j, "",
                      {"keysketch_template", "name", "description", "joints", "root", "bones", "pairs", "frames",
                       "limits", "balance", "units", "notes", "rest_pose"})) {
      return false;
    }
    if (!r_.Version(j, "keysketch_template", 1)) return false;
    const json* name = r_.Member(j, "", "name", true);
    if (!name || !r_.String(*name, "/name", &t_.name)) return false;
    if (!OptionalString(j, "", "description", &t_.description)) return false;
    const json* joints = r_.Member(j, "", "joints", true);
    if (!joints || !Strings(*joints, "/joints", &t_.joints)) return false;
    const json* root = r_.Member(j, "", "root", true);
    if (!root || !r_.String(*root, "/root", &t_.root)) return false;
    const auto bone = [&](const json& e, const std::string& place) { return Bone(e, place); };
    const auto pair = [&](const json& e, const std::string& place) {
      return Fixed(e, place, &t_.pairs.emplace_back());
    };
    const auto frame = [&](const json& e, const std::string& place) { return Frame(e, place); };
    const auto limit = [&](const json& e, const std::string& place) { return Limit(e, place); };
    if (!EachOf(j, "bones", true, bone) || !EachOf(j, "pairs", false, pair) || !EachOf(j, "frames", false, frame) ||
        !EachOf(j, "limits", false, limit)) {
      return false;
    }
    if (const json* balance = r_.Member(j, "", "balance", false)) {
      if (!Balance(*balance)) return false;
    }
    if (const json* rest = r_.Member(j, "", "rest_pose", false)) {
      if (!RestPose(*rest)) return false;
    }
    return true;
  }

  // Calls read(element, place) on each element of the top-level array `key`; an absent optional one has none.
  template <typename Read>
  bool EachOf(const json& j, const char* key, bool required, const Read& read) {
    const json* array = r_.Member(j, "", key, required);
    if (!array) return !required;
    const std::string place = std::string("/") + key;
    if (!r_.Array(*array, place)) return false;
    for (size_t i = 0; i < array->size(); ++i) {
      if (!read((*array)[i], place + "/" + std::to_string(i))) return false;
    }
    return true;
  }

  // {"name": "...", "up": [joint, joint], "lateral": [joint, joint]}
  bool Frame(const json& j, const std::string& place) {
    RawFrame frame;
    if (!r_.Object(j, place) || !r_.OnlyKnown(j, place, {"name", "up", "lateral"})) return false;
    const json* n = r_.Member(j, place, "name", true);
    const json* up = r_.Member(j, place, "up", true);
    const json* lateral = r_.Member(j, place, "lateral", true);
    if (!n || !up || !lateral || !r_.String(*n, place + "/name", &frame.name) ||
        !Fixed(*up, place + "/up", &frame.up) || !Fixed(*lateral, place + "/lateral", &frame.lateral)) {
      return false;
    }
    t_.frames.push_back(frame);
    return true;
  }

  // "balance": {"from": joint, "to": joint, "lateral": [joint, joint]}
  bool Balance(const json& j) {
    RawBalance b;
    if (!r_.Object(j, "/balance") || !r_.OnlyKnown(j, "/balance", {"from", "to", "lateral"})) return false;
    const json* from = r_.Member(j, "/balance", "from", true);
    const json* to = r_.Member(j, "/balance", "to", true);
    const json* lateral = r_.Member(j, "/balance", "lateral", true);
    if (!from || !to || !lateral || !r_.String(*from, "/balance/from", &b.from) ||
        !r_.String(*to, "/balance/to", &b.to) || !Fixed(*lateral, "/balance/lateral", &b.lateral)) {
      return false;
    }
    t_.balance = b;
    return true;
  }

  // "rest_pose": {"description": "...", "directions": {bone: [x, y, z]}, "bend_axes": {bone: [x, y, z]}}
  bool RestPose(const json& j) {
    RawRestPose rest;
    if (!r_.Object(j, "/rest_pose") ||
        !r_.OnlyKnown(j, "/rest_pose", {"description", "directions", "bend_axes", "notes"}) ||
        !OptionalString(j, "/rest_pose", "description", &rest.description)) {
      return false;
    }
    auto vectors = [&](const char* key, bool required, std::map<std::string, std::array<double, 3>>* out) {
      const std::string place = std::string("/rest_pose/") + key;
      const json* m = r_.Member(j, "/rest_pose", key, required);
      if (!m) return !required;
      if (!r_.Object(*m, place)) return false;
      for (const auto& [name, value] : m->items()) {
        if (!Numbers(value, place + "/" + name, &(*out)[name])) return false;
      }
      return true;
    };
    if (!vectors("directions", true, &rest.directions) || !vectors("bend_axes", false, &rest.bend_axes)) return false;
    t_.rest_pose = std::move(rest);
    return true;
  }

  bool Bone(const json& j, const std::string& place) {
    RawBone bone;
    if (!r_.Object(j, place) || !r_.OnlyKnown(j, place, {"name", "parent", "child", "length"})) return false;
    const json* name = r_.Member(j, place, "name", true);
    const json* parent = r_.Member(j, place, "parent", true);
    const json* child = r_.Member(j, place, "child", true);
    if (!name || !parent || !child || !r_.String(*name, place + "/name", &bone.name) ||
        !r_.String(*parent, place + "/parent", &bone.parent) || !r_.String(*child, place + "/child", &bone.child)) {
      return false;
    }
    if (const json* length = r_.Member(j, place, "length", false)) {
      double l;
      if (!r_.Number(*length, place + "/length", &l)) return false;
      bone.length = l;
    }
    t_.bones.push_back(bone);
    return true;
  }

  // A limit's type, and the members that type may have.
  bool LimitType(const json& j, const std::string& place, RawLimit* l) {
    if (!r_.Object(j, place)) return false;
    const json* type = r_.Member(j, place, "type", true);
    if (!type || !r_.String(*type, place + "/type", &l->type)) return false;
    if (l->type == "swing") {
      return r_.OnlyKnown(
          j, place, {"type", "joint", "bones", "frame", "pole", "zero", "toward", "ranges", "preferred", "source"});
    }
    if (l->type == "hinge") {
      return r_.OnlyKnown(j, place, {"type", "joint", "bones", "frame", "axis", "flexion", "preferred", "source"});
    }
    if (l->type == "twist") {
      return r_.OnlyKnown(j, place, {"type", "joint", "frame", "reference", "range", "preferred", "source"});
    }
    if (l->type == "angle") return r_.OnlyKnown(j, place, {"type", "joint", "a", "b", "range", "preferred", "source"});
    return r_.Fail(place + "/type",
                   "unknown limit type " + QuoteForMessage(l->type) + " (swing, hinge, twist or angle)");
  }

  // The limit's range (a swing's ranges) and preferred angle.
  bool LimitRange(const json& j, const std::string& place, RawLimit* l) {
    if (l->type != "swing") {
      const char* key = l->type == "hinge" ? "flexion" : "range";
      const json* m = r_.Member(j, place, key, true);
      if (!m || !Numbers(*m, place + "/" + key, &l->range)) return false;
      if (const json* p = r_.Member(j, place, "preferred", false)) {
        double pref;
        if (!r_.Number(*p, place + "/preferred", &pref)) return false;
        l->preferred = pref;
      }
      return true;
    }
    const json* ranges = r_.Member(j, place, "ranges", true);
    if (!ranges || !r_.Array(*ranges, place + "/ranges")) return false;
    for (size_t i = 0; i < ranges->size(); ++i) {
      std::array<double, 3> row;
      if (!Numbers((*ranges)[i], place + "/ranges/" + std::to_string(i), &row)) return false;
      l->ranges.push_back(row);
    }
    if (const json* p = r_.Member(j, place, "preferred", false)) {
      std::array<double, 2> pref;
      if (!Numbers(*p, place + "/preferred", &pref)) return false;
      l->preferred_swing = pref;
    }
    return true;
  }

  bool Limit(const json& j, const std::string& place) {
    RawLimit l;
    if (!LimitType(j, place, &l)) return false;
    if (!OptionalString(j, place, "joint", &l.joint) || !OptionalString(j, place, "frame", &l.frame) ||
        !OptionalString(j, place, "reference", &l.reference) || !OptionalString(j, place, "source", &l.source)) {
      return false;
    }
    const bool has_bones = l.type == "swing" || l.type == "hinge";
    if (const json* bones = r_.Member(j, place, "bones", has_bones)) {
      if (!Strings(*bones, place + "/bones", &l.bones)) return false;
    } else if (has_bones) {
      return false;
    }
    auto numbers3 = [&](const char* key, std::array<double, 3>* out, bool* present) {
      const json* m = r_.Member(j, place, key, false);
      if (present) *present = m != nullptr;
      return !m || Numbers(*m, place + "/" + key, out);
    };
    if (!numbers3("pole", &l.pole, nullptr) || !numbers3("zero", &l.zero, nullptr) ||
        !numbers3("toward", &l.toward, nullptr) || !numbers3("axis", &l.axis, &l.has_axis) ||
        !LimitRange(j, place, &l)) {
      return false;
    }
    if (l.type == "hinge" && l.has_axis && l.frame.empty()) return r_.Fail(place + "/axis", "an axis needs a frame");
    if (l.type == "angle") {
      const json* a = r_.Member(j, place, "a", true);
      const json* b = r_.Member(j, place, "b", true);
      if (!a || !b || !Fixed(*a, place + "/a", &l.a) || !Fixed(*b, place + "/b", &l.b)) return false;
    }
    t_.limits.push_back(l);
    return true;
  }

  JsonReader r_;
  RawTemplate t_;
};

bool LooksLikePath(const std::string& s) { return s.find('/') != std::string::npos || IsTemplateFileName(s); }

}  // namespace

Result<RawTemplate> ParseTemplate(const std::string& json_text, const std::string& name) {
  Result<json> j = ParseJson(json_text, name);
  if (!j) return Error{j.error()};
  return TemplateParser(name).Parse(*j);
}

Result<RawTemplate> ReadTemplate(const std::string& path) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  return TemplateParser(path).Parse(*j);
}

std::string TemplateFilePath(const std::string& name_or_path, const std::string& template_dir) {
  if (LooksLikePath(name_or_path)) return name_or_path;
  const std::string user_folder = UserTemplateFolder();
  if (!TemplateIsIn(name_or_path, template_dir) && !user_folder.empty() && TemplateIsIn(name_or_path, user_folder)) {
    return user_folder + "/" + name_or_path + ".json";
  }
  return template_dir + "/" + name_or_path + ".json";
}

std::string PriorFilePath(const std::string& name_or_path, const std::string& template_dir) {
  std::string file = TemplateFilePath(name_or_path, template_dir);
  if (IsTemplateFileName(file)) file.resize(file.size() - 5);
  return file + ".prior.json";
}

bool IsTemplateFileName(const std::string& path) { return LowerExtension(path) == ".json"; }

bool IsTemplateName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

Result<std::string> TemplateWithLengths(const std::string& base_path, const std::string& name,
                                        const std::string& description, const std::map<std::string, double>& lengths,
                                        const std::vector<ExtraBone>& extra) {
  Result<std::string> base_text = ReadJsonText(base_path);
  if (!base_text) return Error{base_text.error()};
  // Ordered, so that the file reads as its base does.
  nlohmann::ordered_json base = nlohmann::ordered_json::parse(*base_text, nullptr, false);
  if (base.is_discarded() || !base.is_object() || !base["bones"].is_array()) {
    return Error{base_path + ": not a template file"};
  }
  base["name"] = name;
  base["description"] = description;
  size_t set = 0;
  for (auto& bone : base["bones"]) {
    const auto it =
        bone.is_object() && bone["name"].is_string() ? lengths.find(bone["name"].get<std::string>()) : lengths.end();
    if (it == lengths.end()) continue;
    bone["length"] = it->second;
    ++set;
  }
  if (set != lengths.size() || set != base["bones"].size()) {
    return Error{base_path + ": /bones: not the bones the lengths were measured for"};
  }
  for (const ExtraBone& bone : extra) {
    base["joints"].push_back(bone.name);
    base["bones"].push_back(
        {{"name", bone.name}, {"parent", bone.parent}, {"child", bone.name}, {"length", bone.length}});
    if (base.contains("rest_pose") && base["rest_pose"].is_object()) {
      const Eigen::Vector3d& d = bone.rest_direction;
      base["rest_pose"]["directions"][bone.name] = {d.x(), d.y(), d.z()};
    }
  }
  std::string text = base.dump(1) + "\n";
  if (Result<RawTemplate> back = ParseTemplate(text, name); !back) return Error{back.error()};
  return text;
}

Result<Skeleton> LoadSkeleton(const std::string& name_or_path, const std::string& template_dir) {
  const std::string path = TemplateFilePath(name_or_path, template_dir);
  Result<RawTemplate> raw = ReadTemplate(path);
  if (!raw) {
    if (!LooksLikePath(name_or_path) && raw.error().find("cannot open") != std::string::npos) {
      const std::string user_folder = UserTemplateFolder();
      return Error{"unknown template '" + name_or_path + "' (no " + path +
                   (user_folder.empty() ? "" : ", nor one of yours in " + user_folder) + ")"};
    }
    return Error{raw.error()};
  }
  return BuildSkeleton(*raw, path);
}

}  // namespace keysketch::io
