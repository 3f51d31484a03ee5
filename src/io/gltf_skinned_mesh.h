// The skinned mesh of a character read from glTF (gltf_character.cc); tinygltf stays private to io's .cc files and
// headers.
#pragma once

#include <tiny_gltf.h>

#include <vector>

#include "keysketch/io/gltf_character.h"

namespace keysketch::io {

// The triangles of every mesh the largest skin deforms, with joints as indices into `nodes`; none when a part does
// not read or is out of range.
GltfSkinnedMesh SkinnedMeshOf(const tinygltf::Model& model, const std::vector<GltfSkeletonNode>& nodes);

}  // namespace keysketch::io
