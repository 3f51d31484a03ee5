// BuildSkeleton (keysketch/core/skeleton_builder.h) as one class in two files: skeleton_builder.cc checks the
// names, the tree, the left/right pairs, the frames, the balance and the rest pose; skeleton_limits.cc the joint
// limits. Not a public header.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "keysketch/core/raw_template.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::internal {

inline constexpr double kDegree = M_PI / 180.0;

class SkeletonBuilder {
 public:
  SkeletonBuilder(const RawTemplate& raw, const std::string& source) : raw_(raw), source_(source) {}
  Result<Skeleton> Run();

 private:
  bool Fail(const std::string& place, const std::string& reason);
  bool Names();
  bool JointOf(const std::string& name, const std::string& place, int* joint);
  // Bone `b` as given: its name (not in `names`), joints and length checked; `into` says which of the `earlier`
  // bones already ends at each joint.
  bool BoneOf(size_t b, const std::vector<int>& into, const std::vector<Bone>& earlier, std::set<std::string>* names,
              Bone* bone);
  // Bones ordered parents-first by walking down from the root; a joint never reached means a cycle or a piece
  // hanging apart from the root.
  bool OrderFromRoot(const std::vector<Bone>& unordered);
  bool Tree();
  bool Pairs();
  bool Vector(const std::array<std::string, 2>& joints, const std::string& place, JointVector* v);
  bool Frames();
  bool FrameOf(const std::string& name, const std::string& place, int* frame);
  bool Range(const std::array<double, 2>& r, const std::string& place, double lo, double hi);
  bool Direction(const std::array<double, 3>& v, const std::string& place, Eigen::Vector3d* out);
  bool Preferred(const std::optional<double>& p, const std::array<double, 2>& range, const std::string& place,
                 double* out);

  // skeleton_limits.cc
  // The limit's range, checked to lie in [lo, hi] degrees (at `place` + `range_place`), in radians, and its
  // preferred angle (the middle when none is given).
  bool Angles(const RawLimit& rl, const std::string& place, const std::string& range_place, double lo, double hi,
              double* min, double* max, double* preferred);
  bool Limits();
  bool SwingOf(const RawLimit& rl, const std::string& place, int bone);
  bool HingeOf(const RawLimit& rl, const std::string& place, int bone, const std::string& bone_place);
  bool TwistOf(const RawLimit& rl, const std::string& place);
  bool AngleOf(const RawLimit& rl, const std::string& place);

  bool Balance();
  // The rest pose: every bone a direction (or none given at all), bend axes only on bones with a parent bone and
  // not along the bone or its parent; each axis is made perpendicular to its bone's rest direction.
  bool RestPoseOf();

  const RawTemplate& raw_;
  const std::string& source_;
  Skeleton s_;
  std::map<std::string, int> joint_index_;
  std::string error_;
};

}  // namespace keysketch::internal
