// Joint limits on bone directions: how far a pose lies outside each limit, and how close it is to the preferred
// angle. Inputs are the pose's 3D bone vectors; everything else comes from the Skeleton.
//
// Drawn figures are imprecise, so every limit is widened by the angle that a drawing error could have turned the
// vectors it reads (DirectionUncertainty): short and foreshortened bones get wide margins, long bones drawn
// in the image plane narrow ones.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "keysketch/core/skeleton.h"

namespace keysketch {

// DirectionUncertainty of multi-bone vectors (shoulder and hip lines, angle limits' vectors) for every depth-sign
// combination of the bones on their path, precomputed once per keyframe.
class VectorUncertaintyCache {
 public:
  // bone_vectors_toward: the keyframe's bone vectors with every bone pointing towards the viewer.
  VectorUncertaintyCache(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& bone_vectors_toward,
                         double drawing_error);
  // The uncertainty of `v` for the pose whose bone vectors are given, or a negative number when `v` is not cached.
  double Find(const JointVector& v, const std::vector<Eigen::Vector3d>& bone_vectors) const;

 private:
  struct Entry {
    const JointVector* vector;
    std::vector<double> by_signs;  // bit i: path[i]'s bone points towards the viewer
  };
  std::vector<Entry> entries_;
};

struct LimitTolerance {
  double drawing_error = 0;  // how far a drawn joint may be off, world units (pixels / scale)
  double margin = 0;         // radians added to every limit (anatomical slack)
  // Optional: per bone, DirectionUncertainty of its vector (the same for both depth signs), precomputed once per
  // keyframe because limits are evaluated for many sign combinations.
  const std::vector<double>* bone_uncertainty = nullptr;
  const VectorUncertaintyCache* vector_uncertainty = nullptr;  // optional, likewise
};

struct LimitResult {
  double violation = 0;   // radians outside the widened limit; 0 inside
  double preference = 1;  // in [0.5, 1]: 1 at the preferred angle, 0.5 at or beyond the limit
};

// A right-handed body frame in world coordinates: columns x (lateral, towards the left side), y (up), z = x × y.
struct FrameAxes {
  Eigen::Matrix3d world_from_frame = Eigen::Matrix3d::Identity();
  bool valid = false;  // false when the lateral vector is (nearly) parallel to up
};

// Σ sign · bone vector along a joint vector's path. bone_vectors: one 3D vector (child − parent) per bone.
Eigen::Vector3d VectorOf(const JointVector& v, const std::vector<Eigen::Vector3d>& bone_vectors);

FrameAxes FrameOf(const BodyFrame& frame, const std::vector<Eigen::Vector3d>& bone_vectors);

// The angle (radians, ≤ π/2) by which a drawing error of `drawing_error` at each end could turn `v`, a 3D vector
// whose x, y are as drawn and whose z was reconstructed from its drawn length.
double DirectionUncertainty(const Eigen::Vector3d& v, double drawing_error);

LimitResult EvaluateLimit(const Skeleton& skeleton, const JointLimit& limit,
                          const std::vector<Eigen::Vector3d>& bone_vectors, const LimitTolerance& tolerance);

// Balance preference in [0.5, 1]: 1 unless the lean vector's end is behind its start (behind = against
// lateral × world up); then it falls linearly with the lean's angle from world up, to 0.5 at 90°.
double EvaluateBalance(const BalancePreference& balance, const std::vector<Eigen::Vector3d>& bone_vectors);

// The bones whose direction a limit (or the balance) reads, sorted: its scope for dynamic programming.
std::vector<int> LimitScope(const Skeleton& skeleton, const JointLimit& limit);
std::vector<int> BalanceScope(const BalancePreference& balance);

}  // namespace keysketch
