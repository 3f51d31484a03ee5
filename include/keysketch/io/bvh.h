// Reading BVH motion capture: the joint hierarchy, its channels and every frame, and the world position of each
// joint in a frame.
//
// Follows the BVH conventions seen in practice: any rotation order per joint (each CHANNELS line is honoured),
// 3- or 6-channel joints anywhere, End Sites, CRLF or LF line endings, numbers such as `.0083333`, and a tab after
// `Frame Time:`. Units and up axis are whatever the file uses; io/mocap_map.h converts to metres, Y up.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/result.h"

namespace keysketch::io {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;                                  // "End Site" joints are named "<parent>_end".
  int parent = -1;                                   // Index into BvhClip::joints; -1 for the root.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // From the parent joint, file units.
  std::vector<BvhChannel> channels;                  // In file order; empty for an End Site.
  int first_channel = 0;                             // Column of channels[0] in BvhClip::motion.
  bool end_site = false;
};

struct BvhClip {
  std::vector<BvhJoint> joints;  // Parents come before children (file order).
  double frame_time_s = 0;       // Seconds per frame.
  Eigen::MatrixXd motion;        // frames × channels, degrees and file units, as in the file.
  int frame_count() const { return static_cast<int>(motion.rows()); }
};

// How position channels of non-root joints are read.
enum class NonRootTranslation {
  kReplaceOffset,  // They are the joint's local translation and replace its OFFSET (the BVH standard).
  kIgnore,         // They are ignored and the OFFSET is used (files that store world positions there).
};

// Reads a BVH file. On failure the message names the file, the line and the reason,
// e.g. "run.bvh:12: expected '{' after JOINT LeftArm". One ROOT per file; every frame on its own line; at most
// 1000 joints (End Sites included) and 10 million motion values, so corrupt input cannot exhaust memory.
Result<BvhClip> ReadBvh(const std::string& path);
// Same, from text; `name` stands in for the file name in messages.
Result<BvhClip> ParseBvh(const std::string& text, const std::string& name);

// World positions (file units, file axes) of every joint in frame `frame` (0 ≤ frame < frame_count()).
// Returns joints.size() points in the order of clip.joints. parent_from_joint = Translate(t) · R, with R the product
// of the joint's rotation channels in CHANNELS order ("Zrotation Xrotation Yrotation" → Rz·Rx·Ry, degrees) and t its
// OFFSET, where each position channel replaces the matching OFFSET component (as Blender does; not added to it).
// The root always uses its position channels; other joints per `non_root`.
std::vector<Eigen::Vector3d> BvhWorldPositions(const BvhClip& clip, int frame,
                                               NonRootTranslation non_root = NonRootTranslation::kReplaceOffset);

// Writes a clip as BVH text (used for round trips and exports); ParseBvh(WriteBvh(c)) gives back c exactly (numbers
// are written as the shortest decimals that read back to the same doubles) when c's joints are in file order and
// End Sites are named "<parent>_end". The clip must have one root.
std::string WriteBvh(const BvhClip& clip);

}  // namespace keysketch::io
