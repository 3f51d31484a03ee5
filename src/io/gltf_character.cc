#include "keysketch/io/gltf_character.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "gltf_buffer.h"
#include "gltf_skinned_mesh.h"
#include "keysketch/core/limits.h"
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
