#include "keysketch/retarget/bvh_character.h"

#include <array>
#include <numbers>

#include "keysketch/io/euler_angles.h"

namespace keysketch::retarget {
namespace {

constexpr double kPi = std::numbers::pi;
using io::BvhChannel;

bool IsRotation(BvhChannel c) {
  return c == BvhChannel::kXrotation || c == BvhChannel::kYrotation || c == BvhChannel::kZrotation;
}
int AxisOf(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition:
    case BvhChannel::kXrotation: return 0;
    case BvhChannel::kYposition:
    case BvhChannel::kYrotation: return 1;
    default: return 2;
  }
}

}  // namespace

CharacterRig RigFromBvh(const io::BvhClip& clip) {
  CharacterRig rig;
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    const io::BvhJoint& joint = clip.joints[j];
    RigBone bone;
    bone.name = joint.name;
    bone.parent = joint.parent;
    bone.source = static_cast<int>(j);
    bone.translation = joint.offset;
    rig.bones.push_back(std::move(bone));
  }
  return rig;
}

Eigen::Quaterniond BvhRigAxes(const io::BvhClip& clip, const Skeleton& skeleton, const BoneMap& map) {
  std::vector<Eigen::Vector3d> points;
  if (clip.frame_count() > 0) {
    points = io::BvhWorldPositions(clip, 0);
  } else {
    points = WorldOf(RigFromBvh(clip), RestPose(RigFromBvh(clip))).origin;
  }
  const JointVector& up = skeleton.frames.empty() ? skeleton.Path(skeleton.root_joint, skeleton.bones[0].child_joint)
                                                  : skeleton.frames.front().up;
  return TurnToUpAxis(points[map.bone_of_joint[up.to]] - points[map.bone_of_joint[up.from]]);
}

Result<io::BvhClip> RetargetedBvh(const io::BvhClip& rig_clip, const RigAnimation& animation,
                                  const std::string& rig_name) {
  io::BvhClip out = rig_clip;
  int columns = 0;
  for (const io::BvhJoint& joint : out.joints) columns += static_cast<int>(joint.channels.size());
  const int frames = static_cast<int>(animation.frames.size());
  out.frame_time_s = 1.0 / animation.fps;
  out.motion.setZero(frames, columns);
  for (size_t j = 0; j < out.joints.size(); ++j) {
    const io::BvhJoint& joint = out.joints[j];
    std::array<int, 3> axes{};
    std::array<int, 3> columns_of{};
    int rotations = 0;
    bool has_position = false;
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      if (IsRotation(joint.channels[c])) {
        if (rotations < 3) {
          axes[rotations] = AxisOf(joint.channels[c]);
          columns_of[rotations] = joint.first_channel + static_cast<int>(c);
        }
        ++rotations;
      } else {
        has_position = true;
      }
    }
    if (animation.moves[j] && rotations != 3) {
      return Error{rig_name + ": joint " + joint.name + " has " + std::to_string(rotations) +
                   " rotation channels; a joint the animation turns needs three"};
    }
    if (animation.moves[j] && joint.parent < 0 && !has_position) {
      return Error{rig_name + ": the root joint " + joint.name + " has no position channels, so it cannot move"};
    }
    std::array<double, 3> previous{0, 0, 0};
    for (int f = 0; f < frames; ++f) {
      const RigPose& pose = animation.frames[f];
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        if (!IsRotation(joint.channels[c])) {
          out.motion(f, joint.first_channel + static_cast<int>(c)) = pose.translation[j][AxisOf(joint.channels[c])];
        }
      }
      if (rotations != 3) continue;
      previous = io::ContinuousEulerAngles(pose.rotation[j].toRotationMatrix(), axes, previous);
      for (int i = 0; i < 3; ++i) out.motion(f, columns_of[i]) = previous[i] * 180 / kPi;
    }
  }
  if (!out.motion.allFinite()) return Error{rig_name + ": the retargeted motion comes out as no finite number"};
  return out;
}

}  // namespace keysketch::retarget
