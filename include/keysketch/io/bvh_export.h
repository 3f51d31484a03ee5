// BVH export: an animation sampled at every frame from its first key to its last, Y up, the rig of
// io/export_rig.h as the joint hierarchy, rotations as Z X Y Euler angles ("CHANNELS 3 Zrotation Xrotation
// Yrotation", R = Rz·Rx·Ry, degrees) chosen frame to frame without jumps of 360°.
#pragma once

#include <string>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/io/bvh.h"

namespace keysketch::io {

// The clip: joints in file order, Frame Time 1/fps, frame i = frame number key_frames.front() + i. The root has 6
// channels; a joint whose offset varies (io/export_rig.h OffsetVaries) also gets Xposition Yposition Zposition;
// a leaf whose bone's length varies becomes a JOINT with position channels and a short End Site (a tenth of the
// bone along its rest direction) instead of an End Site.
BvhClip AnimationToBvhClip(const animate::Animation& animation);
// WriteBvh(AnimationToBvhClip(animation)).
std::string AnimationToBvh(const animate::Animation& animation);

// Per template joint, the name the project's BVH reader (io/bvh.h) gives the BVH joint at that joint: a node's
// name, or "<bone>_end" for an End Site.
std::vector<std::string> BvhJointNames(const animate::Animation& animation);

}  // namespace keysketch::io
