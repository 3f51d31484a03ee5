// Animation: keyframes as an animation package wants them — the template's rest pose, and per key a frame number,
// the root's position and every joint's rotation (docs/export.md). Built from keyframe joint positions by
// MakeAnimation; in-betweens come from animate/inbetween.h, files from io/bvh_export.h and io/gltf_export.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::animate {

// How the root moves between keys (rotations are always slerped).
enum class RootPath {
  kLinear,  // straight lines between the keys' root positions
  kSpline,  // a cubic Hermite through every key, tangents by central differences (Catmull-Rom); C1 at the keys
};

// The figure at one instant. Export units: the template's (metres for the bundled templates).
struct AnimationPose {
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();            // the root joint, world
  Eigen::Quaterniond root_rotation = Eigen::Quaterniond::Identity();  // world_from_root: the root frame's turn
  std::vector<Eigen::Quaterniond> bone_rotation;  // per bone: parent_from_bone, relative to the parent bone's
                                                  // rotation (the root's for bones leaving the root)
  std::vector<double> bone_length;                // per bone
};

struct Animation {
  Skeleton skeleton;  // has_rest_pose
  double fps = 24;    // frames per second
  RootPath root_path = RootPath::kLinear;
  std::vector<int> key_frames;       // one per key, strictly increasing frame numbers (time = frame / fps)
  std::vector<AnimationPose> keys;   // one per key; each quaternion on the same side as the previous key's
  std::vector<double> rest_lengths;  // per bone: the length the files' fixed offsets use (median over the keys)

  int key_count() const { return static_cast<int>(keys.size()); }
  // Height of the rest pose (Y extent of its joints with rest_lengths): the scale tolerances are given in.
  double FigureHeight() const;
};

struct AnimationOptions {
  double fps = 24;
  int frame_step = 12;          // keys every frame_step frames from frame 0 when key_frames is empty
  std::vector<int> key_frames;  // explicit frame numbers, one per key, ≥ 0, strictly increasing
  RootPath root_path = RootPath::kLinear;
  // Export units per input unit; 0: the median over bones of template length / keyframe length when the template
  // has lengths (so poses measured in pixels come out at the template's size), else 1.
  double scale = 0;
  // Move the whole animation (one constant shift, after scaling) so that the first key's root is over the origin
  // (X = Z = 0) and the lowest joint of any key stands on Y = 0. Poses keep the figure where it was drawn on the
  // page, which in a 3D package is below the floor and off to the side. False keeps the poses' coordinates.
  bool place_on_ground = true;
  bool Validate(int key_count, std::string* error) const;
};

// An animation from keyframe joint positions (K keyframes × J joints, template order, X right, Y up, Z towards
// the viewer). Fails, saying why, when the skeleton has no rest pose, the options are invalid or a position is
// not finite.
Result<Animation> MakeAnimation(const Skeleton& skeleton, const std::vector<std::vector<Eigen::Vector3d>>& keyframes,
                                const AnimationOptions& options);

// World rotations of every bone (world_from_bone, B) in a pose: the root's rotation times the local rotations
// down the tree.
std::vector<Eigen::Quaterniond> WorldRotations(const Skeleton& skeleton, const AnimationPose& pose);

// Forward kinematics: the J joint positions (world) of a pose, each child joint = parent joint +
// world_from_bone · (length · rest direction).
std::vector<Eigen::Vector3d> JointPositions(const Skeleton& skeleton, const AnimationPose& pose);

}  // namespace keysketch::animate
