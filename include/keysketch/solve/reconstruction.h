// Reconstruction of a labeled drawing (paper §4, eqs. 1–3): a scaled orthographic camera, q = s·(X, −Y) with
// image y down and world Y up, and for each bone a depth offset dZ = ±sqrt(l² − d²/s²) between its ends. The 2^n
// poses are a sign per bone; they are never enumerated here (see solve/pose_search.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/poses.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch {

enum class ScaleMode {
  kGiven,   // ScaleOptions::scale, e.g. 1 when lengths were measured on the same drawings
  kTaylor,  // Taylor's minimum scale: s = max over bones of drawn length / template length
  kRobust,  // the `quantile` of drawn/template ratios: one bone drawn too long does not shrink the whole figure
};

struct ScaleOptions {
  ScaleMode mode = ScaleMode::kRobust;
  double scale = 1.0;      // pixels per template unit, for kGiven
  double quantile = 0.85;  // for kRobust, in (0, 1]
  // Returns false and sets *error when the options make no sense.
  bool Validate(std::string* error) const;
};

// The pose-independent part of a keyframe's reconstruction.
struct Reconstruction {
  double scale = 1;                       // s, pixels per template unit
  std::vector<Eigen::Vector2d> joint_xy;  // J world (X, Y) = (u/s, −v/s), template units
  std::vector<double> length;             // per bone: the length used (template length, or d/s when stretched)
  std::vector<double> template_length;    // per bone: the length it was given, l (equal to `length` unless stretched)
  std::vector<double> depth_offset;       // per bone: |dZ| ≥ 0
  std::vector<bool> stretched;            // per bone: drawn longer than s·l; its length became d/s in this frame
  std::vector<int> StretchedBones() const;
};

// Reconstructs a labeled keyframe. joints_px: J points in template order, pixels. lengths: one per bone, template
// units, all positive.
Result<Reconstruction> Reconstruct(const Skeleton& skeleton, const std::vector<Eigen::Vector2d>& joints_px,
                                   const std::vector<double>& lengths, const ScaleOptions& options);

// The 3D bone vectors (child − parent) of the pose with the given signs: one per bone, template units.
std::vector<Eigen::Vector3d> BoneVectors(const Reconstruction& r, const Skeleton& skeleton, const BoneSigns& signs);
// The 3D joint positions of the pose: J points, root at Z = 0, template units.
std::vector<Eigen::Vector3d> JointPositions(const Reconstruction& r, const Skeleton& skeleton, const BoneSigns& signs);

// Bone lengths from a rest-pose drawing parallel to the image plane (J points in template order, pixels): the
// drawn lengths, in pixels (reconstruct its keyframes with ScaleMode::kGiven and scale 1 if drawn at one scale).
std::vector<double> LengthsFromRestDrawing(const Skeleton& skeleton, const std::vector<Eigen::Vector2d>& rest_px);
// Bone lengths as the longest drawn length of each bone over all keyframes (paper §3), pixels.
std::vector<double> LengthsFromLongestDrawn(const Skeleton& skeleton,
                                            const std::vector<std::vector<Eigen::Vector2d>>& keyframes_px);

}  // namespace keysketch
