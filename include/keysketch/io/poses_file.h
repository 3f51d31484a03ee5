// Poses files (docs/poses.md): the reconstructed keyframes — per keyframe the labels, the scale, the chosen
// pose's 3D joints and bone directions, how many poses were valid, and the single-bone flips; and what the
// optimization of the chosen poses did.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/poses.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// The poses file's text. Each keyframe's "joints" are the optimized ones when the solve converged (the chosen
// pose's then under "joints_unoptimized"). A number that overflowed on the way is refused, naming `name` and the
// place, rather than written as null.
Result<std::string> PosesToJson(const Skeleton& skeleton, const Poses& poses, const std::string& name);
// One keyframe as the poses file has it, for printing alone. A keyframe whose parts are not sized to `skeleton`
// (a sign per bone, a joint per joint) is a programmer error (KS_CHECK).
Result<std::string> PosedKeyframeToJson(const Skeleton& skeleton, const PosedKeyframe& keyframe,
                                        const std::string& name);

// Every keyframe's joints as a poses file stores them (rounded to a millionth, the optimized ones when the solve
// converged): the joints `keysketch export` reads back from the file.
std::vector<std::vector<Eigen::Vector3d>> PosesFileJoints(const Poses& poses);

}  // namespace keysketch::io
