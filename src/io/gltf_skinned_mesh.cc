// Reading a character's skinned mesh from its glTF model (gltf_skinned_mesh.h): every accessor checked before it
// is read, every primitive taken whole or not at all.
#include "gltf_skinned_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "keysketch/core/limits.h"

namespace keysketch::io {
namespace {

// An accessor's elements as doubles, `width` components each (a normalized integer read as [0, 1]); false when
// it is sparse, of another shape, or reaches past its buffer: the reader takes nothing it has not checked.
bool ReadAccessor(const tinygltf::Model& model, int index, int width, std::vector<double>* out) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) return false;
  const tinygltf::Accessor& a = model.accessors[index];
  if (a.sparse.isSparse || a.bufferView < 0 || a.bufferView >= static_cast<int>(model.bufferViews.size())) return false;
  const int components = tinygltf::GetNumComponentsInType(a.type);
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (components != width || size <= 0) return false;
  const tinygltf::BufferView& view = model.bufferViews[a.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) return false;
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  const size_t element = static_cast<size_t>(components) * size;
  const size_t stride = view.byteStride ? view.byteStride : element;
  const size_t start = view.byteOffset + a.byteOffset;
  // Each subtraction below is of a smaller number, checked just before it.
  if (a.count == 0 || a.count > 3 * static_cast<size_t>(kMaxGltfPreviewTriangles) || stride < element ||
      view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset ||
      a.byteOffset > view.byteLength || element > view.byteLength - a.byteOffset ||
      (a.count - 1) > (view.byteLength - a.byteOffset - element) / stride) {
    return false;
  }
  out->resize(a.count * components);
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* at = data.data() + start + i * stride;
    for (int c = 0; c < components; ++c) {
      const unsigned char* v = at + c * size;
      double x;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, v, 4);
          x = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = *v / (a.normalized ? 255.0 : 1.0); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t u;
          std::memcpy(&u, v, 2);
          x = u / (a.normalized ? 65535.0 : 1.0);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          std::uint32_t u;
          std::memcpy(&u, v, 4);
          x = u;
          break;
        }
        default: return false;
      }
      if (!std::isfinite(x)) return false;
      (*out)[i * components + c] = x;
    }
  }
  return true;
}

// Appends one primitive of a skinned mesh when every part of it reads and is in range; else leaves `mesh` alone.
void AddPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                  const std::vector<int>& node_of_joint, GltfSkinnedMesh* mesh) {
  if (primitive.mode != -1 && primitive.mode != TINYGLTF_MODE_TRIANGLES) return;
  auto attribute = [&](const char* name) {
    auto it = primitive.attributes.find(name);
    return it == primitive.attributes.end() ? -1 : it->second;
  };
  std::vector<double> positions, joints, weights, indices;
  if (!ReadAccessor(model, attribute("POSITION"), 3, &positions) ||
      !ReadAccessor(model, attribute("JOINTS_0"), 4, &joints) ||
      !ReadAccessor(model, attribute("WEIGHTS_0"), 4, &weights)) {
    return;
  }
  const size_t count = positions.size() / 3;
  if (joints.size() != 4 * count || weights.size() != 4 * count) return;
  if (primitive.indices >= 0) {
    if (!ReadAccessor(model, primitive.indices, 1, &indices)) return;
  } else {
    for (size_t i = 0; i < count; ++i) indices.push_back(static_cast<double>(i));
  }
  const size_t first = mesh->positions.size();
  GltfSkinnedMesh added;
  for (size_t v = 0; v < count; ++v) {
    std::array<int, 4> j{};
    Eigen::Vector4f w;
    for (int c = 0; c < 4; ++c) {
      const double joint = joints[4 * v + c];
      if (joint < 0 || joint >= static_cast<double>(node_of_joint.size()) ||
          node_of_joint[static_cast<size_t>(joint)] < 0)
        return;
      j[c] = node_of_joint[static_cast<size_t>(joint)];
      w[c] = static_cast<float>(std::max(0.0, weights[4 * v + c]));
    }
    if (!(w.sum() > 0) || !std::isfinite(w.sum())) return;
    added.positions.push_back(Eigen::Vector3d(&positions[3 * v]).cast<float>());
    added.joints.push_back(j);
    added.weights.push_back(w / w.sum());
  }
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    std::array<int, 3> triangle;
    for (int c = 0; c < 3; ++c) {
      if (indices[t + c] >= static_cast<double>(count)) return;
      triangle[c] = static_cast<int>(first + static_cast<size_t>(indices[t + c]));
    }
    added.triangles.push_back(triangle);
  }
  if (mesh->triangles.size() + added.triangles.size() > static_cast<size_t>(kMaxGltfPreviewTriangles)) return;
  mesh->positions.insert(mesh->positions.end(), added.positions.begin(), added.positions.end());
  mesh->joints.insert(mesh->joints.end(), added.joints.begin(), added.joints.end());
  mesh->weights.insert(mesh->weights.end(), added.weights.begin(), added.weights.end());
  mesh->triangles.insert(mesh->triangles.end(), added.triangles.begin(), added.triangles.end());
}

}  // namespace

GltfSkinnedMesh SkinnedMeshOf(const tinygltf::Model& model, const std::vector<GltfSkeletonNode>& nodes) {
  GltfSkinnedMesh mesh;
  int skin = -1;
  for (int s = 0; s < static_cast<int>(model.skins.size()); ++s) {
    if (skin < 0 || model.skins[s].joints.size() > model.skins[skin].joints.size()) skin = s;
  }
  std::vector<int> index_of(model.nodes.size(), -1);
  for (size_t i = 0; i < nodes.size(); ++i) index_of[nodes[i].node] = static_cast<int>(i);
  const tinygltf::Skin& s = model.skins[skin];
  std::vector<int> node_of_joint;
  for (int joint : s.joints) node_of_joint.push_back(index_of[joint]);
  mesh.inverse_bind.assign(nodes.size(), Eigen::Matrix4d::Identity());
  std::vector<double> matrices;
  if (s.inverseBindMatrices >= 0) {
    if (!ReadAccessor(model, s.inverseBindMatrices, 16, &matrices) || matrices.size() < 16 * s.joints.size()) return {};
    for (size_t j = 0; j < s.joints.size(); ++j) {
      mesh.inverse_bind[node_of_joint[j]] = Eigen::Map<const Eigen::Matrix4d>(&matrices[16 * j]);  // column-major
    }
  }
  for (const tinygltf::Node& node : model.nodes) {
    if (node.skin != skin || node.mesh < 0 || node.mesh >= static_cast<int>(model.meshes.size())) continue;
    for (const tinygltf::Primitive& primitive : model.meshes[node.mesh].primitives) {
      AddPrimitive(model, primitive, node_of_joint, &mesh);
    }
  }
  if (mesh.triangles.empty()) return {};
  return mesh;
}

}  // namespace keysketch::io
