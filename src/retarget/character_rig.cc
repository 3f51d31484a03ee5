#include "keysketch/retarget/character_rig.h"

namespace keysketch::retarget {

int CharacterRig::FindBone(const std::string& name) const {
  for (int b = 0; b < bone_count(); ++b) {
    if (bones[b].name == name) return b;
  }
  return -1;
}

RigPose RestPose(const CharacterRig& rig) {
  RigPose pose;
  for (const RigBone& bone : rig.bones) {
    pose.translation.push_back(bone.translation);
    pose.rotation.push_back(bone.rotation);
  }
  return pose;
}

RigWorld WorldOf(const CharacterRig& rig, const RigPose& pose) {
  const int n = rig.bone_count();
  RigWorld world{std::vector<Eigen::Vector3d>(n), std::vector<Eigen::Quaterniond>(n), std::vector<double>(n)};
  for (int b = 0; b < n; ++b) {
    const int p = rig.bones[b].parent;
    if (p < 0) {
      world.origin[b] = pose.translation[b];
      world.rotation[b] = pose.rotation[b];
      world.scale[b] = rig.bones[b].scale;
    } else {
      world.origin[b] = world.origin[p] + world.scale[p] * (world.rotation[p] * pose.translation[b]);
      world.rotation[b] = world.rotation[p] * pose.rotation[b];
      world.scale[b] = world.scale[p] * rig.bones[b].scale;
    }
  }
  return world;
}

}  // namespace keysketch::retarget
