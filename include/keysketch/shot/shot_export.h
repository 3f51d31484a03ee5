// A shot as an animation file, the one way it is written: File › Export animation… in the app, `keysketch-app
// --export` and `keysketch export PROJECT.keysketch` all export a project through these, so they write the same
// bytes. AnimationFileBytes is also how `keysketch export POSES.json` writes.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/gltf_export.h"
#include "keysketch/io/project_file.h"
#include "keysketch/retarget/character_pose.h"
#include "keysketch/shot/shot.h"

namespace keysketch {

struct ShotExportOptions {
  double fps = 0;                  // 0: the project's
  std::optional<int> first_frame;  // unset: the first posed keyframe's
  std::optional<int> last_frame;   // unset: the last posed keyframe's
  animate::RootPath root_path = animate::RootPath::kLinear;
};

struct ShotAnimation {
  animate::Animation animation;  // on the template's skeleton, scaled and stood on the ground, cut to the range
  std::vector<int> left_out;     // the keyframes (from 0) that have no pose and are not in it
};

// The shot's optimized poses at their keyframes' frames. `name` (the file to be written) begins the messages:
// no keyframe posed, a range outside the keys.
Result<ShotAnimation> AnimateShot(const Skeleton& skeleton, const io::Project& project, const ShotResult& result,
                                  const ShotExportOptions& options, const std::string& name);

// Whether `path` names an animation file: .bvh, .glb or .gltf, any case.
bool IsAnimationFile(const std::string& path);

// `animation` as the bytes of the file `path` names (.bvh, .glb or .gltf, any case): on the template's skeleton, or,
// given a character, retargeted onto it (in the formats it can give). A number that is not finite is refused, as is
// any other file name; messages name `path`.
Result<std::string> AnimationFileBytes(const animate::Animation& animation, const std::string& path,
                                       const retarget::CharacterPoser* character, const io::GltfOptions& gltf = {});

// The character at `path` mapped onto `skeleton`: by the bone map at `map_path`, or, when that is empty, by the
// bundled map its bone names fit or the shape of its tree (docs/retargeting.md).
Result<std::unique_ptr<retarget::CharacterPoser>> ReadCharacterPoser(const std::string& path,
                                                                     const std::string& map_path,
                                                                     const Skeleton& skeleton);

}  // namespace keysketch
