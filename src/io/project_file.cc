#include "keysketch/io/project_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include "choices_json.h"
#include "drawn_joints_json.h"
#include "json_file.h"
#include "keysketch/io/file_name.h"
#include "keysketch/io/message_text.h"
#include "keysketch/io/template_file.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

std::string Str(long long v) { return std::to_string(v); }

// Two finite numbers [x, y] at `place`.
bool ReadPoint(JsonReader& r, const json& xy, const std::string& place, Eigen::Vector2d* out) {
  if (!r.Array(xy, place)) return false;
  if (xy.size() != 2) return r.Fail(place, "expected [x, y]");
  return r.Number(xy[0], place + "/0", &out->x()) && r.Number(xy[1], place + "/1", &out->y());
}

// {"corners": [4 × [x, y]], "size": [width, height]}: where a photographed page lies in its photo.
bool ReadImagePage(JsonReader& r, const json& page, const std::string& place, ProjectKeyframe* out) {
  if (!r.Object(page, place) || !r.OnlyKnown(page, place, {"corners", "size"})) return false;
  const json* corners = r.Member(page, place, "corners", true);
  const json* size = r.Member(page, place, "size", true);
  if (!corners || !size || !r.Array(*corners, place + "/corners")) return false;
  if (corners->size() != 4) return r.Fail(place + "/corners", "expected the page's 4 corners");
  for (size_t i = 0; i < 4; ++i) {
    Eigen::Vector2d corner;
    if (!ReadPoint(r, (*corners)[i], place + "/corners/" + Str(i), &corner)) return false;
    out->image_corners.push_back(corner);
  }
  if (!ReadPoint(r, *size, place + "/size", &out->image_page_size)) return false;
  const double side = 1e6;  // far above any page's pixels
  if (!(out->image_page_size.array() >= 1).all() || !(out->image_page_size.array() <= side).all()) {
    return r.Fail(place + "/size",
                  "a page's width and height are from 1 to " + Str(static_cast<long long>(side)) + " pixels");
  }
  return true;
}

// The keyframe's bones (pairs of joint indices, none twice) and which stroke drew each.
bool ReadBones(JsonReader& r, const json& k, const std::string& place, ProjectKeyframe* out) {
  const long long joint_count = static_cast<long long>(out->figure.joints_px.size());
  const json* bones = r.Member(k, place, "bones", true);
  if (!bones || !r.Array(*bones, place + "/bones")) return false;
  std::set<std::pair<int, int>> seen;
  for (size_t b = 0; b < bones->size(); ++b) {
    const std::string p = place + "/bones/" + Str(b);
    const json& e = (*bones)[b];
    if (!r.Array(e, p)) return false;
    if (e.size() != 2) return r.Fail(p, "expected [joint, joint]");
    long long a, c;
    if (!r.Integer(e[0], p + "/0", &a) || !r.Integer(e[1], p + "/1", &c)) return false;
    if (a < 0 || a >= joint_count || c < 0 || c >= joint_count) {
      return r.Fail(p, "joint index out of range (the keyframe has " + Str(joint_count) + " joints)");
    }
    if (a == c) return r.Fail(p, "bone joins joint " + Str(a) + " to itself");
    if (!seen.insert(std::minmax(static_cast<int>(a), static_cast<int>(c))).second) {
      return r.Fail(p, "bone " + Str(a) + "–" + Str(c) + " appears twice");
    }
    out->figure.bones.emplace_back(static_cast<int>(a), static_cast<int>(c));
  }
  const json* strokes = r.Member(k, place, "strokes", false);
  if (!strokes) {
    for (size_t b = 0; b < bones->size(); ++b) out->bone_strokes.push_back(static_cast<int>(b));
    return true;
  }
  if (!r.Array(*strokes, place + "/strokes")) return false;
  if (strokes->size() != bones->size()) {
    return r.Fail(place + "/strokes", Str(strokes->size()) + " strokes for " + Str(bones->size()) + " bones");
  }
  for (size_t b = 0; b < strokes->size(); ++b) {
    long long s = 0;
    if (!r.Integer((*strokes)[b], place + "/strokes/" + Str(b), &s)) return false;
    if (s < 0 || s > 1'000'000)
      return r.Fail(place + "/strokes/" + Str(b), "stroke " + Str(s) + " is not in [0, 1000000]");
    out->bone_strokes.push_back(static_cast<int>(s));
  }
  return true;
}

// The image drawn over, the page in it, and the note (a refused scan's reason).
bool ReadImageAndNote(JsonReader& r, const json& k, const std::string& place, ProjectKeyframe* out) {
  if (const json* image = r.Member(k, place, "image", false)) {
    if (!r.String(*image, place + "/image", &out->image)) return false;
  }
  if (const json* page = r.Member(k, place, "image_page", false)) {
    if (!ReadImagePage(r, *page, place + "/image_page", out)) return false;
  }
  if (const json* note = r.Member(k, place, "note", false)) {
    if (!r.String(*note, place + "/note", &out->note)) return false;
    if (out->note.size() > kMaxMessageChars) {
      return r.Fail(place + "/note",
                    "a note is at most " + Str(static_cast<long long>(kMaxMessageChars)) + " characters");
    }
  }
  return true;
}

// The artist's labels (a template joint's name per drawn joint, each once) and pinned bones.
bool ReadChoices(JsonReader& r, const json& k, const std::string& place, const Skeleton& skeleton,
                 ProjectKeyframe* out) {
  const long long joint_count = static_cast<long long>(out->figure.joints_px.size());
  if (const json* labels = r.Member(k, place, "labels", false)) {
    if (!r.Array(*labels, place + "/labels")) return false;
    if (static_cast<long long>(labels->size()) != joint_count || joint_count != skeleton.joint_count()) {
      return r.Fail(place + "/labels", Str(labels->size()) + " labels for " + Str(joint_count) +
                                           " drawn joints; template `" + skeleton.name + "` has " +
                                           Str(skeleton.joint_count()));
    }
    Labeling labeling;
    if (!ReadLabels(r, *labels, place + "/labels", skeleton, &labeling)) return false;
    out->labeling = std::move(labeling);
  }
  if (const json* pins = r.Member(k, place, "pins", false)) {
    if (!ReadPins(r, *pins, place + "/pins", skeleton, &out->pins)) return false;
  }
  return true;
}

bool ReadKeyframe(JsonReader& r, const json& k, const std::string& place, const Skeleton& skeleton,
                  ProjectKeyframe* out) {
  if (!r.Object(k, place) ||
      !r.OnlyKnown(k, place,
                   {"frame", "joints", "bones", "strokes", "image", "image_page", "note", "labels", "pins"})) {
    return false;
  }
  long long frame = 0;
  const json* f = r.Member(k, place, "frame", true);
  if (!f || !r.Integer(*f, place + "/frame", &frame)) return false;
  // Frames as far as an export can go (keysketch/core/limits.h), so every project that opens also exports.
  if (frame < 0 || frame >= kMaxAnimationFrames) {
    return r.Fail(place + "/frame", "frame " + Str(frame) + " is not in [0, " + Str(kMaxAnimationFrames - 1) + "]");
  }
  out->frame = static_cast<int>(frame);
  return ReadDrawnJoints(r, k, place, kMaxProjectJoints, &out->figure.joints_px) && ReadBones(r, k, place, out) &&
         ReadImageAndNote(r, k, place, out) && ReadChoices(r, k, place, skeleton, out);
}

// The optional member `key` of the top-level object: a number in [low, high] (`range` says so in the message).
bool ReadNumberIn(JsonReader& r, const json& j, const std::string& key, double low, double high,
                  const std::string& range, double* out) {
  const json* value = r.Member(j, "", key, false);
  if (!value) return true;
  if (!r.Number(*value, "/" + key, out)) return false;
  if (!(*out >= low && *out <= high)) return r.Fail("/" + key, "must be in " + range);
  return true;
}

// The optional member `key` of the top-level object: the word `first` (*is_first true) or `second`.
bool ReadEitherWord(JsonReader& r, const json& j, const std::string& key, const std::string& first,
                    const std::string& second, bool* is_first) {
  const json* value = r.Member(j, "", key, false);
  if (!value) return true;
  std::string word;
  if (!r.String(*value, "/" + key, &word)) return false;
  if (word != first && word != second) {
    return r.Fail("/" + key, "expected \"" + first + "\" or \"" + second + "\", not " + QuoteForMessage(word));
  }
  *is_first = word == first;
  return true;
}

// The optional member `key` of the top-level object: a file's path (`what` names the file for the message).
bool ReadPath(JsonReader& r, const json& j, const std::string& key, const std::string& what, std::string* out) {
  const json* value = r.Member(j, "", key, false);
  if (!value) return true;
  if (!r.String(*value, "/" + key, out)) return false;
  if (out->empty() || out->size() > 4096 || out->find('\0') != std::string::npos) {
    return r.Fail("/" + key, "expected " + what + "'s path");
  }
  return true;
}

bool ReadSettings(JsonReader& r, const json& j, Project* project) {
  bool longest = project->longest_lengths;
  if (!ReadEitherWord(r, j, "template_choice", "auto", "chosen", &project->template_auto) ||
      !ReadNumberIn(r, j, "fps", 1, 1000, "[1, 1000]", &project->fps) ||
      !ReadNumberIn(r, j, "squashiness", 0, 1, "[0, 1]", &project->squashiness)) {
    return false;
  }
  if (const json* optimize = r.Member(j, "", "optimize", false)) {
    if (!r.Bool(*optimize, "/optimize", &project->optimize)) return false;
  }
  if (!ReadEitherWord(r, j, "lengths", "longest", "template", &longest)) return false;
  project->longest_lengths = longest;
  if (!ReadPath(r, j, "character", "a character file", &project->character)) return false;
  if (r.Member(j, "", "character_map", false) && project->character.empty()) {
    return r.Fail("/character_map", "a bone map without a character");
  }
  return ReadPath(r, j, "character_map", "a bone map file", &project->character_map);
}

bool ReadOrbitView(JsonReader& r, const json& j, Project* project) {
  const json* view = r.Member(j, "", "orbit_view", false);
  if (!view) return true;
  if (!r.Object(*view, "/orbit_view") || !r.OnlyKnown(*view, "/orbit_view", {"yaw_deg", "pitch_deg"})) return false;
  const json* yaw = r.Member(*view, "/orbit_view", "yaw_deg", true);
  const json* pitch = r.Member(*view, "/orbit_view", "pitch_deg", true);
  if (!yaw || !r.Number(*yaw, "/orbit_view/yaw_deg", &project->orbit_yaw_deg)) return false;
  if (!pitch || !r.Number(*pitch, "/orbit_view/pitch_deg", &project->orbit_pitch_deg)) return false;
  if (!(std::abs(project->orbit_yaw_deg) <= 360)) return r.Fail("/orbit_view/yaw_deg", "must be in [-360, 360]");
  if (!(std::abs(project->orbit_pitch_deg) <= 89)) return r.Fail("/orbit_view/pitch_deg", "must be in [-89, 89]");
  return true;
}

bool ReadKeyframes(JsonReader& r, const json& j, const Skeleton& skeleton, Project* project) {
  const json* keyframes = r.Member(j, "", "keyframes", true);
  if (!keyframes || !r.Array(*keyframes, "/keyframes")) return false;
  if (keyframes->size() > static_cast<size_t>(kMaxProjectKeyframes)) {
    return r.Fail("/keyframes", Str(keyframes->size()) + " keyframes; at most " + Str(kMaxProjectKeyframes));
  }
  for (size_t i = 0; i < keyframes->size(); ++i) {
    ProjectKeyframe keyframe;
    if (!ReadKeyframe(r, (*keyframes)[i], "/keyframes/" + Str(i), skeleton, &keyframe)) return false;
    project->keyframes.push_back(std::move(keyframe));
  }
  return true;
}

Result<Project> FromJson(const json& j, const std::string& name, const std::string& template_dir) {
  JsonReader r(name);
  if (!r.Object(j, "") ||
      !r.OnlyKnown(j, "",
                   {"keysketch_project", "template", "template_file", "template_choice", "fps", "squashiness",
                    "optimize", "lengths", "character", "character_map", "orbit_view", "keyframes"}) ||
      !r.Version(j, "keysketch_project", 1)) {
    return Error{r.error()};
  }
  Project project;
  const json* t = r.Member(j, "", "template", true);
  if (!t || !r.String(*t, "/template", &project.template_name)) return Error{r.error()};
  if (!ReadPath(r, j, "template_file", "a template file", &project.template_file)) return Error{r.error()};
  if (!project.template_file.empty() && !IsTemplateFileName(project.template_file)) {
    r.Fail("/template_file", "expected a template file's path (NAME.json)");
    return Error{r.error()};
  }
  if (project.template_file.empty() && !IsTemplateName(project.template_name)) {
    r.Fail("/template", QuoteForMessage(project.template_name) + " is not a bundled template's name");
    return Error{r.error()};
  }
  Result<Skeleton> skeleton = LoadSkeleton(ProjectTemplate(project, name), template_dir);
  if (!skeleton)
    return Error{name + (project.template_file.empty() ? ": /template: " : ": /template_file: ") + skeleton.error()};
  if (!ReadSettings(r, j, &project) || !ReadOrbitView(r, j, &project) || !ReadKeyframes(r, j, *skeleton, &project)) {
    return Error{r.error()};
  }
  Status valid = ValidateProject(project, *skeleton, name);
  if (!valid) return Error{valid.error()};
  return project;
}

}  // namespace

std::string ProjectTemplate(const Project& project, const std::string& project_path) {
  if (project.template_file.empty()) return project.template_name;
  return InFolder(project.template_file, std::filesystem::path(project_path).parent_path());
}

Status ValidateProject(const Project& project, const Skeleton& skeleton, const std::string& name) {
  if (project.template_name != skeleton.name) {
    return Error{name + ": /template: the project is for `" + project.template_name + "`, not `" + skeleton.name + "`"};
  }
  if (project.keyframes.size() > static_cast<size_t>(kMaxProjectKeyframes)) {
    return Error{name + ": /keyframes: " + Str(project.keyframes.size()) + " keyframes; at most " +
                 Str(kMaxProjectKeyframes)};
  }
  for (size_t i = 0; i < project.keyframes.size(); ++i) {
    const ProjectKeyframe& k = project.keyframes[i];
    const std::string place = name + ": /keyframes/" + Str(i);
    if (i > 0 && k.frame <= project.keyframes[i - 1].frame) {
      return Error{place + "/frame: frame " + Str(k.frame) + " is not after the previous keyframe's (" +
                   Str(project.keyframes[i - 1].frame) + ")"};
    }
    for (const Eigen::Vector2d& p : k.figure.joints_px) {
      if (!p.allFinite()) return Error{place + "/joints: a coordinate is not a finite number"};
    }
    const int n = static_cast<int>(k.figure.joints_px.size());
    for (auto [a, b] : k.figure.bones) {
      if (a < 0 || a >= n || b < 0 || b >= n || a == b) return Error{place + "/bones: a bone's joints are wrong"};
    }
    if (k.bone_strokes.size() != k.figure.bones.size()) return Error{place + "/strokes: not one per bone"};
    if (k.note.size() > kMaxMessageChars) return Error{place + "/note: longer than a message may be"};
    if (k.labeling && static_cast<int>(k.labeling->size()) != skeleton.joint_count()) {
      return Error{place + "/labels: not one per template joint"};
    }
    if (!k.pins.empty() && static_cast<int>(k.pins.size()) != skeleton.bone_count()) {
      return Error{place + "/pins: not one per template bone"};
    }
  }
  return Status::Ok();
}

Result<Project> ParseProject(const std::string& json_text, const std::string& name, const std::string& template_dir) {
  Result<json> j = ParseJson(json_text, name);
  if (!j) return Error{j.error()};
  return FromJson(*j, name, template_dir);
}

Result<Project> ReadProject(const std::string& path, const std::string& template_dir) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  return FromJson(*j, path, template_dir);
}

std::string ProjectToJson(const Project& project, const Skeleton& skeleton) {
  json out;
  out["keysketch_project"] = 1;
  out["template"] = project.template_name;
  if (!project.template_file.empty()) out["template_file"] = project.template_file;
  out["template_choice"] = project.template_auto ? "auto" : "chosen";
  out["fps"] = project.fps;
  out["squashiness"] = project.squashiness;
  out["optimize"] = project.optimize;
  out["lengths"] = project.longest_lengths ? "longest" : "template";
  if (!project.character.empty()) out["character"] = project.character;
  if (!project.character_map.empty()) out["character_map"] = project.character_map;
  out["orbit_view"] = {{"yaw_deg", project.orbit_yaw_deg}, {"pitch_deg", project.orbit_pitch_deg}};
  std::string text = json(out).dump(1);
  text.resize(text.size() - 2);  // drop "\n}" to append the keyframes by hand, one field a line
  text += ",\n \"keyframes\": [";
  for (size_t i = 0; i < project.keyframes.size(); ++i) {
    const ProjectKeyframe& k = project.keyframes[i];
    json joints = json::array(), bones = json::array();
    for (const Eigen::Vector2d& p : k.figure.joints_px) joints.push_back({p.x(), p.y()});
    for (auto [a, b] : k.figure.bones) bones.push_back({a, b});
    text += (i ? ",\n  {" : "\n  {") + std::string("\"frame\": ") + Str(k.frame);
    text += ",\n   \"joints\": " + joints.dump();
    text += ",\n   \"bones\": " + bones.dump();
    text += ",\n   \"strokes\": " + json(k.bone_strokes).dump();
    if (!k.image.empty()) text += ",\n   \"image\": " + json(k.image).dump();
    if (k.image_corners.size() == 4) {
      json corners = json::array();
      for (const Eigen::Vector2d& c : k.image_corners) corners.push_back({c.x(), c.y()});
      text += ",\n   \"image_page\": " +
              json{{"corners", corners}, {"size", {k.image_page_size.x(), k.image_page_size.y()}}}.dump();
    }
    if (!k.note.empty()) text += ",\n   \"note\": " + json(k.note).dump();
    if (k.labeling) {
      json labels = json::array();
      for (int joint : *k.labeling) labels.push_back(skeleton.joint_names[joint]);
      text += ",\n   \"labels\": " + labels.dump();
    }
    json pins = json::object();
    for (size_t b = 0; b < k.pins.size(); ++b) {
      if (k.pins[b] != Pin::kFree) pins[skeleton.bones[b].name] = k.pins[b] == Pin::kToward ? "toward" : "away";
    }
    if (!pins.empty()) text += ",\n   \"pins\": " + pins.dump();
    text += "}";
  }
  return text + "\n ]\n}\n";
}

}  // namespace keysketch::io
