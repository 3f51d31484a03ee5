#include "keysketch/retarget/retarget.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "keysketch/animate/inbetween.h"
#include "keysketch/core/limits.h"

namespace keysketch::retarget {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// The template's rest pose, root at the origin, in its rest lengths.
std::vector<Vector3d> TemplateRest(const animate::Animation& animation) {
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

namespace {

// The root's rigid bones: template bones leaving the root that no rig bone of their own turns (the pelvis bones of
// `human`, rigid in the rig's hips), and their rest directions in the rig. Two or more that are not parallel
// (`spans`) set the root's turn; else the body frame does.
struct RootBones {
  std::vector<int> bones;
  std::vector<Vector3d> rest;
  bool spans = false;
};

RootBones RigidRootBones(const Skeleton& skeleton, const std::vector<DrivenBone>& driven, const RigWorld& rest_world,
                         int root) {
  RootBones r;
  for (const DrivenBone& d : driven) {
    const Bone& bone = skeleton.bones[d.template_bone];
    if (bone.parent_joint != skeleton.root_joint || !d.chain.empty()) continue;
    const Vector3d v = rest_world.origin[d.end] - rest_world.origin[root];
    if (v.norm() == 0) continue;
    r.bones.push_back(d.template_bone);
    r.rest.push_back(v.normalized());
  }
  for (size_t i = 1; i < r.rest.size(); ++i) r.spans |= r.rest[i].cross(r.rest[0]).norm() > 1e-3;
  return r;
}

// What the retargeting of every frame shares: the rig at rest, its frame, its size against the template's.
struct Setup {
  const animate::Animation& animation;
  const CharacterRig& rig;
  const Quaterniond& rig_axes;
  std::vector<DrivenBone> driven;
  int root = 0;  // the rig bone of the template's root
  RigPose rest;
  RigWorld rest_world;
  Eigen::Matrix3d rig_frame;
  RootBones rigid;
  double scale = 1;
  Vector3d template_root_rest;  // the template's root above its lowest rest joint
};

// The root's turn in frame `sample` (template joints `joints`): from its rigid bones, else its body frame.
Quaterniond RootTurn(const Setup& s, const animate::AnimationPose& sample, const std::vector<Vector3d>& joints) {
  const Skeleton& skeleton = s.animation.skeleton;
  if (s.rigid.spans) {
    std::vector<Vector3d> targets;
    for (int t : s.rigid.bones) {
      const Bone& bone = skeleton.bones[t];
      targets.push_back((s.rig_axes * (joints[bone.child_joint] - joints[bone.parent_joint])).normalized());
    }
    return BestTurn(s.rigid.rest, targets);
  }
  std::vector<Vector3d> turned(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) turned[j] = s.rig_axes * joints[j];
  Eigen::Matrix3d frame;
  return FrameOf(skeleton.frames.front(), turned, &frame)
             ? Quaterniond(Eigen::Matrix3d(frame * s.rig_frame.transpose())).normalized()
             : s.rig_axes * sample.root_rotation * s.rig_axes.conjugate();
}

// Each driven chain turned to point along its template bone, the turn shared along the chain.
void PointChains(const Setup& s, const std::vector<Vector3d>& joints, RigPose* pose) {
  const Skeleton& skeleton = s.animation.skeleton;
  RigWorld world = WorldOf(s.rig, *pose);
  for (const DrivenBone& d : s.driven) {
    if (d.chain.empty()) continue;
    const Bone& bone = skeleton.bones[d.template_bone];
    const Vector3d target = s.rig_axes * (joints[bone.child_joint] - joints[bone.parent_joint]);
    const Vector3d now = world.origin[d.end] - world.origin[d.chain.front()];
    if (target.norm() < 1e-12 || now.norm() < 1e-12) continue;  // a bone of no length points nowhere
    const Eigen::AngleAxisd swing(Quaterniond::FromTwoVectors(now, target));
    const double share = swing.angle() / static_cast<double>(d.chain.size());
    for (size_t i = 1; i < d.chain.size(); ++i) {
      TurnInWorld(s.rig, world, d.chain[i], Quaterniond(Eigen::AngleAxisd(share, swing.axis())), pose);
      world = WorldOf(s.rig, *pose);
    }
    // The first bone takes what is left, so the chain points exactly along the template bone.
    const Vector3d after = world.origin[d.end] - world.origin[d.chain.front()];
    TurnInWorld(s.rig, world, d.chain.front(), Quaterniond::FromTwoVectors(after, target), pose);
    world = WorldOf(s.rig, *pose);
  }
}

// The rig's pose at frame `f`: the root placed and turned, then every chain pointed.
RigPose PoseAt(const Setup& s, int f) {
  const animate::AnimationPose sample = animate::SampleAnimation(s.animation, f);
  const std::vector<Vector3d> joints = animate::JointPositions(s.animation.skeleton, sample);
  RigPose pose = s.rest;
  const Vector3d origin =
      s.rest_world.origin[s.root] + s.scale * (s.rig_axes * (sample.root_position - s.template_root_rest));
  const int root_parent = s.rig.bones[s.root].parent;
  if (root_parent < 0) {
    pose.translation[s.root] = origin;
  } else {
    pose.translation[s.root] = s.rest_world.rotation[root_parent].conjugate() *
                               (origin - s.rest_world.origin[root_parent]) / s.rest_world.scale[root_parent];
  }
  TurnInWorld(s.rig, s.rest_world, s.root, RootTurn(s, sample, joints), &pose);
  PointChains(s, joints, &pose);
  return pose;
}

// The rig posed at every frame from 0 to `last_frame`, and which of its bones move.
RigAnimation Sample(const Setup& s, int last_frame) {
  RigAnimation out;
  out.fps = s.animation.fps;
  out.rotation = s.rig_axes;
  out.scale = s.scale;
  out.moves.assign(s.rig.bone_count(), false);
  out.frames.reserve(last_frame + 1);
  for (int f = 0; f <= last_frame; ++f) {
    RigPose pose = PoseAt(s, f);
    for (int b = 0; b < s.rig.bone_count(); ++b) {
      if ((pose.translation[b] - s.rest.translation[b]).norm() > 1e-12 * (1 + s.rest.translation[b].norm()) ||
          std::abs(pose.rotation[b].dot(s.rest.rotation[b])) < 1 - 1e-12) {
        out.moves[b] = true;
      }
    }
    out.frames.push_back(std::move(pose));
  }
  return out;
}

}  // namespace

Result<RigAnimation> Retarget(const animate::Animation& animation, const CharacterRig& rig, const BoneMap& map,
                              const Quaterniond& rig_axes) {
  const Skeleton& skeleton = animation.skeleton;
  if (skeleton.frames.empty()) return Error{"template " + skeleton.name + " has no body frame to face the rig by"};
  if (animation.keys.empty()) return Error{"the animation has no keys"};
  Setup s{animation,
          rig,
          rig_axes,
          DrivenBones(rig, skeleton, map),
          map.bone_of_joint[skeleton.root_joint],
          RestPose(rig),
          {},
          {},
          {},
          1,
          {}};
  s.rest_world = WorldOf(rig, s.rest);
  std::vector<Vector3d> rig_joints(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) rig_joints[j] = s.rest_world.origin[map.bone_of_joint[j]];
  const BodyFrame& body = skeleton.frames.front();
  if (!FrameOf(body, rig_joints, &s.rig_frame)) {
    return Error{"the rig's rest pose does not show which way is up and which is left (template frame " + body.name +
                 "): its mapped bones lie on one line"};
  }
  s.rigid = RigidRootBones(skeleton, s.driven, s.rest_world, s.root);
  double rig_size = 0, template_size = 0;
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    rig_size += (rig_joints[bone.child_joint] - rig_joints[bone.parent_joint]).norm();
    template_size += animation.rest_lengths[b];
  }
  s.scale = rig_size / template_size;
  if (!std::isfinite(s.scale) || s.scale <= 0) return Error{"the rig's mapped bones all stand at one point"};
  // The animation stands its lowest joint on the ground.
  double lowest = 0;
  for (const Vector3d& p : TemplateRest(animation)) lowest = std::min(lowest, p.y());
  s.template_root_rest = Vector3d(0, -lowest, 0);

  const int last_frame = animation.key_frames.back();
  if (last_frame + 1 > kMaxAnimationFrames) {
    return Error{"the animation has " + std::to_string(last_frame + 1) + " frames; at most " +
                 std::to_string(kMaxAnimationFrames) + " are retargeted"};
  }
  return Sample(s, last_frame);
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
