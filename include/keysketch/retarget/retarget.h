// Retargeting: a KeySketch animation (on its template skeleton) drives a character's own rig. Each template bone's
// direction, frame by frame, is given to the rig bones that show it; the rig keeps its hierarchy, rest pose, rolls
// and names, and bones the template does not know (fingers, face, twist bones past a mapped joint) keep their rest
// pose. docs/retargeting.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/result.h"
#include "keysketch/retarget/bone_map.h"
#include "keysketch/retarget/character_rig.h"

namespace keysketch::retarget {

// One template bone as the rig shows it: the rig bones that turn to point it (`chain`, top down) and the rig bone
// at its child joint (`end`). The chain is the rig's path to `end` from the bone at the template bone's parent
// joint — or from where the two paths part, when the rig hangs the bone elsewhere (Mixamo's clavicles hang from
// the chest, the template's from the neck) — less the bones an earlier template bone turns. Extra bones in a chain
// (spine segments) share its turn. A chain is empty when every bone on the way is taken (the template's pelvis
// bones, which turn with the root).
struct DrivenBone {
  int template_bone = -1;
  std::vector<int> chain;
  int end = -1;
};
std::vector<DrivenBone> DrivenBones(const CharacterRig& rig, const Skeleton& skeleton, const BoneMap& map);

struct RigAnimation {
  double fps = 24;
  std::vector<RigPose> frames;  // every frame from 0 to the animation's last key frame
  std::vector<bool> moves;      // per rig bone: some frame turns or moves it away from its rest pose
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // rig_axes: a direction d is the rig's rotation · d
  double scale = 1;  // the rig's size against the template's: its mapped bones' summed rest lengths over the template's
};

// Drives `rig` with `animation` through `map`, one pose per frame. `rig_axes` turns the animation's world (Y up)
// into the rig's (identity for glTF, which is Y up; +90° about X for a Z-up BVH); the animation keeps its facing.
// Per frame: the rig's bone at the template's root moves with the root (scaled to the rig's size, from its rest
// place) and turns so that its rigid bones (the template's pelvis bones, fitted by least squares) or else the body
// frame point as the template's; then, parents first, each template bone's chain turns by the least rotation that
// points the chain's first bone → `end` along the template bone (shared evenly over the chain's bones, the first
// taking the rest), so twist about a bone stays as in the rest pose and the rig's rest pose (T, A, any facing or
// rolls) does not matter. Fails, saying why, on a rig whose mapped bones coincide or cannot show the body's frame.
Result<RigAnimation> Retarget(const animate::Animation& animation, const CharacterRig& rig, const BoneMap& map,
                              const Eigen::Quaterniond& rig_axes = Eigen::Quaterniond::Identity());

// The turn from Y up to the coordinate axis nearest `up` (a rig's up, seen in a standing pose).
Eigen::Quaterniond TurnToUpAxis(const Eigen::Vector3d& up);

}  // namespace keysketch::retarget
