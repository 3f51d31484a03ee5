#include "keysketch/io/poses_reader.h"

#include "json_file.h"
#include "keysketch/core/limits.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

bool Header(const json& j, JsonReader* r) {
  if (!r->Object(j, "")) return false;
  return r->Version(j, "keysketch_poses", 1);
}

}  // namespace

Result<std::string> ReadPosesTemplateName(const std::string& path) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  JsonReader r(path);
  std::string name;
  const json* t = nullptr;
  if (!Header(*j, &r) || !(t = r.Member(*j, "", "template", true)) || !r.String(*t, "/template", &name)) {
    return Error{r.error()};
  }
  return name;
}

namespace {

Result<std::vector<std::vector<Eigen::Vector3d>>> JointsOf(const json& top, const std::string& path,
                                                           const Skeleton& skeleton) {
  const json* j = &top;
  JsonReader r(path);
  if (!Header(*j, &r)) return Error{r.error()};
  const json* keys = r.Member(*j, "", "keyframes", true);
  if (!keys || !r.Array(*keys, "/keyframes")) return Error{r.error()};
  if (keys->empty()) return Error{path + ": /keyframes: no keyframes"};
  if (keys->size() > static_cast<size_t>(kMaxKeyframes)) {
    return Error{path + ": /keyframes: " + std::to_string(keys->size()) + " keyframes; at most " +
                 std::to_string(kMaxKeyframes)};
  }
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (size_t k = 0; k < keys->size(); ++k) {
    const std::string place = "/keyframes/" + std::to_string(k);
    const json* joints = nullptr;
    if (!r.Object((*keys)[k], place) || !(joints = r.Member((*keys)[k], place, "joints", true)) ||
        !r.Object(*joints, place + "/joints")) {
      return Error{r.error()};
    }
    std::vector<Eigen::Vector3d> points(skeleton.joint_count());
    for (int t = 0; t < skeleton.joint_count(); ++t) {
      const std::string name = skeleton.joint_names[t];
      const std::string at = place + "/joints/" + name;
      const json* p = r.Member(*joints, place + "/joints", name, true);
      if (!p || !r.Array(*p, at)) return Error{r.error()};
      if (p->size() != 3) return Error{path + ": " + at + ": expected 3 numbers"};
      for (int i = 0; i < 3; ++i) {
        if (!r.NumberWithin((*p)[i], at + "/" + std::to_string(i), kMaxPoseCoordinate,
                            "a joint coordinate (template units)", &points[t][i])) {
          return Error{r.error()};
        }
      }
    }
    for (const auto& [name, value] : joints->items()) {
      if (skeleton.FindJoint(name) < 0) {
        return Error{path + ": " + place + "/joints/" + name + ": unknown joint for template `" + skeleton.name + "`"};
      }
    }
    out.push_back(std::move(points));
  }
  return out;
}

}  // namespace

Result<std::vector<std::vector<Eigen::Vector3d>>> ReadPosesJoints(const std::string& path, const Skeleton& skeleton) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  return JointsOf(*j, path, skeleton);
}

Result<std::vector<std::vector<Eigen::Vector3d>>> ParsePosesJoints(const std::string& text, const std::string& name,
                                                                   const Skeleton& skeleton) {
  Result<json> j = ParseJson(text, name);
  if (!j) return Error{j.error()};
  return JointsOf(*j, name, skeleton);
}

}  // namespace keysketch::io
