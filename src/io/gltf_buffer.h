// Writing data into a glTF model's buffer, for the files io writes (gltf_export.cc, gltf_character.cc); tinygltf
// stays private to io's .cc files.
#pragma once

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace keysketch::io {

// Appends data to the model's first buffer (made when there is none) as its own buffer view and accessor; returns the accessor's index.
class BufferWriter {
 public:
  explicit BufferWriter(tinygltf::Model* model) : model_(model) {
    if (model_->buffers.empty()) model_->buffers.emplace_back();
  }

  int Add(const std::vector<float>& values, int type, int components, bool with_bounds, int target = 0) {
    return AddData(values, TINYGLTF_COMPONENT_TYPE_FLOAT, type, components, with_bounds, target);
  }

  template <class T>
  int AddData(const std::vector<T>& values, int component_type, int type, int components, bool with_bounds,
              int target) {
    std::vector<unsigned char>& data = model_->buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4);  // every view starts on a 4-byte boundary
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = values.size() * sizeof(T);
    view.target = target;
    data.resize(data.size() + view.byteLength);
    std::memcpy(data.data() + view.byteOffset, values.data(), view.byteLength);
    model_->bufferViews.push_back(view);

    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_->bufferViews.size()) - 1;
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count = values.size() / components;
    if (with_bounds) {
      accessor.minValues.assign(components, INFINITY);
      accessor.maxValues.assign(components, -INFINITY);
      for (size_t i = 0; i < values.size(); ++i) {
        accessor.minValues[i % components] = std::min<double>(accessor.minValues[i % components], values[i]);
        accessor.maxValues[i % components] = std::max<double>(accessor.maxValues[i % components], values[i]);
      }
    }
    model_->accessors.push_back(accessor);
    return static_cast<int>(model_->accessors.size()) - 1;
  }

 private:
  tinygltf::Model* model_;
};

inline std::vector<double> Values(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

inline void Push(std::vector<float>* out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) out->push_back(static_cast<float>(v[i]));
}

// glTF stores quaternions as x, y, z, w.
inline void Push(std::vector<float>* out, const Eigen::Quaterniond& q) {
  for (double c : {q.x(), q.y(), q.z(), q.w()}) out->push_back(static_cast<float>(c));
}

// Adds to `animation` a sampler from the times at accessor `input` to `output` (written to the buffer) and a
// channel that drives `path` ("rotation", "translation") of node `node` with it.
inline void AddChannel(tinygltf::Animation* animation, BufferWriter* buffer, int input, int node,
                       const std::string& path, const std::vector<float>& output, int type, int components,
                       const std::string& interpolation = "LINEAR") {
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = buffer->Add(output, type, components, false);
  sampler.interpolation = interpolation;
  animation->samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation->samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = path;
  animation->channels.push_back(channel);
}

}  // namespace keysketch::io
