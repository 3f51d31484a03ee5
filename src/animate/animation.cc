#include "keysketch/animate/animation.h"

#include <algorithm>
#include <cmath>

#include "keysketch/animate/rotations_from_positions.h"
#include "keysketch/core/limits.h"

namespace keysketch::animate {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

double Animation::FigureHeight() const {
  std::vector<Eigen::Vector3d> p(skeleton.joint_count(), Eigen::Vector3d::Zero());
  double lo = 0, hi = 0;
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    p[bone.child_joint] = p[bone.parent_joint] + rest_lengths[b] * skeleton.rest_pose.direction[b];
    lo = std::min(lo, p[bone.child_joint].y());
    hi = std::max(hi, p[bone.child_joint].y());
  }
  return hi - lo;
}

bool AnimationOptions::Validate(int key_count, std::string* error) const {
  if (!(fps > 0) || !std::isfinite(fps) || fps > 1000) {
    *error = "the frame rate must be a number of frames a second above 0 and at most 1000";
    return false;
  }
  if (!std::isfinite(scale) || scale < 0) {
    *error = "the scale must be 0 (automatic) or a positive number";
    return false;
  }
  if (key_count > kMaxKeyframes) {
    *error = std::to_string(key_count) + " keyframes; at most " + std::to_string(kMaxKeyframes) + " are exported";
    return false;
  }
  // Every frame is sampled, so the last frame number bounds the file's size; 64 bits, as steps × keys may not fit.
  auto too_long = [&](long long last) {
    if (last <= kMaxAnimationFrames) return false;
    *error = "a key at frame " + std::to_string(last) + " is over the limit of " + std::to_string(kMaxAnimationFrames) +
             " frames per animation";
    return true;
  };
  if (key_frames.empty()) {
    if (frame_step < 1) {
      *error = "keys must be at least one frame apart";
      return false;
    }
    return !too_long(static_cast<long long>(frame_step) * std::max(0, key_count - 1));
  }
  if (static_cast<int>(key_frames.size()) != key_count) {
    *error = std::to_string(key_frames.size()) + " frame numbers for " + std::to_string(key_count) +
             " keyframes: give one per keyframe";
    return false;
  }
  for (size_t k = 0; k < key_frames.size(); ++k) {
    if (too_long(key_frames[k])) return false;
    if (key_frames[k] < 0) {
      *error = "frame number " + std::to_string(key_frames[k]) + " is negative";
      return false;
    }
    if (k > 0 && key_frames[k] <= key_frames[k - 1]) {
      *error = "frame numbers must increase: " + std::to_string(key_frames[k]) + " follows " +
               std::to_string(key_frames[k - 1]);
      return false;
    }
  }
  return true;
}

namespace {

using Joints = std::vector<Eigen::Vector3d>;

Status CheckKeyframes(const Skeleton& skeleton, const std::vector<Joints>& keyframes) {
  for (size_t k = 0; k < keyframes.size(); ++k) {
    if (static_cast<int>(keyframes[k].size()) != skeleton.joint_count()) {
      return Error{"keyframe " + std::to_string(k + 1) + " has " + std::to_string(keyframes[k].size()) +
                   " joints, template `" + skeleton.name + "` has " + std::to_string(skeleton.joint_count())};
    }
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      if (!keyframes[k][j].allFinite()) {
        return Error{"keyframe " + std::to_string(k + 1) + ": joint '" + skeleton.joint_names[j] +
                     "' is not a finite point"};
      }
    }
  }
  return {};
}

// Each bone's median length over the keys.
std::vector<double> MedianLengths(const Skeleton& skeleton, const std::vector<Joints>& keyframes) {
  std::vector<double> median(skeleton.bone_count());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    std::vector<double> lengths;
    for (const auto& joints : keyframes) {
      lengths.push_back((joints[skeleton.bones[b].child_joint] - joints[skeleton.bones[b].parent_joint]).norm());
    }
    median[b] = Median(lengths);
  }
  return median;
}

// The scale to export units: given, or (0) the median ratio of the template's rest lengths to the drawn ones.
double ExportScale(const Skeleton& skeleton, const std::vector<double>& median, double given) {
  if (given != 0) return given;
  std::vector<double> ratios;
  if (skeleton.HasRestLengths()) {
    for (int b = 0; b < skeleton.bone_count(); ++b) {
      if (median[b] > 0) ratios.push_back(skeleton.bones[b].rest_length / median[b]);
    }
  }
  return ratios.empty() ? 1.0 : Median(ratios);
}

// Joints that are finite can still give a scale or a rotation that is not (joints a hair apart, or ones at 1e308,
// whose differences overflow): refused here rather than written as "nan" into a BVH or a glTF. Within the
// coordinate limit, in-betweens of the keys are finite too.
Status CheckFinite(const Animation& a) {
  auto bad = [](double v) { return !std::isfinite(v) || std::abs(v) > kMaxPoseCoordinate; };
  const Skeleton& skeleton = a.skeleton;
  for (size_t k = 0; k < a.keys.size(); ++k) {
    const AnimationPose& pose = a.keys[k];
    std::string what;
    for (int i = 0; i < 3 && what.empty(); ++i) {
      if (bad(pose.root_position[i])) what = "the root's position";
    }
    for (int i = 0; i < 4 && what.empty(); ++i) {
      if (!std::isfinite(pose.root_rotation.coeffs()[i])) what = "the root's rotation";
    }
    for (int b = 0; b < skeleton.bone_count() && what.empty(); ++b) {
      const std::string bone = "bone '" + skeleton.bones[b].name + "'";
      if (!pose.bone_rotation[b].coeffs().allFinite()) what = "the rotation of " + bone;
      if (bad(pose.bone_length[b]) || bad(a.rest_lengths[b])) what = "the length of " + bone;
    }
    if (!what.empty()) {
      return Error{"keyframe " + std::to_string(k + 1) + ": " + what +
                   " is not a finite number within ±1e15 in export units (the joints are too far apart, or too close "
                   "together, to export)"};
    }
  }
  return {};
}

}  // namespace

Result<Animation> MakeAnimation(const Skeleton& skeleton, const std::vector<std::vector<Eigen::Vector3d>>& keyframes,
                                const AnimationOptions& options) {
  if (!skeleton.has_rest_pose) {
    return Error{"template `" + skeleton.name + "` has no rest pose (\"rest_pose\", docs/templates.md) to export from"};
  }
  if (keyframes.empty()) return Error{"no keyframes to export"};
  std::string why;
  if (!options.Validate(static_cast<int>(keyframes.size()), &why)) return Error{why};
  if (Status usable = CheckKeyframes(skeleton, keyframes); !usable) return Error{usable.error()};
  const int count = static_cast<int>(keyframes.size());
  Animation a;
  a.skeleton = skeleton;
  a.fps = options.fps;
  a.root_path = options.root_path;
  for (int k = 0; k < count; ++k) {
    a.key_frames.push_back(options.key_frames.empty() ? k * options.frame_step : options.key_frames[k]);
  }
  const std::vector<double> median = MedianLengths(skeleton, keyframes);
  const double scale = ExportScale(skeleton, median, options.scale);
  for (int b = 0; b < skeleton.bone_count(); ++b) a.rest_lengths.push_back(scale * median[b]);

  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  if (options.place_on_ground) {
    double lowest = INFINITY;
    for (const auto& joints : keyframes) {
      for (const Eigen::Vector3d& p : joints) lowest = std::min(lowest, scale * p.y());
    }
    const Eigen::Vector3d root = scale * keyframes[0][skeleton.root_joint];
    shift = Eigen::Vector3d(-root.x(), -lowest, -root.z());
  }
  for (int k = 0; k < count; ++k) {
    std::vector<Eigen::Vector3d> joints = keyframes[k];
    for (auto& p : joints) p = scale * p + shift;
    AnimationPose pose = RotationsFromPositions(skeleton, joints);
    // Keep each quaternion on the side of the previous key's, so interpolation takes the short way round.
    if (k > 0) {
      const AnimationPose& before = a.keys.back();
      if (pose.root_rotation.dot(before.root_rotation) < 0) pose.root_rotation.coeffs() *= -1;
      for (int b = 0; b < skeleton.bone_count(); ++b) {
        if (pose.bone_rotation[b].dot(before.bone_rotation[b]) < 0) pose.bone_rotation[b].coeffs() *= -1;
      }
    }
    a.keys.push_back(std::move(pose));
  }
  if (Status finite = CheckFinite(a); !finite) return Error{finite.error()};
  return a;
}

std::vector<Eigen::Quaterniond> WorldRotations(const Skeleton& skeleton, const AnimationPose& pose) {
  std::vector<Eigen::Quaterniond> world(skeleton.bone_count());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const int parent = skeleton.bones[b].parent_bone;
    world[b] = (parent < 0 ? pose.root_rotation : world[parent]) * pose.bone_rotation[b];
  }
  return world;
}

std::vector<Eigen::Vector3d> JointPositions(const Skeleton& skeleton, const AnimationPose& pose) {
  const std::vector<Eigen::Quaterniond> world = WorldRotations(skeleton, pose);
  std::vector<Eigen::Vector3d> p(skeleton.joint_count(), pose.root_position);
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    p[bone.child_joint] = p[bone.parent_joint] + world[b] * (pose.bone_length[b] * skeleton.rest_pose.direction[b]);
  }
  return p;
}

}  // namespace keysketch::animate
