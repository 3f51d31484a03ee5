// A bone map from the tree's shape, for a rig whose bone names no map knows: the five ends of the body (head, two
// hands, two feet) found as the clusters of leaf bones, the hips where the legs' paths meet, the chest where the
// arms' meet, and the joints along each limb by height (legs) or by the template's proportions (arms). Sides by
// position: a glTF character faces +Z, so its left is at +X (docs/retargeting.md).
#pragma once

#include <string>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/retarget/bone_map.h"
#include "keysketch/retarget/character_rig.h"

namespace keysketch::retarget {

// For templates whose joints are among `human`'s (human, stick), on a rig standing in its rest pose with Y up and
// facing +Z. Fails, saying what it could not find, when the tree is not a body's.
Result<BoneMap> MapBonesByShape(const CharacterRig& rig, const Skeleton& skeleton, const std::string& rig_name);

}  // namespace keysketch::retarget
