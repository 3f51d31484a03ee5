#include "keysketch/retarget/retarget.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "keysketch/io/inbetween.h"
#include "keysketch/io/limits.h"

namespace keysketch::retarget {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// The template's rest pose, root at the origin, in its rest lengths.
std::vector<Vector3d> TemplateRest(const io::Animation& animation) {
  const Skeleton& skeleton = animation.skeleton;
  std::vector<Vector3d> joints(skeleton.joint_count(), Vector3d::Zero());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    joints[bone.child_joint] = joints[bone.parent_joint] + animation.rest_lengths[b] * skeleton.rest_pose.direction[b];
  }
  return joints;
}

Vector3d Along(const JointVector& v, const std::vector<Vector3d>& joints) { return joints[v.to] - joints[v.from]; }

// Columns: lateral (made orthogonal to up), up, lateral × up; false when the two are (nearly) parallel.
bool FrameOf(const BodyFrame& frame, const std::vector<Vector3d>& joints, Eigen::Matrix3d* out) {
  const Vector3d up = Along(frame.up, joints).normalized();
  Vector3d lateral = Along(frame.lateral, joints);
  lateral -= lateral.dot(up) * up;
  if (!up.allFinite() || lateral.norm() < 1e-6 * Along(frame.up, joints).norm()) return false;
  lateral.normalize();
  out->col(0) = lateral;
  out->col(1) = up;
  out->col(2) = lateral.cross(up);
  return true;
}

// The least squares rotation taking each `from` to its `to` (Kabsch): the root's turn from its rigid bones.
Quaterniond BestTurn(const std::vector<Vector3d>& from, const std::vector<Vector3d>& to) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) h += from[i] * to[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return Quaterniond(Eigen::Matrix3d(svd.matrixV() * d * svd.matrixU().transpose())).normalized();
}

// Turns bone b (and all below it) by the world rotation `turn` about its own origin.
void TurnInWorld(const CharacterRig& rig, const RigWorld& world, int b, const Quaterniond& turn, RigPose* pose) {
  const int p = rig.bones[b].parent;
  const Quaterniond parent = p < 0 ? Quaterniond::Identity() : world.rotation[p];
  pose->rotation[b] = (parent.conjugate() * turn * parent * pose->rotation[b]).normalized();
}

// True when rig bone `x` is above (or at) the rig bone of another template bone leaving the same joint as `t`: a
// bone both legs hang from (Character Creator's pelvis) turns with what is above it, not with one of them.
bool OnSiblingPath(const CharacterRig& rig, const Skeleton& skeleton, const BoneMap& map, int t, int x) {
  for (int s = 0; s < skeleton.bone_count(); ++s) {
    if (s == t || skeleton.bones[s].parent_joint != skeleton.bones[t].parent_joint) continue;
    for (int b = map.bone_of_joint[skeleton.bones[s].child_joint]; b >= 0; b = rig.bones[b].parent) {
      if (b == x) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<DrivenBone> DrivenBones(const CharacterRig& rig, const Skeleton& skeleton, const BoneMap& map) {
  std::vector<bool> taken(rig.bone_count(), false);
  for (int b : rig.PathFromRoot(map.bone_of_joint[skeleton.root_joint])) taken[b] = true;
  std::vector<DrivenBone> driven;
  for (int t = 0; t < skeleton.bone_count(); ++t) {
    const Bone& bone = skeleton.bones[t];
    const std::vector<int> to_parent = rig.PathFromRoot(map.bone_of_joint[bone.parent_joint]);
    const std::vector<int> to_end = rig.PathFromRoot(map.bone_of_joint[bone.child_joint]);
    size_t common = 0;  // the paths agree on their first `common` bones; the last of those is where they part
    while (common < to_parent.size() && common < to_end.size() && to_parent[common] == to_end[common]) ++common;
    DrivenBone d{t, {}, to_end.back()};
    for (size_t i = common - 1; i + 1 < to_end.size(); ++i) {
      if (!taken[to_end[i]] && !OnSiblingPath(rig, skeleton, map, t, to_end[i])) {
        d.chain.push_back(to_end[i]);
        taken[to_end[i]] = true;
      }
    }
    driven.push_back(std::move(d));
  }
  return driven;
}

Result<RigAnimation> Retarget(const io::Animation& animation, const CharacterRig& rig, const BoneMap& map,
                              const Quaterniond& rig_axes) {
  const Skeleton& skeleton = animation.skeleton;
  if (skeleton.frames.empty()) return Error{"template " + skeleton.name + " has no body frame to face the rig by"};
  if (animation.keys.empty()) return Error{"the animation has no keys"};
  const int root = map.bone_of_joint[skeleton.root_joint];
  const RigPose rest = RestPose(rig);
  const RigWorld rest_world = WorldOf(rig, rest);

  std::vector<Vector3d> rig_joints(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) rig_joints[j] = rest_world.origin[map.bone_of_joint[j]];
  const std::vector<Vector3d> template_joints = TemplateRest(animation);
  const std::vector<DrivenBone> driven = DrivenBones(rig, skeleton, map);

  RigAnimation out;
  out.fps = animation.fps;
  out.rotation = rig_axes;
  Eigen::Matrix3d rig_frame;
  const BodyFrame& body = skeleton.frames.front();
  if (!FrameOf(body, rig_joints, &rig_frame)) {
    return Error{"the rig's rest pose does not show which way is up and which is left (template frame " + body.name +
                 "): its mapped bones lie on one line"};
  }
  // The root's rigid bones: template bones leaving the root that no rig bone of their own turns (the pelvis
  // bones of `human`, rigid in the rig's hips). Two or more that are not parallel set the root's turn; else the
  // body frame does.
  std::vector<int> rigid;
  std::vector<Vector3d> rigid_rest;
  for (const DrivenBone& d : driven) {
    const Bone& bone = skeleton.bones[d.template_bone];
    if (bone.parent_joint != skeleton.root_joint || !d.chain.empty()) continue;
    const Vector3d v = rest_world.origin[d.end] - rest_world.origin[root];
    if (v.norm() == 0) continue;
    rigid.push_back(d.template_bone);
    rigid_rest.push_back(v.normalized());
  }
  bool rigid_spans = false;
  for (size_t i = 1; i < rigid_rest.size(); ++i) rigid_spans |= rigid_rest[i].cross(rigid_rest[0]).norm() > 1e-3;
  double rig_size = 0, template_size = 0;
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    rig_size += (rig_joints[bone.child_joint] - rig_joints[bone.parent_joint]).norm();
    template_size += animation.rest_lengths[b];
  }
  out.scale = rig_size / template_size;
  if (!std::isfinite(out.scale) || out.scale <= 0) return Error{"the rig's mapped bones all stand at one point"};
  // The template's root above its lowest rest joint: the animation stands its lowest joint on the ground.
  double lowest = 0;
  for (const Vector3d& p : template_joints) lowest = std::min(lowest, p.y());
  const Vector3d template_root_rest(0, -lowest, 0);

  const int last_frame = animation.key_frames.back();
  if (last_frame + 1 > io::kMaxAnimationFrames) {
    return Error{"the animation has " + std::to_string(last_frame + 1) + " frames; at most " +
                 std::to_string(io::kMaxAnimationFrames) + " are retargeted"};
  }
  out.moves.assign(rig.bone_count(), false);
  out.frames.reserve(last_frame + 1);
  const int root_parent = rig.bones[root].parent;
  for (int f = 0; f <= last_frame; ++f) {
    const io::AnimationPose sample = io::SampleAnimation(animation, f);
    const std::vector<Vector3d> joints = io::JointPositions(skeleton, sample);
    RigPose pose = rest;
    // The root: the template root's turn and place, laid onto the rig.
    const Vector3d origin =
        rest_world.origin[root] + out.scale * (rig_axes * (sample.root_position - template_root_rest));
    Quaterniond turn;
    if (rigid_spans) {
      std::vector<Vector3d> targets;
      for (int t : rigid) {
        const Bone& bone = skeleton.bones[t];
        targets.push_back((rig_axes * (joints[bone.child_joint] - joints[bone.parent_joint])).normalized());
      }
      turn = BestTurn(rigid_rest, targets);
    } else {
      std::vector<Vector3d> turned(joints.size());
      for (size_t j = 0; j < joints.size(); ++j) turned[j] = rig_axes * joints[j];
      Eigen::Matrix3d frame;
      turn = FrameOf(body, turned, &frame) ? Quaterniond(Eigen::Matrix3d(frame * rig_frame.transpose())).normalized()
                                           : rig_axes * sample.root_rotation * rig_axes.conjugate();
    }
    if (root_parent < 0) {
      pose.translation[root] = origin;
    } else {
      pose.translation[root] = rest_world.rotation[root_parent].conjugate() *
                               (origin - rest_world.origin[root_parent]) / rest_world.scale[root_parent];
    }
    TurnInWorld(rig, rest_world, root, turn, &pose);
    RigWorld world = WorldOf(rig, pose);
    for (const DrivenBone& d : driven) {
      if (d.chain.empty()) continue;
      const Bone& bone = skeleton.bones[d.template_bone];
      const Vector3d target = rig_axes * (joints[bone.child_joint] - joints[bone.parent_joint]);
      const Vector3d now = world.origin[d.end] - world.origin[d.chain.front()];
      if (target.norm() < 1e-12 || now.norm() < 1e-12) continue;  // a bone of no length points nowhere
      const Eigen::AngleAxisd swing(Quaterniond::FromTwoVectors(now, target));
      const double share = swing.angle() / static_cast<double>(d.chain.size());
      for (size_t i = 1; i < d.chain.size(); ++i) {
        TurnInWorld(rig, world, d.chain[i], Quaterniond(Eigen::AngleAxisd(share, swing.axis())), &pose);
        world = WorldOf(rig, pose);
      }
      // The first bone takes what is left, so the chain points exactly along the template bone.
      const Vector3d after = world.origin[d.end] - world.origin[d.chain.front()];
      TurnInWorld(rig, world, d.chain.front(), Quaterniond::FromTwoVectors(after, target), &pose);
      world = WorldOf(rig, pose);
    }
    for (int b = 0; b < rig.bone_count(); ++b) {
      if ((pose.translation[b] - rest.translation[b]).norm() > 1e-12 * (1 + rest.translation[b].norm()) ||
          std::abs(pose.rotation[b].dot(rest.rotation[b])) < 1 - 1e-12) {
        out.moves[b] = true;
      }
    }
    out.frames.push_back(std::move(pose));
  }
  return out;
}

Quaterniond TurnToUpAxis(const Vector3d& up) {
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(up[a]) > std::abs(up[axis])) axis = a;
  }
  Vector3d nearest = Vector3d::Zero();
  nearest[axis] = up[axis] < 0 ? -1 : 1;
  // Y down (a rig upside down in its file) turns about X, so the figure's left stays its left.
  if (nearest.y() < 0) return Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitX()));
  return Quaterniond::FromTwoVectors(Vector3d::UnitY(), nearest);
}

}  // namespace keysketch::retarget
