// CharacterRig: a character's own skeleton as its file gives it — bone names, the tree, and each bone's rest
// transform relative to its parent. Read from BVH (retarget/bvh_character.h) or glTF (retarget/gltf_character.h);
// retarget/retarget.h drives it with a KeySketch animation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace keysketch::retarget {

struct RigBone {
  std::string name;
  int parent = -1;  // bone index, parents before children; -1 for a root
  int source = -1;  // the bone's index in its file: a BVH joint, a glTF node
  // Rest transform relative to the parent (the world for a root): parent_from_bone = T(translation)·R(rotation)·
  // scale. Scales are uniform (a rig with a stretched bone is refused when read).
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double scale = 1;
};

struct CharacterRig {
  std::vector<RigBone> bones;
  int bone_count() const { return static_cast<int>(bones.size()); }
  int FindBone(const std::string& name) const;    // -1 when absent
  std::vector<int> PathFromRoot(int bone) const;  // the bone's ancestors from its root, then the bone
  bool IsAbove(int ancestor, int bone) const;     // strictly above
  int CommonAncestor(int a, int b) const;         // the lowest bone at or above both; -1 in different trees
};

// A pose: every bone's translation and rotation relative to its parent (scales stay the rest pose's).
struct RigPose {
  std::vector<Eigen::Vector3d> translation;
  std::vector<Eigen::Quaterniond> rotation;
};
RigPose RestPose(const CharacterRig& rig);

// Every bone's world transform in a pose: origin, rotation and (uniform) scale.
struct RigWorld {
  std::vector<Eigen::Vector3d> origin;
  std::vector<Eigen::Quaterniond> rotation;
  std::vector<double> scale;
};
RigWorld WorldOf(const CharacterRig& rig, const RigPose& pose);

}  // namespace keysketch::retarget
