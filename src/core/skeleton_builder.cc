// BuildSkeleton: validates a RawTemplate once and turns it into a Skeleton (limits: skeleton_limits.cc).
#include "keysketch/core/skeleton_builder.h"

#include <iomanip>
#include <sstream>

#include "keysketch/core/limits.h"  // constants only
#include "skeleton_builder_internal.h"

namespace keysketch::internal {
namespace {

constexpr int kMaxJoints = kMaxTemplateJoints;

}  // namespace

Result<Skeleton> SkeletonBuilder::Run() {
  if (!Names() || !Tree() || !Pairs() || !Frames() || !Limits() || !Balance() || !RestPoseOf()) return Error{error_};
  return std::move(s_);
}

bool SkeletonBuilder::Fail(const std::string& place, const std::string& reason) {
  error_ = source_ + ": " + place + ": " + reason;
  return false;
}

bool SkeletonBuilder::Names() {
  if (raw_.name.empty()) return Fail("/name", "the template has no name");
  s_.name = raw_.name;
  if (raw_.joints.size() < 2) return Fail("/joints", "a template needs at least 2 joints");
  if (raw_.joints.size() > static_cast<size_t>(kMaxJoints)) {
    return Fail("/joints", std::to_string(raw_.joints.size()) + " joints; at most " + std::to_string(kMaxJoints));
  }
  for (size_t j = 0; j < raw_.joints.size(); ++j) {
    const std::string& name = raw_.joints[j];
    if (name.empty()) return Fail("/joints/" + std::to_string(j), "empty joint name");
    if (joint_index_.count(name)) return Fail("/joints/" + std::to_string(j), "duplicate joint '" + name + "'");
    joint_index_[name] = static_cast<int>(j);
  }
  s_.joint_names = raw_.joints;
  return true;
}

bool SkeletonBuilder::JointOf(const std::string& name, const std::string& place, int* joint) {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end()) return Fail(place, "unknown joint '" + name + "'");
  *joint = it->second;
  return true;
}

// Bone `b` as given: its name (not in `names`), joints and length checked; `into` says which of the `earlier`
// bones already ends at each joint.
bool SkeletonBuilder::BoneOf(size_t b, const std::vector<int>& into, const std::vector<Bone>& earlier,
                             std::set<std::string>* names, Bone* bone) {
  const RawBone& rb = raw_.bones[b];
  const std::string place = "/bones/" + std::to_string(b);
  bone->name = rb.name;
  if (rb.name.empty()) return Fail(place + "/name", "empty bone name");
  if (!names->insert(rb.name).second) return Fail(place + "/name", "duplicate bone '" + rb.name + "'");
  if (!JointOf(rb.parent, place + "/parent", &bone->parent_joint)) return false;
  if (!JointOf(rb.child, place + "/child", &bone->child_joint)) return false;
  if (bone->parent_joint == bone->child_joint) return Fail(place, "bone '" + rb.name + "' joins a joint to itself");
  if (bone->child_joint == s_.root_joint)
    return Fail(place + "/child", "the root '" + raw_.root + "' cannot be a child");
  if (into[bone->child_joint] >= 0) {
    return Fail(place + "/child", "joint '" + rb.child + "' is already the child of bone '" +
                                      earlier[into[bone->child_joint]].name + "'");
  }
  if (!rb.length) return true;
  if (!std::isfinite(*rb.length) || *rb.length <= 0) {
    return Fail(place + "/length", "length must be a positive finite number");
  }
  // Far beyond any template, near enough that the reconstruction's squares and products stay finite.
  if (*rb.length < kMinBoneLength || *rb.length > kMaxBoneLength) {
    std::ostringstream why;
    why << "length " << std::setprecision(10) << *rb.length << std::setprecision(6)
        << " is out of range: bone lengths are " << kMinBoneLength << " to " << kMaxBoneLength << " template units";
    return Fail(place + "/length", why.str());
  }
  bone->rest_length = *rb.length;
  return true;
}

// Bones ordered parents-first by walking down from the root; a joint never reached means a cycle or a piece
// hanging apart from the root.
bool SkeletonBuilder::OrderFromRoot(const std::vector<Bone>& unordered) {
  const int n = static_cast<int>(raw_.joints.size());
  std::vector<std::vector<int>> out(n);
  for (size_t b = 0; b < unordered.size(); ++b) out[unordered[b].parent_joint].push_back(static_cast<int>(b));
  s_.bone_into_joint.assign(n, -1);
  std::vector<int> queue{s_.root_joint};
  for (size_t q = 0; q < queue.size(); ++q) {
    for (int b : out[queue[q]]) {
      Bone bone = unordered[b];
      bone.parent_bone = s_.bone_into_joint[bone.parent_joint];
      bone.depth = bone.parent_bone < 0 ? 1 : s_.bones[bone.parent_bone].depth + 1;
      s_.bone_into_joint[bone.child_joint] = static_cast<int>(s_.bones.size());
      s_.bones.push_back(bone);
      queue.push_back(bone.child_joint);
    }
  }
  if (static_cast<int>(queue.size()) == n) return true;
  for (int j = 0; j < n; ++j) {
    if (j != s_.root_joint && s_.bone_into_joint[j] < 0) {
      return Fail("/bones", "joint '" + raw_.joints[j] + "' is not connected to the root '" + raw_.root +
                                "' (the bones form a cycle or a separate piece)");
    }
  }
  return true;
}

bool SkeletonBuilder::Tree() {
  const int n = static_cast<int>(raw_.joints.size());
  if (!JointOf(raw_.root, "/root", &s_.root_joint)) return false;
  if (static_cast<int>(raw_.bones.size()) != n - 1) {
    return Fail("/bones", std::to_string(raw_.bones.size()) + " bones for " + std::to_string(n) +
                              " joints; a tree of " + std::to_string(n) + " joints has " + std::to_string(n - 1));
  }
  std::vector<int> into(n, -1);
  std::vector<Bone> unordered;
  std::set<std::string> names;
  for (size_t b = 0; b < raw_.bones.size(); ++b) {
    Bone bone;
    if (!BoneOf(b, into, unordered, &names, &bone)) return false;
    into[bone.child_joint] = static_cast<int>(b);
    unordered.push_back(bone);
  }
  if (!OrderFromRoot(unordered)) return false;
  // Either every bone has a length or none has: half a set of lengths is almost always a typo.
  int with_length = 0;
  for (const RawBone& rb : raw_.bones) with_length += rb.length.has_value();
  if (with_length != 0 && with_length != static_cast<int>(raw_.bones.size())) {
    for (size_t b = 0; b < raw_.bones.size(); ++b) {
      if (!raw_.bones[b].length) {
        return Fail("/bones/" + std::to_string(b) + "/length", "missing: give every bone a length, or none");
      }
    }
  }
  return true;
}

bool SkeletonBuilder::Pairs() {
  const int n = s_.joint_count();
  s_.joint_side.assign(n, Side::kCenter);
  s_.mirror_joint.resize(n);
  for (int j = 0; j < n; ++j) s_.mirror_joint[j] = j;
  for (size_t p = 0; p < raw_.pairs.size(); ++p) {
    const std::string place = "/pairs/" + std::to_string(p);
    int left, right;
    if (!JointOf(raw_.pairs[p][0], place + "/0", &left) || !JointOf(raw_.pairs[p][1], place + "/1", &right)) {
      return false;
    }
    if (left == right) return Fail(place, "a joint cannot be its own left/right partner");
    if (s_.joint_side[left] != Side::kCenter || s_.joint_side[right] != Side::kCenter) {
      return Fail(place, "joint already in another left/right pair");
    }
    s_.joint_side[left] = Side::kLeft;
    s_.joint_side[right] = Side::kRight;
    s_.mirror_joint[left] = right;
    s_.mirror_joint[right] = left;
  }
  return true;
}

bool SkeletonBuilder::Vector(const std::array<std::string, 2>& joints, const std::string& place, JointVector* v) {
  int a, b;
  if (!JointOf(joints[0], place + "/0", &a) || !JointOf(joints[1], place + "/1", &b)) return false;
  if (a == b) return Fail(place, "a vector needs two different joints");
  *v = s_.Path(a, b);
  return true;
}

bool SkeletonBuilder::Frames() {
  for (size_t f = 0; f < raw_.frames.size(); ++f) {
    const RawFrame& rf = raw_.frames[f];
    const std::string place = "/frames/" + std::to_string(f);
    if (rf.name.empty()) return Fail(place + "/name", "empty frame name");
    for (const BodyFrame& other : s_.frames) {
      if (other.name == rf.name) return Fail(place + "/name", "duplicate frame '" + rf.name + "'");
    }
    BodyFrame frame;
    frame.name = rf.name;
    if (!Vector(rf.up, place + "/up", &frame.up) || !Vector(rf.lateral, place + "/lateral", &frame.lateral)) {
      return false;
    }
    s_.frames.push_back(frame);
  }
  return true;
}

bool SkeletonBuilder::FrameOf(const std::string& name, const std::string& place, int* frame) {
  for (size_t f = 0; f < s_.frames.size(); ++f) {
    if (s_.frames[f].name == name) {
      *frame = static_cast<int>(f);
      return true;
    }
  }
  return Fail(place, name.empty() ? "a frame is required" : "unknown frame '" + name + "'");
}

bool SkeletonBuilder::Direction(const std::array<double, 3>& v, const std::string& place, Eigen::Vector3d* out) {
  Eigen::Vector3d d(v[0], v[1], v[2]);
  if (!d.allFinite() || d.norm() < 1e-9) return Fail(place, "must be a non-zero finite direction");
  *out = d.normalized();
  return true;
}

bool SkeletonBuilder::Balance() {
  if (!raw_.balance) return true;
  const RawBalance& rb = *raw_.balance;
  int from, to;
  if (!JointOf(rb.from, "/balance/from", &from) || !JointOf(rb.to, "/balance/to", &to)) return false;
  if (from == to) return Fail("/balance/to", "must differ from /balance/from");
  s_.balance.lean = s_.Path(from, to);
  if (!Vector(rb.lateral, "/balance/lateral", &s_.balance.lateral)) return false;
  s_.has_balance = true;
  return true;
}

// The rest pose: every bone a direction (or none given at all), bend axes only on bones with a parent bone and
// not along the bone or its parent; each axis is made perpendicular to its bone's rest direction.
bool SkeletonBuilder::RestPoseOf() {
  if (!raw_.rest_pose) return true;
  const RawRestPose& rp = *raw_.rest_pose;
  RestPose& out = s_.rest_pose;
  out.description = rp.description;
  out.direction.assign(s_.bone_count(), Eigen::Vector3d::Zero());
  out.bend_axis.assign(s_.bone_count(), Eigen::Vector3d::Zero());
  for (const auto& [name, v] : rp.directions) {
    const std::string place = "/rest_pose/directions/" + name;
    const int bone = s_.FindBone(name);
    if (bone < 0) return Fail(place, "unknown bone '" + name + "'");
    if (!Direction(v, place, &out.direction[bone])) return false;
  }
  for (int b = 0; b < s_.bone_count(); ++b) {
    if (out.direction[b].isZero()) {
      return Fail("/rest_pose/directions", "missing bone '" + s_.bones[b].name + "': give every bone a direction");
    }
  }
  for (const auto& [name, v] : rp.bend_axes) {
    const std::string place = "/rest_pose/bend_axes/" + name;
    const int bone = s_.FindBone(name);
    if (bone < 0) return Fail(place, "unknown bone '" + name + "'");
    if (s_.bones[bone].parent_bone < 0) return Fail(place, "a bend axis needs a bone with a parent bone");
    Eigen::Vector3d axis;
    if (!Direction(v, place, &axis)) return false;
    for (int along : {bone, s_.bones[bone].parent_bone}) {
      if (std::abs(axis.dot(out.direction[along])) > std::cos(10 * kDegree)) {
        return Fail(place, "within 10 degrees of the rest direction of '" + s_.bones[along].name +
                               "': a flexion axis lies across the bones it joins");
      }
    }
    out.bend_axis[bone] = (axis - axis.dot(out.direction[bone]) * out.direction[bone]).normalized();
  }
  s_.has_rest_pose = true;
  return true;
}

}  // namespace keysketch::internal

namespace keysketch {

Result<Skeleton> BuildSkeleton(const RawTemplate& raw, const std::string& source) {
  return internal::SkeletonBuilder(raw, source).Run();
}

}  // namespace keysketch
