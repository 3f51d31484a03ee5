// BoneMap: which of a character rig's bones stands at each template joint — from the bone names of a known
// naming family (data/rig_maps: Mixamo, Character Creator, Rigify, Unreal, CMU, Bandai) or from a map file the
// user gives (the joint-map format of docs/mocap-maps.md, docs/retargeting.md).
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/retarget/character_rig.h"

namespace keysketch::retarget {

struct BoneMap {
  std::string name;                // the map's name, e.g. "mixamo"
  std::vector<int> bone_of_joint;  // template joint → rig bone
};

// A bone's name without a namespace prefix ("mixamorig:Hips", "mixamorig1:Hips" → "Hips"), as maps name bones.
std::string PlainBoneName(const std::string& name);

// Applies one map to a rig: every template joint must be in the map and the map's bone in the rig (by plain name),
// and the bone at the template's root must lie above every other mapped bone. `rig_name` names the rig in messages.
// A map written for `human` serves any template whose joints it names.
Result<BoneMap> ApplyBoneMap(const CharacterRig& rig, const Skeleton& skeleton, const io::MocapMap& map,
                             const std::string& rig_name);

// The checks ApplyBoneMap makes of the bones a map picks: the bone at the template's root above every other
// mapped bone, no child joint's bone above its parent joint's.
Status CheckBoneMap(const CharacterRig& rig, const Skeleton& skeleton, const BoneMap& map, const std::string& rig_name);

// The map among `maps` that fits the rig (ApplyBoneMap succeeds); if several fit, the one naming the most bones; a
// tie is an error naming both. When none fits, the message names the nearest map and the bones the rig lacks.
Result<BoneMap> ChooseBoneMap(const CharacterRig& rig, const Skeleton& skeleton, const std::vector<io::MocapMap>& maps,
                              const std::string& rig_name);

// One line per template joint: "l_elbow  ← mixamorig:LeftForeArm", after a first line naming the map.
std::string DescribeBoneMap(const BoneMap& map, const CharacterRig& rig, const Skeleton& skeleton);

}  // namespace keysketch::retarget
