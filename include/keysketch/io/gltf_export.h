// glTF 2.0 export (written with tinygltf): the rig of io/export_rig.h as nodes (translation and rotation; the
// rest pose as the nodes' own TRS), a skin over them with the rest pose as bind pose (so importers build an
// armature), and one animation whose key times are the keys' frame / fps: rotations LINEAR (slerp, as the glTF
// spec interpolates rotations), the root translation LINEAR or CUBICSPLINE (Animation::root_path, tangents from
// io/inbetween.h RootTangents), and translations of nodes whose offsets vary LINEAR (bone lengths in between).
#pragma once

#include <string>

#include "keysketch/core/result.h"
#include "keysketch/io/animation.h"

namespace keysketch::io {

enum class GltfContainer {
  kBinary,  // .glb: JSON chunk and binary chunk
  kText,    // .gltf: JSON with the buffer embedded as a base64 data URI
};

// The file's bytes. Fails only when tinygltf cannot serialize the model.
Result<std::string> AnimationToGltf(const Animation& animation, GltfContainer container);

}  // namespace keysketch::io
