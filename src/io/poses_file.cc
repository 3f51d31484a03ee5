#include "keysketch/io/poses_file.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "json_file.h"
#include "keysketch/core/check.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

// The file keeps a millionth of a template unit: readable diffs, and far finer than any drawing.
double Round(double v) { return std::round(v / 1e-6) * 1e-6; }

Eigen::Vector3d Rounded(const Eigen::Vector3d& p) { return {Round(p.x()), Round(p.y()), Round(p.z())}; }

json Signs(const Skeleton& skeleton, const BoneSigns& signs) {
  json j = json::object();
  for (int b = 0; b < skeleton.bone_count(); ++b) j[skeleton.bones[b].name] = signs[b] ? "toward" : "away";
  return j;
}

json Joints(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& positions) {
  json j = json::object();
  for (int t = 0; t < skeleton.joint_count(); ++t) {
    const Eigen::Vector3d p = Rounded(positions[t]);
    j[skeleton.joint_names[t]] = {p.x(), p.y(), p.z()};
  }
  return j;
}

json Flip(const Skeleton& skeleton, const PosedFlip& flip, const BoneSigns& best) {
  json f;
  f["bone"] = skeleton.bones[flip.bone].name;
  f["within_limits"] = flip.within_limits;
  f["log_preference"] = flip.log_preference;
  f["also_changes"] = json::array();
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    if (b != flip.bone && flip.signs[b] != best[b]) f["also_changes"].push_back(skeleton.bones[b].name);
  }
  return f;
}

json KeyframeJson(const Skeleton& skeleton, const PosedKeyframe& key) {
  const size_t bones = skeleton.bone_count(), joints = skeleton.joint_count();
  KS_CHECK(key.signs.size() == bones && (key.pins.empty() || key.pins.size() == bones),
           "a posed keyframe has a sign and a pin per bone");
  KS_CHECK(key.joints.size() == joints && (key.optimized.empty() || key.optimized.size() == joints),
           "a posed keyframe has its joints, and its optimized joints, one per joint");
  KS_CHECK(
      std::all_of(key.labels.begin(), key.labels.end(), [&](int t) { return t >= 0 && t < skeleton.joint_count(); }),
      "a posed keyframe's labels are joints of its template");
  KS_CHECK(std::all_of(key.flips.begin(), key.flips.end(),
                       [&](const PosedFlip& f) {
                         return f.bone >= 0 && f.bone < skeleton.bone_count() && f.signs.size() == bones;
                       }),
           "a posed keyframe's flips are of bones of its template");
  json j;
  j["figure"] = key.figure;
  j["labels"] = json::array();
  for (int t : key.labels) j["labels"].push_back(skeleton.joint_names[t]);
  j["labelings"] = key.labelings;
  j["scale_px_per_unit"] = key.scale;
  j["stretched"] = json::array();
  for (int b : key.stretched) j["stretched"].push_back(skeleton.bones[b].name);
  j["valid_poses"] = key.valid_poses;
  j["total_poses"] = std::ldexp(1.0, skeleton.bone_count());
  j["within_limits"] = key.within_limits;
  j["log_preference"] = key.log_preference;
  j["pinned"] = json::object();
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    if (!key.pins.empty() && key.pins[b] != Pin::kFree)
      j["pinned"][skeleton.bones[b].name] = key.pins[b] == Pin::kToward ? "toward" : "away";
  }
  j["bones"] = Signs(skeleton, key.signs);
  j["joints"] = Joints(skeleton, key.joints);
  if (!key.optimized.empty()) {
    j["joints_unoptimized"] = j["joints"];
    j["joints"] = Joints(skeleton, key.optimized);
  }
  j["flips"] = json::array();
  for (const PosedFlip& flip : key.flips) j["flips"].push_back(Flip(skeleton, flip, key.signs));
  return j;
}

json OptimizationJson(const PosesOptimization& o) {
  json j;
  j["squashiness"] = o.squashiness;
  j["coincidence_epsilon"] = o.coincidence_epsilon;
  j["touch_epsilon"] = o.touch_epsilon;
  j["converged"] = o.converged;
  if (!o.converged) j["message"] = o.message;
  j["cost_before"] = o.cost_before;
  j["cost_after"] = o.cost_after;
  j["iterations"] = o.iterations;
  return j;
}

Result<std::string> Text(const json& j, const std::string& name) {
  if (Status finite = CheckFiniteNumbers(j, name); !finite) return Error{finite.error()};
  return j.dump(1);
}

}  // namespace

Result<std::string> PosesToJson(const Skeleton& skeleton, const Poses& poses, const std::string& name) {
  json j;
  j["keysketch_poses"] = 1;
  j["template"] = skeleton.name;
  j["axes"] = "X right, Y up, Z towards the viewer; template units";
  j["keyframes"] = json::array();
  for (const PosedKeyframe& key : poses.keyframes) j["keyframes"].push_back(KeyframeJson(skeleton, key));
  if (poses.optimization) j["optimization"] = OptimizationJson(*poses.optimization);
  return Text(j, name);
}

Result<std::string> PosedKeyframeToJson(const Skeleton& skeleton, const PosedKeyframe& keyframe,
                                        const std::string& name) {
  return Text(KeyframeJson(skeleton, keyframe), name);
}

std::vector<std::vector<Eigen::Vector3d>> PosesFileJoints(const Poses& poses) {
  std::vector<std::vector<Eigen::Vector3d>> joints;
  for (const PosedKeyframe& key : poses.keyframes) {
    std::vector<Eigen::Vector3d>& out = joints.emplace_back();
    for (const Eigen::Vector3d& p : key.optimized.empty() ? key.joints : key.optimized) out.push_back(Rounded(p));
  }
  return joints;
}

}  // namespace keysketch::io
