#include "keysketch/eval/drawing_noise.h"

#include <algorithm>

#include "keysketch/core/figure.h"

namespace keysketch::eval {

bool DrawingNoise::FromPreset(const std::string& name, DrawingNoise* out) {
  if (name == "exact") {
    *out = {};
  } else if (name == "careful") {
    *out = {0.01, 0.05, 0.02, 0};
  } else if (name == "sloppy") {
    *out = {0.02, 0.10, 0.04, 0.15};
  } else {
    return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> DrawWithNoise(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& view_joints,
                                           double px_per_m, const DrawingNoise& noise, std::mt19937* random) {
  std::normal_distribution<double> normal;
  const double scale = px_per_m * std::max(0.5, 1 + noise.scale_drift * normal(*random));
  // Squash and stretch: this keyframe's limbs (bones below the torso) drawn longer or shorter together.
  const double squash = 1 + noise.squash * std::clamp(normal(*random), -2.0, 2.0);
  std::vector<Eigen::Vector2d> px(view_joints.size());
  auto project = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(scale * p.x(), -scale * p.y()); };
  const int root = skeleton.root_joint;
  px[root] = project(view_joints[root]);
  for (const Bone& bone : skeleton.bones) {  // parents first
    const Eigen::Vector2d drawn = project(view_joints[bone.child_joint]) - project(view_joints[bone.parent_joint]);
    double factor = std::max(0.3, 1 + noise.length_error * normal(*random));
    if (bone.depth > 1) factor *= squash;
    px[bone.child_joint] = px[bone.parent_joint] + factor * drawn;
  }
  double top = px[0].y(), bottom = top;
  for (const auto& p : px) top = std::min(top, p.y()), bottom = std::max(bottom, p.y());
  const double jitter = noise.joint_jitter * (bottom - top);
  const Eigen::Vector2d page(600, 900);
  for (auto& p : px) p += page + jitter * Eigen::Vector2d(normal(*random), normal(*random));
  // No one draws two joints on one spot: the later of two that would coincide is drawn a pixel to the right (as
  // ValidateFigure asks of a drawing).
  for (size_t j = 0; j < px.size(); ++j) {
    for (size_t k = 0; k < j; ++k) {
      if ((px[j] - px[k]).norm() < kCoincidentJointPx) px[j] = px[k] + Eigen::Vector2d(2 * kCoincidentJointPx, 0);
    }
  }
  return px;
}

}  // namespace keysketch::eval
