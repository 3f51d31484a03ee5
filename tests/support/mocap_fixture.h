// The shared motion capture (../shared/data/mocap) mapped onto a template, for tests that need real human poses.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"

namespace keysketch::testing {

struct MocapClipPoses {
  std::string name;                                  // path relative to the mocap folder
  std::vector<std::vector<Eigen::Vector3d>> frames;  // sampled frames: template joints, metres, Y up
  std::vector<double> bone_lengths;                  // per template bone: median length over the sampled frames
};

// Every clip under the shared mocap folder, `samples` frames each (evenly spaced). Empty, with *why set, when the
// folder is absent; a clip that fails to read or map aborts the test run with its message.
std::vector<MocapClipPoses> LoadSharedMocap(const Skeleton& skeleton, int samples, std::string* why);

}  // namespace keysketch::testing
