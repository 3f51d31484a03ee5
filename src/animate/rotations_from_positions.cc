// The twist convention (docs/export.md). Every rotation is found as world_from_bone = F(posed) · F(rest)ᵀ, with
// F(y, u) the orthonormal frame whose y axis is the bone's direction and whose x axis is the reference u made
// perpendicular to it; only the reference differs from rule to rule. The same rule evaluated on the rest pose
// gives the rest reference, so the rest pose itself gets identity rotations everywhere.
#include "keysketch/animate/rotations_from_positions.h"
#include "keysketch/core/check.h"

#include <algorithm>
#include <cmath>

namespace keysketch::animate {
namespace {

constexpr double kTiny = 1e-9;

enum class Rule { kNoTwist, kFrameLateral, kFrameUp, kBendPlane };

struct TwistRule {
  Rule rule = Rule::kNoTwist;
  int frame = -1;             // kFrameLateral, kFrameUp
  int hinge_bone = -1;        // kBendPlane: the child bone whose parent joint is the hinge
  bool signed_hinge = false;  // the template limits the hinge's bend with a sign (hyperextension possible)
};

bool PathHas(const JointVector& v, int bone) {
  return std::any_of(v.path.begin(), v.path.end(), [bone](const JointVector::Step& s) { return s.bone == bone; });
}

int Distance(const Skeleton& s, int a, int b) { return static_cast<int>(s.Path(a, b).path.size()); }

// Bones between joint `from` and the two lateral joints of `frame`: how close the frame's lateral line is.
int LateralDistance(const Skeleton& s, int frame, int from) {
  return Distance(s, from, s.frames[frame].lateral.from) + Distance(s, from, s.frames[frame].lateral.to);
}

int RootFrame(const Skeleton& s) {
  int best = -1;
  for (int f = 0; f < static_cast<int>(s.frames.size()); ++f) {
    if (best < 0 || LateralDistance(s, f, s.root_joint) < LateralDistance(s, best, s.root_joint)) best = f;
  }
  return best;
}

TwistRule RuleOf(const Skeleton& s, int b) {
  TwistRule r;
  for (int c = 0; c < s.bone_count(); ++c) {
    if (s.bones[c].parent_bone == b && !s.rest_pose.bend_axis[c].isZero()) {
      r.rule = Rule::kBendPlane;
      r.hinge_bone = c;
      for (const JointLimit& l : s.limits) {
        if (l.type == LimitType::kHinge && l.hinge.bone == c && l.hinge.frame >= 0) r.signed_hinge = true;
      }
      return r;
    }
  }
  for (int f = 0; f < static_cast<int>(s.frames.size()); ++f) {
    if (PathHas(s.frames[f].up, b) && (r.frame < 0 || LateralDistance(s, f, s.bones[b].child_joint) <
                                                          LateralDistance(s, r.frame, s.bones[b].child_joint))) {
      r.rule = Rule::kFrameLateral;
      r.frame = f;
    }
  }
  if (r.frame >= 0) return r;
  for (int f = 0; f < static_cast<int>(s.frames.size()); ++f) {
    if (PathHas(s.frames[f].lateral, b)) {
      r.rule = Rule::kFrameUp;
      r.frame = f;
      return r;
    }
  }
  return r;
}

Eigen::Vector3d VectorOf(const JointVector& v, const std::vector<Eigen::Vector3d>& p) { return p[v.to] - p[v.from]; }

// `u` made perpendicular to unit `y` and unit; false when they are (nearly) parallel.
bool Perpendicular(const Eigen::Vector3d& u, const Eigen::Vector3d& y, Eigen::Vector3d* out) {
  const Eigen::Vector3d p = u - u.dot(y) * y;
  if (p.norm() < 1e-6 * std::max(1.0, u.norm())) return false;
  *out = p.normalized();
  return true;
}

// Columns x = u (unit, ⟂ y), y, z = x × y.
Eigen::Matrix3d Frame(const Eigen::Vector3d& y, const Eigen::Vector3d& u) {
  Eigen::Matrix3d m;
  m.col(0) = u;
  m.col(1) = y;
  m.col(2) = u.cross(y);
  return m;
}

Eigen::Quaterniond FromFrames(const Eigen::Matrix3d& posed, const Eigen::Matrix3d& rest) {
  return Eigen::Quaterniond(posed * rest.transpose()).normalized();
}

// The body frame as a matrix (columns x, y, z), or false when its vectors are parallel.
bool BodyFrameMatrix(const BodyFrame& f, const std::vector<Eigen::Vector3d>& p, Eigen::Matrix3d* out) {
  const Eigen::Vector3d up = VectorOf(f.up, p);
  if (up.norm() < kTiny) return false;
  Eigen::Vector3d x;
  if (!Perpendicular(VectorOf(f.lateral, p), up.normalized(), &x)) return false;
  *out = Frame(up.normalized(), x);
  return true;
}

double Smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Rest-pose joint positions (root at the origin) with the given lengths.
std::vector<Eigen::Vector3d> RestJoints(const Skeleton& s, const std::vector<double>& lengths) {
  std::vector<Eigen::Vector3d> p(s.joint_count(), Eigen::Vector3d::Zero());
  for (int b = 0; b < s.bone_count(); ++b) {
    p[s.bones[b].child_joint] = p[s.bones[b].parent_joint] + lengths[b] * s.rest_pose.direction[b];
  }
  return p;
}

// The root's turn: the root body frame's posed axes against its rest axes (none when the skeleton has no root
// frame or either frame is degenerate).
Eigen::Quaterniond RootRotation(const Skeleton& s, const std::vector<Eigen::Vector3d>& joints,
                                const std::vector<Eigen::Vector3d>& rest) {
  const int root_frame = RootFrame(s);
  Eigen::Matrix3d posed_frame, rest_frame;
  if (root_frame >= 0 && BodyFrameMatrix(s.frames[root_frame], joints, &posed_frame) &&
      BodyFrameMatrix(s.frames[root_frame], rest, &rest_frame)) {
    return FromFrames(posed_frame, rest_frame);
  }
  return Eigen::Quaterniond::Identity();
}

// The direction across bone `b` that fixes its twist, at rest (`u_rest`) and posed (`u`), by the bone's twist rule;
// false when it has none (the bone keeps the turn without twist, `no_twist`). `d`: the bone's posed direction.
bool TwistReference(const Skeleton& s, int b, const Eigen::Quaterniond& no_twist, const Eigen::Vector3d& d,
                    const std::vector<Eigen::Vector3d>& joints, const std::vector<Eigen::Vector3d>& rest,
                    Eigen::Vector3d* u_rest, Eigen::Vector3d* u) {
  const Eigen::Vector3d r = s.rest_pose.direction[b];
  const TwistRule rule = RuleOf(s, b);
  switch (rule.rule) {
    case Rule::kNoTwist: return false;
    case Rule::kFrameLateral:
    case Rule::kFrameUp: {
      const BodyFrame& f = s.frames[rule.frame];
      const JointVector& v = rule.rule == Rule::kFrameLateral ? f.lateral : f.up;
      return Perpendicular(VectorOf(v, rest), r, u_rest) && Perpendicular(VectorOf(v, joints), d, u);
    }
    case Rule::kBendPlane: {
      const int c = rule.hinge_bone;
      if (!Perpendicular(s.rest_pose.bend_axis[c], r, u_rest)) return false;
      const Eigen::Vector3d fallback = no_twist * *u_rest;  // the no-twist reference
      const Bone& child = s.bones[c];
      const Eigen::Vector3d dc = joints[child.child_joint] - joints[child.parent_joint];
      Eigen::Vector3d n = d.cross(dc);
      const double bend = std::atan2(n.norm(), d.dot(dc));
      double weight = 0;
      if (dc.norm() > kTiny && n.norm() > kTiny * dc.norm()) {
        n.normalize();
        // A hinge limited with a sign may hyperextend: then the bend runs the other way about the same axis.
        if (rule.signed_hinge && n.dot(fallback) < 0) n = -n;
        weight = Smoothstep(kBendPlaneNone, kBendPlaneFull, bend);
      }
      // Turn the no-twist reference about the bone towards the bend-plane normal, all the way once bent.
      const double angle = weight > 0 ? std::atan2(fallback.cross(n).dot(d), fallback.dot(n)) : 0.0;
      *u = Eigen::AngleAxisd(weight * angle, d) * fallback;
      return true;
    }
  }
  return false;
}

}  // namespace

AnimationPose RotationsFromPositions(const Skeleton& s, const std::vector<Eigen::Vector3d>& joints) {
  KS_CHECK(s.has_rest_pose && static_cast<int>(joints.size()) == s.joint_count(), "positions for another skeleton");
  const int bones = s.bone_count();
  AnimationPose pose;
  pose.root_position = joints[s.root_joint];
  pose.bone_length.resize(bones);
  for (int b = 0; b < bones; ++b) {
    pose.bone_length[b] = (joints[s.bones[b].child_joint] - joints[s.bones[b].parent_joint]).norm();
  }
  // The rest pose with this keyframe's lengths, so body-frame vectors that span several bones compare like for
  // like (with unit lengths where a bone has collapsed).
  std::vector<double> rest_lengths = pose.bone_length;
  for (double& l : rest_lengths) l = l > kTiny ? l : 1.0;
  const std::vector<Eigen::Vector3d> rest = RestJoints(s, rest_lengths);
  const Eigen::Quaterniond root = RootRotation(s, joints, rest);
  pose.root_rotation = root;

  std::vector<Eigen::Quaterniond> world(bones);
  pose.bone_rotation.resize(bones);
  for (int b = 0; b < bones; ++b) {
    const Bone& bone = s.bones[b];
    const Eigen::Quaterniond parent = bone.parent_bone < 0 ? root : world[bone.parent_bone];
    const Eigen::Vector3d r = s.rest_pose.direction[b];
    const Eigen::Vector3d carried = parent * r;  // where the parent alone would point the bone
    const Eigen::Vector3d d = pose.bone_length[b] > kTiny
                                  ? Eigen::Vector3d((joints[bone.child_joint] - joints[bone.parent_joint]).normalized())
                                  : carried;
    const Eigen::Quaterniond no_twist = (Eigen::Quaterniond::FromTwoVectors(carried, d) * parent).normalized();
    Eigen::Vector3d u_rest, u;
    world[b] = TwistReference(s, b, no_twist, d, joints, rest, &u_rest, &u) ? FromFrames(Frame(d, u), Frame(r, u_rest))
                                                                            : no_twist;
    pose.bone_rotation[b] = (parent.conjugate() * world[b]).normalized();
  }
  return pose;
}

}  // namespace keysketch::animate
