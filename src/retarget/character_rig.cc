#include "keysketch/retarget/character_rig.h"

#include <algorithm>

namespace keysketch::retarget {

int CharacterRig::FindBone(const std::string& name) const {
  for (int b = 0; b < bone_count(); ++b) {
    if (bones[b].name == name) return b;
  }
  return -1;
}

std::vector<int> CharacterRig::PathFromRoot(int bone) const {
  std::vector<int> path;
  for (int b = bone; b >= 0; b = bones[b].parent) path.push_back(b);
  std::reverse(path.begin(), path.end());
  return path;
}

bool CharacterRig::IsAbove(int ancestor, int bone) const {
  for (int b = bones[bone].parent; b >= 0; b = bones[b].parent) {
    if (b == ancestor) return true;
  }
  return false;
}

int CharacterRig::CommonAncestor(int a, int b) const {
  const std::vector<int> to_a = PathFromRoot(a), to_b = PathFromRoot(b);
  int common = -1;
  for (size_t i = 0; i < to_a.size() && i < to_b.size() && to_a[i] == to_b[i]; ++i) common = to_a[i];
  return common;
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
