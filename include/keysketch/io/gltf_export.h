// glTF 2.0 export (written with tinygltf): the rig of io/export_rig.h as nodes (translation and rotation; the
// rest pose as the nodes' own TRS), a skin over them with the rest pose as bind pose (so importers build an
// armature), and one animation sampled at the keys' times (frame / fps) and, by GltfOptions, more frames:
// rotations LINEAR (slerp, as the glTF spec interpolates rotations), the root translation LINEAR or CUBICSPLINE
// (Animation::root_path, tangents from animate/inbetween.h RootVelocity), and translations of nodes whose offsets vary
// LINEAR (bone lengths in between). The animation's extras keep the fps and the key frame numbers.
#pragma once

#include <string>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/result.h"

namespace keysketch::io {

enum class GltfContainer {
  kBinary,  // .glb: JSON chunk and binary chunk
  kText,    // .gltf: JSON with the buffer embedded as a base64 data URI
};

// When the animation is sampled. glTF players that interpolate as the spec says (slerp; Hermite with the given
// tangents) show our in-betweens from the keys alone; importers that interpolate quaternion components linearly
// and rebuild their own curves through the values (Blender 3.4) drift from them where a joint turns far between
// samples. Extra samples are our own in-betweens, so they change nothing for a player that follows the spec.
enum class GltfSamples {
  kKeys,        // the keyframes only
  kAdaptive,    // the keyframes, plus whole frames between them so no joint turns more than max_turn_deg
  kEveryFrame,  // every whole frame from the first key to the last
};

struct GltfOptions {
  GltfSamples samples = GltfSamples::kAdaptive;
  double max_turn_deg = 10;  // kAdaptive
};

// The samples' frame numbers: every key frame, and per GltfOptions more in between (strictly increasing).
std::vector<double> GltfSampleFrames(const animate::Animation& animation, const GltfOptions& options);

// The file's bytes. Fails only when tinygltf cannot serialize the model.
Result<std::string> AnimationToGltf(const animate::Animation& animation, GltfContainer container,
                                    const GltfOptions& options = {});

}  // namespace keysketch::io
