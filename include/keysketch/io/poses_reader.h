// Reading a poses file (docs/poses.md) back: the template it was made with and each keyframe's 3D joints — what
// `keysketch export` turns into an animation.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// The poses file's "template" name (to load the skeleton with), or an error naming the file and the place.
Result<std::string> ReadPosesTemplateName(const std::string& path);

// Every keyframe's "joints" (K keyframes × J points in `skeleton`'s joint order, template units, X right, Y up,
// Z towards the viewer). Fails on a malformed file, a missing or unknown joint, or a non-finite coordinate.
Result<std::vector<std::vector<Eigen::Vector3d>>> ReadPosesJoints(const std::string& path, const Skeleton& skeleton);
// Same, from a poses file's text; `name` stands in for the file name in messages.
Result<std::vector<std::vector<Eigen::Vector3d>>> ParsePosesJoints(const std::string& text, const std::string& name,
                                                                   const Skeleton& skeleton);

}  // namespace keysketch::io
