// A bone map from the tree's shape, for a rig whose bone names no map knows: the five ends of the body (head, two
// hands, two feet) found as the clusters of leaf bones, the hips where the legs' paths meet, the chest where the
// arms' meet, and the joints along each limb by height (legs) or by the template's proportions (arms). The body
// may stand up along any axis and face any way: it is read standing along each axis, the one whose head is
// highest above its ankles kept, and turned to face the way its toes point; sides then by position
// (docs/retargeting.md).
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/retarget/bone_map.h"
#include "keysketch/retarget/character_rig.h"

namespace keysketch::retarget {

// What the format says of the way a body stands.
enum class Facing {
  kPlusZ,     // glTF: Y up by the format, facing +Z by convention
  kFromFeet,  // BVH: any axis up, and refused when the toes do not tell
};

// For templates whose joints are among `human`'s (human, stick), read from `pose`: the rig's bone origins where it
// stands (a BVH capture's first frame: its zero pose need not be a body's shape), or its rest pose when empty.
// Fails, saying what it could not find, when the tree is not a body's.
Result<BoneMap> MapBonesByShape(const CharacterRig& rig, const Skeleton& skeleton, const std::string& rig_name,
                                Facing facing = Facing::kPlusZ, const std::vector<Eigen::Vector3d>& pose = {});

}  // namespace keysketch::retarget
