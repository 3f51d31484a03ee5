// In-betweens: the pose of an animation at any frame — local rotations slerped between the keys on either side,
// bone lengths linear, the root on a line or a cubic Hermite spline through the keys (Animation::root_path).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "keysketch/animate/animation.h"

namespace keysketch::animate {

// The pose at `frame` (a frame number, fractional allowed). Before the first key and after the last the pose
// holds still; at a key frame it is that key exactly.
AnimationPose SampleAnimation(const Animation& animation, double frame);

// The animation from frame `first` to `last` (within its keys' frames, first ≤ last): the in-betweens at the two
// ends become keys there and the keys inside stay, so each frame of the range has the pose the whole animation has
// there. Exact for the rotations (slerp along the same arc), the bone lengths and a linear root path; a spline root
// path gets new tangents at the cut.
Animation CutAnimation(const Animation& animation, int first, int last);

// The root's velocity (units per frame) at `frame`: the spline's derivative, or the line's slope (at a key, the
// slope of the segment that starts there); zero outside the keys.
Eigen::Vector3d RootVelocity(const Animation& animation, double frame);

// The spline's tangent at each key (root units per frame): central differences (p[k+1] − p[k−1]) /
// (f[k+1] − f[k−1]) inside, one-sided at the ends, zero for a single key. glTF CUBICSPLINE uses these × fps.
std::vector<Eigen::Vector3d> RootTangents(const Animation& animation);

}  // namespace keysketch::animate
