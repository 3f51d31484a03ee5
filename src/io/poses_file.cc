#include "keysketch/io/poses_file.h"

#include <cmath>

namespace keysketch::io {
namespace {

using nlohmann::json;

json Signs(const Skeleton& skeleton, const BoneSigns& signs) {
  json j = json::object();
  for (int b = 0; b < skeleton.bone_count(); ++b) j[skeleton.bones[b].name] = signs[b] ? "toward" : "away";
  return j;
}

double Round(double v, double unit) { return std::round(v / unit) * unit; }

}  // namespace

json KeyframeToJson(const Skeleton& skeleton, const Keyframe& key, const std::string& source) {
  json j;
  j["figure"] = source;
  j["labels"] = json::array();
  for (int t : key.labelings[key.labeling]) j["labels"].push_back(skeleton.joint_names[t]);
  j["labelings"] = key.labelings.size();
  j["scale_px_per_unit"] = key.reconstruction.scale;
  j["stretched"] = json::array();
  for (int b : key.reconstruction.StretchedBones()) j["stretched"].push_back(skeleton.bones[b].name);
  j["valid_poses"] = key.search.valid_count;
  j["total_poses"] = std::ldexp(1.0, skeleton.bone_count());
  j["within_limits"] = key.search.best.within_limits;
  j["log_preference"] = key.search.best.score.log_preference;
  j["pinned"] = json::object();
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    if (key.pins[b] != Pin::kFree)
      j["pinned"][skeleton.bones[b].name] = key.pins[b] == Pin::kToward ? "toward" : "away";
  }
  j["bones"] = Signs(skeleton, key.search.best.signs);
  const std::vector<Eigen::Vector3d> positions = key.JointPositions(skeleton);
  j["joints"] = json::object();
  for (int t = 0; t < skeleton.joint_count(); ++t) {
    j["joints"][skeleton.joint_names[t]] = {Round(positions[t].x(), 1e-6), Round(positions[t].y(), 1e-6),
                                            Round(positions[t].z(), 1e-6)};
  }
  j["flips"] = json::array();
  for (const FlipSuggestion& flip : key.search.flips) {
    json f;
    f["bone"] = skeleton.bones[flip.bone].name;
    f["within_limits"] = flip.pose.within_limits;
    f["log_preference"] = flip.pose.score.log_preference;
    f["also_changes"] = json::array();
    for (int b = 0; b < skeleton.bone_count(); ++b) {
      if (b != flip.bone && flip.pose.signs[b] != key.search.best.signs[b])
        f["also_changes"].push_back(skeleton.bones[b].name);
    }
    j["flips"].push_back(f);
  }
  return j;
}

json PosesToJson(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                 const std::vector<std::string>& sources) {
  json j;
  j["keysketch_poses"] = 1;
  j["template"] = skeleton.name;
  j["axes"] = "X right, Y up, Z towards the viewer; template units";
  j["keyframes"] = json::array();
  for (size_t k = 0; k < keyframes.size(); ++k)
    j["keyframes"].push_back(KeyframeToJson(skeleton, keyframes[k], sources[k]));
  return j;
}

}  // namespace keysketch::io
