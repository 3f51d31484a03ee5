#include "keysketch/io/export_rig.h"

#include <algorithm>
#include <cmath>

namespace keysketch::io {

ExportRig MakeExportRig(const Skeleton& s) {
  ExportRig rig;
  rig.joint_node.assign(s.joint_count(), -1);
  std::vector<int> bone_node(s.bone_count(), -1);
  RigNode root;
  root.name = s.joint_names[s.root_joint];
  root.joint = s.root_joint;
  rig.nodes.push_back(root);
  rig.joint_node[s.root_joint] = 0;
  // Bones are parents-first, so each bone's parent node exists when it is added.
  for (int b = 0; b < s.bone_count(); ++b) {
    const Bone& bone = s.bones[b];
    RigNode node;
    node.name = bone.name;
    node.parent = bone.parent_bone < 0 ? 0 : bone_node[bone.parent_bone];
    node.bone = b;
    node.joint = bone.parent_joint;
    node.offset_bone = bone.parent_bone;
    bone_node[b] = static_cast<int>(rig.nodes.size());
    if (rig.joint_node[bone.parent_joint] < 0) rig.joint_node[bone.parent_joint] = bone_node[b];
    rig.nodes.push_back(node);
  }
  for (int b = 0; b < s.bone_count(); ++b) {
    const Bone& bone = s.bones[b];
    if (rig.joint_node[bone.child_joint] >= 0) continue;  // not a leaf
    RigNode node;
    node.name = s.joint_names[bone.child_joint];
    if (s.FindBone(node.name) >= 0 || node.name == root.name) node.name += "_end";
    node.parent = bone_node[b];
    node.joint = bone.child_joint;
    node.offset_bone = b;
    node.end = true;
    rig.joint_node[bone.child_joint] = static_cast<int>(rig.nodes.size());
    rig.nodes.push_back(node);
  }
  return rig;
}

RigPose PoseRig(const ExportRig& rig, const Skeleton& s, const animate::AnimationPose& pose) {
  RigPose out;
  for (const RigNode& node : rig.nodes) {
    if (node.parent < 0) {
      out.translation.push_back(pose.root_position);
      out.rotation.push_back(pose.root_rotation);
      continue;
    }
    out.translation.push_back(node.offset_bone < 0 ? Eigen::Vector3d::Zero()
                                                   : Eigen::Vector3d(pose.bone_length[node.offset_bone] *
                                                                     s.rest_pose.direction[node.offset_bone]));
    out.rotation.push_back(node.bone < 0 ? Eigen::Quaterniond::Identity() : pose.bone_rotation[node.bone]);
  }
  return out;
}

bool OffsetVaries(const ExportRig& rig, const animate::Animation& a, int n) {
  const int b = rig.nodes[n].offset_bone;
  if (b < 0) return false;
  const double tolerance = 1e-9 * std::max(1.0, a.FigureHeight());
  return std::any_of(a.keys.begin(), a.keys.end(), [&](const animate::AnimationPose& key) {
    return std::abs(key.bone_length[b] - a.rest_lengths[b]) > tolerance;
  });
}

}  // namespace keysketch::io
