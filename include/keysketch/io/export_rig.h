// ExportRig: the node tree both BVH and glTF files carry — one node at the root joint (turned by the root frame),
// one node per bone at the bone's parent joint (turned by the bone's rotation), and one end node at each leaf
// joint. A node's offset from its parent node is its parent bone's length along that bone's rest direction, so
// every joint of the template sits at a node's origin.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

struct RigNode {
  std::string name;      // root: the root joint's name; bone nodes: the bone's; end nodes: the leaf joint's
                         // (with "_end" appended if a bone has that name)
  int parent = -1;       // node index; -1 for the root node
  int bone = -1;         // the bone this node turns; -1 for the root and end nodes
  int joint = -1;        // the template joint at the node's origin
  int offset_bone = -1;  // offset = length(offset_bone) · rest direction(offset_bone); -1: no offset
  bool end = false;      // an end node (a leaf joint)
};

struct ExportRig {
  std::vector<RigNode> nodes;   // parents before children
  std::vector<int> joint_node;  // template joint → the first node at it
};

ExportRig MakeExportRig(const Skeleton& skeleton);

// Every node's transform relative to its parent node in a pose: N translations and N rotations.
struct RigPose {
  std::vector<Eigen::Vector3d> translation;
  std::vector<Eigen::Quaterniond> rotation;
};
RigPose PoseRig(const ExportRig& rig, const Skeleton& skeleton, const animate::AnimationPose& pose);

// True when node `n`'s offset changes over the animation (its offset bone's length differs from rest_lengths in
// some key by more than 1e-9 of the figure's height): the files then animate its translation.
bool OffsetVaries(const ExportRig& rig, const animate::Animation& animation, int n);

}  // namespace keysketch::io
