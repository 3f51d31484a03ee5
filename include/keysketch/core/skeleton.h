// Skeleton: a validated template skeleton — joints, bones as a tree, body frames, joint limits. Constant: it
// never holds per-keyframe state. Built once from a RawTemplate by BuildSkeleton (core/skeleton_builder.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace keysketch {

enum class Side { kCenter, kLeft, kRight };

struct Bone {
  std::string name;
  int parent_joint = -1;
  int child_joint = -1;
  int parent_bone = -1;    // the bone ending at parent_joint; -1 when parent_joint is the root
  double rest_length = 0;  // template units; 0 when the template gives none
  int depth = 0;           // bones between this one and the root, this one included
};

// A vector between two joints, with the bones on the tree path between them: vector = Σ sign·(bone vector).
struct JointVector {
  int from = -1;
  int to = -1;
  struct Step {
    int bone;
    int sign;  // +1 when the path runs parent → child along the bone
  };
  std::vector<Step> path;
};

// A body frame (see RawFrame): y along `up`, x along `lateral` made orthogonal to y, z = x × y.
struct BodyFrame {
  std::string name;
  JointVector up;
  JointVector lateral;
};

struct SwingLimit {
  struct Row {
    double polar, azimuth_min, azimuth_max;  // radians; azimuth_max − azimuth_min ≤ 2π
  };
  int bone = -1;
  int frame = -1;
  bool mirrored = false;            // right-side bone: its frame x component is negated before the test
  Eigen::Matrix3d cone_from_frame;  // rows: zero, toward, pole (frame coords, left side)
  std::vector<Row> rows;            // sorted by polar angle
  Eigen::Vector3d preferred;        // unit, frame coords (left side)
};

struct HingeLimit {
  int bone = -1;
  int frame = -1;                 // -1: unsigned flexion only
  Eigen::Vector3d axis{1, 0, 0};  // frame coords; bend direction = axis⊥ × parent direction
  double min = 0, max = 0;        // radians
  double preferred = 0;           // radians
};

struct TwistLimit {
  int frame = -1;
  int reference = -1;
  double min = 0, max = 0, preferred = 0;  // radians
};

struct AngleLimit {
  JointVector a, b;
  double min = 0, max = 0, preferred = 0;  // radians
};

enum class LimitType { kSwing, kHinge, kTwist, kAngle };

struct JointLimit {
  LimitType type;
  std::string name;  // e.g. "l_upper_arm shoulder swing"
  SwingLimit swing;
  HingeLimit hinge;
  TwistLimit twist;
  AngleLimit angle;
};

struct BalancePreference {
  JointVector lean;     // e.g. pelvis → head
  JointVector lateral;  // right → left
};

// The validated rest pose (RawRestPose): what every exported rotation is measured from. In the rest pose every
// joint's rotation is the identity, so a bone's rest direction is also its direction in its parent's frame.
struct RestPose {
  std::string description;
  std::vector<Eigen::Vector3d> direction;  // per bone: unit, world axes (X left, Y up, Z forward)
  std::vector<Eigen::Vector3d> bend_axis;  // per bone: unit flexion axis of the joint at its parent end, or zero
};

struct Skeleton {
  std::string name;
  std::vector<std::string> joint_names;
  int root_joint = 0;
  std::vector<Bone> bones;           // parents before children
  std::vector<int> bone_into_joint;  // joint → the bone ending there, -1 for the root
  std::vector<Side> joint_side;
  std::vector<int> mirror_joint;  // joint → its left/right partner, or itself
  std::vector<BodyFrame> frames;
  std::vector<JointLimit> limits;
  bool has_balance = false;
  BalancePreference balance;
  bool has_rest_pose = false;  // the template gave a rest pose
  RestPose rest_pose;

  int joint_count() const { return static_cast<int>(joint_names.size()); }
  int bone_count() const { return static_cast<int>(bones.size()); }
  // Index of a joint or bone by name; -1 when absent.
  int FindJoint(const std::string& name) const;
  int FindBone(const std::string& name) const;
  // True when every bone has a rest length.
  bool HasRestLengths() const;
  // The length of the longest path between two joints measured in `lengths` (one per bone): the figure's size.
  double Diameter(const std::vector<double>& lengths) const;
  // The tree path between two joints.
  JointVector Path(int from, int to) const;
};

}  // namespace keysketch
