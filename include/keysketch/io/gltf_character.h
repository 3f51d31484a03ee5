// A character in a glTF file (.glb or .gltf): its skeleton read as plain nodes, and the same file written back with
// an animation added — meshes, skins, materials, textures and any animations it had come through untouched
// (docs/retargeting.md). tinygltf stays inside gltf_character.cc.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/io/gltf_export.h"

namespace keysketch::io {

struct GltfSkeletonNode {
  std::string name;
  int parent = -1;  // index into the returned nodes, parents first; -1 at a scene root
  int node = -1;    // the glTF node
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double scale = 1;
};

// The triangles the skin deforms, for a view to draw (never written back: the file's own meshes are). A vertex
// follows up to four skeleton nodes: posed = Σ weight · world(node) · inverse_bind(node) · position.
struct GltfSkinnedMesh {
  std::vector<Eigen::Vector3f> positions;     // the bind pose, the mesh's space
  std::vector<std::array<int, 3>> triangles;  // into positions
  std::vector<std::array<int, 4>> joints;     // per vertex: indices into the skeleton's nodes
  std::vector<Eigen::Vector4f> weights;       // per vertex, summing to 1
  std::vector<Eigen::Matrix4d> inverse_bind;  // per skeleton node (identity for the nodes the skin does not name)
};

// The joints of the file's largest skin and every node above them, parents first, each with its rest transform
// (a node's matrix is split into translation, rotation and scale). Fails, naming the file and the reason, on a
// file larger than kMaxGltfFileBytes, one tinygltf cannot read, one with no skin ("no skeleton"), or a skeleton
// node scaled unevenly along its axes. `mesh`, when given, receives the triangles that skin deforms: those of
// every primitive it can read (triangles with positions, JOINTS_0 and WEIGHTS_0, in bounds), up to
// kMaxGltfPreviewTriangles; it is left empty when there are none, which is not an error.
Result<std::vector<GltfSkeletonNode>> ReadGltfSkeleton(const std::string& path, GltfSkinnedMesh* mesh = nullptr);
// Same, from the bytes of a file (`name` stands in for it in messages); a file naming other files is refused.
Result<std::vector<GltfSkeletonNode>> ParseGltfSkeleton(const std::string& bytes, const std::string& name,
                                                        GltfSkinnedMesh* mesh = nullptr);

// One node's animation: a value per frame, frame i at time i / fps; an empty vector leaves that property alone.
struct NodeTrack {
  int node = -1;
  std::vector<Eigen::Quaterniond> rotation;
  std::vector<Eigen::Vector3d> translation;
};

// The file at `path` with one more animation, named `name`, made of `tracks` (LINEAR). Every buffer is merged
// into one and every image embedded, so the result stands alone wherever it is written; a node given as a matrix
// that a track animates is rewritten as translation, rotation and scale, as glTF requires.
Result<std::string> GltfWithAnimation(const std::string& path, const std::vector<NodeTrack>& tracks, double fps,
                                      const std::string& name, GltfContainer container);

}  // namespace keysketch::io
