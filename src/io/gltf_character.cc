#include "keysketch/io/gltf_character.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "gltf_buffer.h"
#include "keysketch/io/limits.h"
#include "keysketch/io/message_text.h"
#include "keysketch/io/read_file.h"

namespace keysketch::io {
namespace {

Result<std::vector<GltfSkeletonNode>> SkeletonOf(const tinygltf::Model& model, const std::string& path);

// Images are carried, never decoded: the loader keeps each one's bytes (a PNG stays the same PNG).
bool KeepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                    int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// Parses a glTF or GLB file's bytes. `folder` is where its external buffers and images are looked up; nullptr:
// nowhere (a file that names one is refused), for bytes that did not come from a file.
Result<tinygltf::Model> Parse(const std::string& bytes, const std::string& name, const std::string* folder) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(KeepImageBytes, nullptr);
  // The files a .gltf names (buffers, images) are read within what is left of the file's own bound, and never a
  // FIFO or device that would block: the whole character stays within kMaxGltfFileBytes (docs/limits.md).
  std::int64_t left = kMaxGltfFileBytes - static_cast<std::int64_t>(bytes.size());
  if (folder != nullptr) {
    tinygltf::FsCallbacks bounded = {
        // By stat: tinygltf's own opens the file, which blocks on a FIFO.
        [](const std::string& path, void*) {
          std::error_code error;
          return std::filesystem::exists(path, error);
        },
        &tinygltf::ExpandFilePath,
        [](std::vector<unsigned char>* out, std::string* error, const std::string& path, void* user) {
          auto* left = static_cast<std::int64_t*>(user);
          Result<std::string> read = ReadFileBounded(path, std::max<std::int64_t>(*left, 0));
          if (!read) {
            *error = read.error();
            return false;
          }
          *left -= static_cast<std::int64_t>(read->size());
          out->assign(read->begin(), read->end());
          return true;
        },
        [](std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }, &left};
    loader.SetFsCallbacks(bounded);
  } else {
    tinygltf::FsCallbacks no_files = {
        [](const std::string&, void*) { return false; }, [](const std::string& path, void*) { return path; },
        [](std::vector<unsigned char>*, std::string* error, const std::string&, void*) {
          *error = "names another file";
          return false;
        },
        [](std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }, nullptr};
    loader.SetFsCallbacks(no_files);
  }
  tinygltf::Model model;
  std::string error, warning;
  const bool binary = bytes.rfind("glTF", 0) == 0;
  const std::string base = folder == nullptr ? "" : *folder;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &error, &warning,
                                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned int>(bytes.size()), base)
                         : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(),
                                                      static_cast<unsigned int>(bytes.size()), base);
  if (!ok) {
    std::string first_line = error.substr(0, error.find('\n'));
    // "File read error : <path> : <our reason, which names the path>": the reason alone.
    if (const std::string prefix = "File read error : "; first_line.rfind(prefix, 0) == 0) {
      const size_t reason = first_line.find(" : ", prefix.size());
      if (reason != std::string::npos) return Error{name + ": " + first_line.substr(reason + 3)};
    }
    return Error{name + ": not a glTF file that can be read (" + ForMessage(first_line, 120) + ")"};
  }
  return model;
}

Result<tinygltf::Model> Load(const std::string& path) {
  Result<std::string> bytes = ReadFileBounded(path, kMaxGltfFileBytes);
  if (!bytes) return Error{bytes.error()};
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return Parse(*bytes, path, &folder);
}

struct Trs {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

// The node's transform as translation, rotation and scale; a matrix is split (false when it mirrors or shears).
bool TrsOf(const tinygltf::Node& node, Trs* out) {
  if (node.matrix.size() == 16) {
    const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix4d>(node.matrix.data());  // column-major, as glTF
    Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
    out->translation = m.topRightCorner<3, 1>();
    for (int c = 0; c < 3; ++c) out->scale[c] = linear.col(c).norm();
    if (out->scale.minCoeff() <= 0 || linear.determinant() <= 0) return false;
    for (int c = 0; c < 3; ++c) linear.col(c) /= out->scale[c];
    if (!(linear.transpose() * linear).isIdentity(1e-6)) return false;
    out->rotation = Eigen::Quaterniond(linear).normalized();
    return true;
  }
  if (node.translation.size() == 3) out->translation = Eigen::Vector3d(node.translation.data());
  if (node.rotation.size() == 4) {
    out->rotation = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    out->rotation.normalize();
  }
  if (node.scale.size() == 3) out->scale = Eigen::Vector3d(node.scale.data());
  return out->rotation.coeffs().allFinite() && out->translation.allFinite() && out->scale.allFinite();
}

// Every buffer as one, each old buffer on a 16-byte boundary (so every accessor keeps its alignment), and every
// image that lived in a file or a data URI moved into it: the file then stands alone wherever it is written.
void EmbedEverything(tinygltf::Model* model) {
  tinygltf::Buffer merged;
  std::vector<size_t> start;
  for (const tinygltf::Buffer& buffer : model->buffers) {
    merged.data.resize((merged.data.size() + 15) / 16 * 16);
    start.push_back(merged.data.size());
    merged.data.insert(merged.data.end(), buffer.data.begin(), buffer.data.end());
  }
  for (tinygltf::BufferView& view : model->bufferViews) {
    view.byteOffset += start[view.buffer];
    view.buffer = 0;
  }
  model->buffers = {merged};
  for (tinygltf::Image& image : model->images) {
    if (image.bufferView < 0 && !image.image.empty()) {
      std::string mime = image.mimeType;
      if (image.uri.rfind("data:", 0) == 0) {
        mime = image.uri.substr(5, image.uri.find(';') - 5);
      } else if (mime.empty()) {
        std::string ext = std::filesystem::path(image.uri).extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        mime = ext == ".png"    ? "image/png"
               : ext == ".ktx2" ? "image/ktx2"
               : ext == ".webp" ? "image/webp"
                                : "image/jpeg";
      }
      std::vector<unsigned char>& data = model->buffers[0].data;
      data.resize((data.size() + 3) / 4 * 4);
      tinygltf::BufferView view;
      view.buffer = 0;
      view.byteOffset = data.size();
      view.byteLength = image.image.size();
      data.insert(data.end(), image.image.begin(), image.image.end());
      model->bufferViews.push_back(view);
      image.bufferView = static_cast<int>(model->bufferViews.size()) - 1;
      image.mimeType = mime;
      image.uri.clear();
    }
    image.image.clear();
    image.as_is = false;
  }
}

}  // namespace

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

// The triangles of every mesh the largest skin deforms, with joints as indices into `nodes`.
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

Result<std::vector<GltfSkeletonNode>> SkeletonAndMesh(const tinygltf::Model& model, const std::string& name,
                                                      GltfSkinnedMesh* mesh) {
  Result<std::vector<GltfSkeletonNode>> nodes = SkeletonOf(model, name);
  if (nodes && mesh) *mesh = SkinnedMeshOf(model, *nodes);
  return nodes;
}

}  // namespace

Result<std::vector<GltfSkeletonNode>> ReadGltfSkeleton(const std::string& path, GltfSkinnedMesh* mesh) {
  Result<tinygltf::Model> model = Load(path);
  if (!model) return Error{model.error()};
  return SkeletonAndMesh(*model, path, mesh);
}

Result<std::vector<GltfSkeletonNode>> ParseGltfSkeleton(const std::string& bytes, const std::string& name,
                                                        GltfSkinnedMesh* mesh) {
  if (static_cast<std::int64_t>(bytes.size()) > kMaxGltfFileBytes) return Error{name + ": larger than a glTF may be"};
  Result<tinygltf::Model> model = Parse(bytes, name, nullptr);
  if (!model) return Error{model.error()};
  return SkeletonAndMesh(*model, name, mesh);
}

namespace {

Result<std::vector<GltfSkeletonNode>> SkeletonOf(const tinygltf::Model& model, const std::string& path) {
  const tinygltf::Skin* skin = nullptr;
  for (const tinygltf::Skin& s : model.skins) {
    if (skin == nullptr || s.joints.size() > skin->joints.size()) skin = &s;
  }
  if (skin == nullptr || skin->joints.empty()) {
    return Error{path + ": no skeleton: the file has no skin (export the character with its armature and mesh)"};
  }
  const int count = static_cast<int>(model.nodes.size());
  std::vector<int> parent(count, -1);
  for (int n = 0; n < count; ++n) {
    for (int child : model.nodes[n].children) {
      if (child < 0 || child >= count) continue;
      // glTF's nodes form strict trees: a node that is its own child or the child of two is no skeleton.
      if (child == n || (parent[child] >= 0 && parent[child] != n)) {
        return Error{path + ": node " + std::to_string(child) + " has two parents (a glTF file's nodes form a tree)"};
      }
      parent[child] = n;
    }
  }
  for (int joint : skin->joints) {
    if (joint < 0 || joint >= count) {
      return Error{path + ": the skin names node " + std::to_string(joint) + ", which the file does not have"};
    }
  }
  std::vector<bool> wanted(count, false);
  for (int joint : skin->joints) {
    for (int n = joint; n >= 0 && n < count && !wanted[n]; n = parent[n]) wanted[n] = true;
  }
  std::vector<GltfSkeletonNode> out;
  std::vector<int> index_of(count, -1);
  // Parents first: from each wanted root down its wanted children.
  std::vector<int> stack;
  for (int n = count - 1; n >= 0; --n) {
    if (wanted[n] && parent[n] < 0) stack.push_back(n);
  }
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (index_of[n] >= 0) continue;  // a node listed as a child twice
    Trs trs;
    const tinygltf::Node& node = model.nodes[n];
    const std::string name = node.name.empty() ? "node " + std::to_string(n) : node.name;
    if (!TrsOf(node, &trs)) return Error{path + ": node " + QuoteForMessage(name) + " mirrors or shears its bones"};
    if ((trs.scale.array() - trs.scale.mean()).abs().maxCoeff() > 1e-4 * trs.scale.mean()) {
      return Error{path + ": node " + QuoteForMessage(name) +
                   " is scaled unevenly along its axes; apply its scale in the 3D package first"};
    }
    index_of[n] = static_cast<int>(out.size());
    out.push_back({name, parent[n] < 0 ? -1 : index_of[parent[n]], n, trs.translation, trs.rotation, trs.scale.mean()});
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      if (*it >= 0 && *it < count && wanted[*it]) stack.push_back(*it);
    }
  }
  for (int joint : skin->joints) {
    if (index_of[joint] < 0)
      return Error{path + ": the skeleton's nodes form a loop (node " + std::to_string(joint) + ")"};
  }
  return out;
}

}  // namespace

Result<std::string> GltfWithAnimation(const std::string& path, const std::vector<NodeTrack>& tracks, double fps,
                                      const std::string& name, GltfContainer container) {
  Result<tinygltf::Model> loaded = Load(path);
  if (!loaded) return Error{loaded.error()};
  tinygltf::Model& model = *loaded;
  EmbedEverything(&model);
  BufferWriter buffer(&model);
  size_t frames = 0;
  for (const NodeTrack& track : tracks) frames = std::max({frames, track.rotation.size(), track.translation.size()});
  std::vector<float> times;
  for (size_t f = 0; f < frames; ++f) times.push_back(static_cast<float>(static_cast<double>(f) / fps));
  const int input = buffer.Add(times, TINYGLTF_TYPE_SCALAR, 1, true);
  tinygltf::Animation animation;
  animation.name = name;
  for (const NodeTrack& track : tracks) {
    if (track.node < 0 || track.node >= static_cast<int>(model.nodes.size())) {
      return Error{path + ": an animation track names node " + std::to_string(track.node) + ", which is not there"};
    }
    tinygltf::Node& node = model.nodes[track.node];
    if (node.matrix.size() == 16) {  // an animated node must give translation, rotation and scale instead
      Trs trs;
      if (!TrsOf(node, &trs)) return Error{path + ": node " + QuoteForMessage(node.name) + " mirrors or shears"};
      node.matrix.clear();
      node.translation = Values(trs.translation);
      node.rotation = {trs.rotation.x(), trs.rotation.y(), trs.rotation.z(), trs.rotation.w()};
      node.scale = Values(trs.scale);
    }
    if (!track.rotation.empty()) {
      std::vector<float> rotations;
      for (const Eigen::Quaterniond& q : track.rotation) Push(&rotations, q.normalized());
      AddChannel(&animation, &buffer, input, track.node, "rotation", rotations, TINYGLTF_TYPE_VEC4, 4);
    }
    if (!track.translation.empty()) {
      std::vector<float> translations;
      for (const Eigen::Vector3d& t : track.translation) Push(&translations, t);
      AddChannel(&animation, &buffer, input, track.node, "translation", translations, TINYGLTF_TYPE_VEC3, 3);
    }
  }
  if (!animation.channels.empty()) model.animations.push_back(animation);
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4);
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  const bool binary = container == GltfContainer::kBinary;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, /*writeBinary=*/binary)) {
    return Error{path + ": the character could not be written as glTF"};
  }
  return out.str();
}

}  // namespace keysketch::io
