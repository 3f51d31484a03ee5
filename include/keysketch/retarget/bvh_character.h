// A BVH skeleton as a character rig, and a retargeted animation written back on it: the file's hierarchy, offsets,
// names and channel orders kept, its rest pose (all channels zero) the rig's rest pose.
#pragma once

#include "keysketch/core/result.h"
#include "keysketch/io/bvh.h"
#include "keysketch/retarget/character_rig.h"
#include "keysketch/retarget/retarget.h"

namespace keysketch::retarget {

// Every joint of the clip (End Sites too) as a bone; rest translations are the OFFSETs, rest rotations identity.
CharacterRig RigFromBvh(const io::BvhClip& clip);

// The rig's axes for Retarget: its up from the first frame of the file (a capture stands in its frames, though its
// zero pose may lie along an axis, as Bandai Namco's does), or from its rest pose when the file has no frames.
Eigen::Quaterniond BvhRigAxes(const io::BvhClip& clip, const Skeleton& skeleton, const BoneMap& map);

// The rig's clip with `animation` as its motion: every frame's rotations as Euler angles in each joint's own
// channel order (kept continuous from frame to frame), the root's position channels its place, and other position
// channels their offsets. Fails when a bone the animation turns has fewer than three rotation channels, or the
// root moves but has no position channels. `rig_name` names the file in messages.
Result<io::BvhClip> RetargetedBvh(const io::BvhClip& rig_clip, const RigAnimation& animation,
                                  const std::string& rig_name);

}  // namespace keysketch::retarget
