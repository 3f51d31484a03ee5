// A character standing in one pose of the template, for a view to draw: its bones and skinned mesh laid over the
// template's joints (the rig's root on the template's, the rig's size and axes brought to the drawing's), so a view
// framed on the stick figure frames the character too. The pose is retargeted exactly as an export is
// (retarget/retarget.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/retarget/bone_map.h"
#include "keysketch/retarget/character.h"

namespace keysketch::retarget {

struct PosedCharacter {
  // Each rig bone at or below the mapped root, as a line from its parent's origin to its own (the root's from
  // itself); `side` is −1 left, +1 right, 0 centre, from the mapped joint the bone shows or the one above it.
  struct Bone {
    int rig_bone = -1;
    Eigen::Vector3d from, to;
    int side = 0;
  };
  std::vector<Bone> bones;
  std::vector<Eigen::Vector3d> vertices;  // the skinned mesh, posed; empty when the character has none
  // Into vertices: the character's own, shared, so a view may keep a posed character after its poser is gone.
  std::shared_ptr<const std::vector<std::array<int, 3>>> triangles;
};

class CharacterPoser {
 public:
  // Fails, saying why, when the template has no rest pose (nothing can be retargeted from it).
  static Result<CharacterPoser> Create(Character character, BoneMap map, const Skeleton& skeleton);

  // The character in the pose of `joints` (the template's joints, any units: the drawing's or an export's).
  Result<PosedCharacter> Pose(const std::vector<Eigen::Vector3d>& joints) const;

  const Character& character() const { return character_; }
  const BoneMap& map() const { return map_; }
  const Skeleton& skeleton() const { return skeleton_; }

 private:
  CharacterPoser(Character character, BoneMap map, Skeleton skeleton);

  Character character_;
  BoneMap map_;
  Skeleton skeleton_;
  Eigen::Quaterniond axes_;  // the animation's world into the rig's
  std::vector<int> shown_;   // the rig bones drawn: at or below the mapped root
  std::vector<int> side_;    // per rig bone
  std::shared_ptr<const std::vector<std::array<int, 3>>> triangles_;  // the mesh's, given to every pose
};

}  // namespace keysketch::retarget
