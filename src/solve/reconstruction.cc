#include "keysketch/solve/reconstruction.h"

#include <algorithm>
#include <cmath>

namespace keysketch {

bool ScaleOptions::Validate(std::string* error) const {
  if (mode == ScaleMode::kGiven && !(std::isfinite(scale) && scale > 0)) {
    *error = "scale must be a positive finite number";
    return false;
  }
  if (mode == ScaleMode::kRobust && !(quantile > 0 && quantile <= 1)) {
    *error = "scale quantile must lie in (0, 1]";
    return false;
  }
  return true;
}

std::vector<int> Reconstruction::StretchedBones() const {
  std::vector<int> bones;
  for (size_t b = 0; b < stretched.size(); ++b) {
    if (stretched[b]) bones.push_back(static_cast<int>(b));
  }
  return bones;
}

Result<Reconstruction> Reconstruct(const Skeleton& skeleton, const std::vector<Eigen::Vector2d>& joints_px,
                                   const std::vector<double>& lengths, const ScaleOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Error{why};
  const int n = skeleton.bone_count();
  if (static_cast<int>(joints_px.size()) != skeleton.joint_count() || static_cast<int>(lengths.size()) != n) {
    return Error{"reconstruct: " + std::to_string(joints_px.size()) + " joints and " + std::to_string(lengths.size()) +
                 " lengths for template `" + skeleton.name + "`"};
  }
  for (int b = 0; b < n; ++b) {
    if (!(std::isfinite(lengths[b]) && lengths[b] > 0)) {
      return Error{"reconstruct: bone '" + skeleton.bones[b].name + "' has no positive length"};
    }
  }
  std::vector<double> drawn(n), ratio(n);
  for (int b = 0; b < n; ++b) {
    drawn[b] = (joints_px[skeleton.bones[b].child_joint] - joints_px[skeleton.bones[b].parent_joint]).norm();
    ratio[b] = drawn[b] / lengths[b];
  }
  Reconstruction r;
  switch (options.mode) {
    case ScaleMode::kGiven: r.scale = options.scale; break;
    case ScaleMode::kTaylor: r.scale = *std::max_element(ratio.begin(), ratio.end()); break;
    case ScaleMode::kRobust: {
      std::vector<double> sorted = ratio;
      std::sort(sorted.begin(), sorted.end());
      const double at = options.quantile * (n - 1);
      const size_t lo = static_cast<size_t>(std::floor(at)), hi = std::min<size_t>(lo + 1, n - 1);
      r.scale = sorted[lo] + (at - lo) * (sorted[hi] - sorted[lo]);
      break;
    }
  }
  if (!(r.scale > 0 && std::isfinite(r.scale))) return Error{"reconstruct: the drawing has no extent to scale"};
  r.joint_xy.resize(joints_px.size());
  for (size_t j = 0; j < joints_px.size(); ++j)
    r.joint_xy[j] = {joints_px[j].x() / r.scale, -joints_px[j].y() / r.scale};
  r.length.resize(n);
  r.template_length = lengths;
  r.depth_offset.resize(n);
  r.stretched.resize(n);
  for (int b = 0; b < n; ++b) {
    const double in_plane = drawn[b] / r.scale;
    if (in_plane > lengths[b]) {
      r.stretched[b] = true;
      r.length[b] = in_plane;
      r.depth_offset[b] = 0;
    } else {
      r.length[b] = lengths[b];
      r.depth_offset[b] = std::sqrt(lengths[b] * lengths[b] - in_plane * in_plane);
    }
  }
  return r;
}

std::vector<Eigen::Vector3d> BoneVectors(const Reconstruction& r, const Skeleton& skeleton, const BoneSigns& signs) {
  std::vector<Eigen::Vector3d> vectors(skeleton.bone_count());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Eigen::Vector2d xy = r.joint_xy[skeleton.bones[b].child_joint] - r.joint_xy[skeleton.bones[b].parent_joint];
    vectors[b] = {xy.x(), xy.y(), signs[b] ? r.depth_offset[b] : -r.depth_offset[b]};
  }
  return vectors;
}

std::vector<Eigen::Vector3d> JointPositions(const Reconstruction& r, const Skeleton& skeleton, const BoneSigns& signs) {
  std::vector<Eigen::Vector3d> positions(skeleton.joint_count());
  const int root = skeleton.root_joint;
  positions[root] = {r.joint_xy[root].x(), r.joint_xy[root].y(), 0};
  for (int b = 0; b < skeleton.bone_count(); ++b) {  // parents first
    const Bone& bone = skeleton.bones[b];
    const double dz = signs[b] ? r.depth_offset[b] : -r.depth_offset[b];
    positions[bone.child_joint] = {r.joint_xy[bone.child_joint].x(), r.joint_xy[bone.child_joint].y(),
                                   positions[bone.parent_joint].z() + dz};
  }
  return positions;
}

std::vector<double> LengthsFromRestDrawing(const Skeleton& skeleton, const std::vector<Eigen::Vector2d>& rest_px) {
  std::vector<double> lengths(skeleton.bone_count());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    lengths[b] = (rest_px[skeleton.bones[b].child_joint] - rest_px[skeleton.bones[b].parent_joint]).norm();
  }
  return lengths;
}

std::vector<double> LengthsFromLongestDrawn(const Skeleton& skeleton,
                                            const std::vector<std::vector<Eigen::Vector2d>>& keyframes_px) {
  std::vector<double> lengths(skeleton.bone_count(), 0);
  for (const auto& joints : keyframes_px) {
    const std::vector<double> drawn = LengthsFromRestDrawing(skeleton, joints);
    for (int b = 0; b < skeleton.bone_count(); ++b) lengths[b] = std::max(lengths[b], drawn[b]);
  }
  return lengths;
}

}  // namespace keysketch
