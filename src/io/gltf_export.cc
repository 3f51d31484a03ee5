// glTF through tinygltf, which stays inside this file (no tinygltf type in a public header).
#include "keysketch/io/gltf_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "gltf_buffer.h"
#include "keysketch/animate/inbetween.h"
#include "keysketch/io/export_rig.h"
#include "keysketch/version.h"

namespace keysketch::io {
namespace {

// A stick figure to see and skin: each bone a square prism a tenth of its length wide, bound wholly to the bone's
// node, in the rest pose. Its sides face the rest frame's axes, so a twist of the bone shows as a turn of the prism.
void AddStickMesh(const animate::Animation& a, const ExportRig& rig, const std::vector<Eigen::Vector3d>& rest_world,
                  BufferWriter* buffer, tinygltf::Model* model) {
  std::vector<float> positions;
  std::vector<uint16_t> joints, indices;
  std::vector<float> weights;
  for (int n = 0; n < static_cast<int>(rig.nodes.size()); ++n) {
    const int b = rig.nodes[n].bone;
    if (b < 0 || a.rest_lengths[b] <= 1e-9) continue;
    const Eigen::Vector3d d = a.skeleton.rest_pose.direction[b];
    const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
    const double half = 0.05 * a.rest_lengths[b];
    const auto base = static_cast<uint16_t>(positions.size() / 3);
    for (int end = 0; end < 2; ++end) {
      for (int corner = 0; corner < 4; ++corner) {
        const double u = (corner == 0 || corner == 3) ? -half : half, v = corner < 2 ? -half : half;
        const Eigen::Vector3d p = rest_world[n] + end * a.rest_lengths[b] * d + u * e1 + v * e2;
        for (int i = 0; i < 3; ++i) positions.push_back(static_cast<float>(p[i]));
        joints.insert(joints.end(), {static_cast<uint16_t>(n), 0, 0, 0});
        weights.insert(weights.end(), {1, 0, 0, 0});
      }
    }
    // Four sides (two triangles each) and two caps, wound outwards.
    const int quads[6][4] = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {3, 2, 1, 0}, {4, 5, 6, 7}};
    for (const auto& q : quads) {
      for (int i : {q[0], q[1], q[2], q[0], q[2], q[3]}) indices.push_back(static_cast<uint16_t>(base + i));
    }
  }
  if (indices.empty()) return;
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] = buffer->Add(positions, TINYGLTF_TYPE_VEC3, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["JOINTS_0"] = buffer->AddData(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
                                                     4, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["WEIGHTS_0"] = buffer->Add(weights, TINYGLTF_TYPE_VEC4, 4, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.indices = buffer->AddData(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 1, false,
                                      TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Mesh mesh;
  mesh.name = a.skeleton.name + " sticks";
  mesh.primitives.push_back(primitive);
  model->meshes.push_back(mesh);
  // A skinned mesh's node sits at the scene's root with no transform of its own, as glTF asks.
  tinygltf::Node node;
  node.name = a.skeleton.name + " sticks";
  node.mesh = 0;
  node.skin = 0;
  model->nodes.push_back(node);
  model->scenes[0].nodes.push_back(static_cast<int>(model->nodes.size()) - 1);
}

double Turn(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2 * std::acos(std::min(1.0, std::abs(a.dot(b))));
}

}  // namespace

std::vector<double> GltfSampleFrames(const animate::Animation& a, const GltfOptions& options) {
  std::vector<double> frames;
  for (int k = 0; k < a.key_count(); ++k) {
    frames.push_back(a.key_frames[k]);
    if (k + 1 == a.key_count() || options.samples == GltfSamples::kKeys) continue;
    const int span = a.key_frames[k + 1] - a.key_frames[k];
    int pieces = span;
    if (options.samples == GltfSamples::kAdaptive) {
      double turn = Turn(a.keys[k].root_rotation, a.keys[k + 1].root_rotation);
      for (size_t b = 0; b < a.keys[k].bone_rotation.size(); ++b) {
        turn = std::max(turn, Turn(a.keys[k].bone_rotation[b], a.keys[k + 1].bone_rotation[b]));
      }
      pieces = std::min(span, static_cast<int>(std::ceil(turn / (options.max_turn_deg * M_PI / 180) - 1e-9)));
    }
    for (int i = 1; i < pieces; ++i) {
      const double f = a.key_frames[k] + std::round(double(i) * span / pieces);
      if (f > frames.back()) frames.push_back(f);
    }
  }
  return frames;
}

namespace {

// Nodes in the rest pose: rotations are the identity, offsets the rest lengths along the rest directions. Returns
// each node's place in the rest pose.
std::vector<Eigen::Vector3d> AddRestNodes(const animate::Animation& a, const ExportRig& rig, tinygltf::Model* model) {
  const int nodes = static_cast<int>(rig.nodes.size());
  std::vector<Eigen::Vector3d> rest_world(nodes, Eigen::Vector3d::Zero());
  for (int n = 0; n < nodes; ++n) {
    const RigNode& r = rig.nodes[n];
    tinygltf::Node node;
    node.name = r.name;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (r.offset_bone >= 0) offset = a.rest_lengths[r.offset_bone] * a.skeleton.rest_pose.direction[r.offset_bone];
    if (!offset.isZero()) node.translation = Values(offset);
    if (r.parent >= 0) {
      rest_world[n] = rest_world[r.parent] + offset;
      model->nodes[r.parent].children.push_back(n);
    }
    model->nodes.push_back(node);
  }
  return rest_world;
}

// A skin over every node, bound in the rest pose, so importers build an armature from the nodes.
void AddSkin(const animate::Animation& a, const std::vector<Eigen::Vector3d>& rest_world, BufferWriter* buffer,
             tinygltf::Model* model) {
  std::vector<float> inverse_bind;
  for (const Eigen::Vector3d& place : rest_world) {
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<3, 1>(0, 3) = (-place).cast<float>();
    inverse_bind.insert(inverse_bind.end(), m.data(), m.data() + 16);  // column-major, as glTF wants
  }
  tinygltf::Skin skin;
  skin.name = a.skeleton.name;
  skin.skeleton = 0;
  for (size_t n = 0; n < rest_world.size(); ++n) skin.joints.push_back(static_cast<int>(n));
  skin.inverseBindMatrices = buffer->Add(inverse_bind, TINYGLTF_TYPE_MAT4, 16, false);
  model->skins.push_back(skin);
}

// The root's translation. As a spline, CUBICSPLINE output per sample: in-tangent, value, out-tangent, tangents in
// units per second: our own cubic split exactly at the samples. Importers that fit their own curve through the
// values and drop the tangents (Blender 3.4) follow it only when the values are dense, so unless only keys are
// asked for the root has a sample at every whole frame.
void AddRootChannel(const animate::Animation& a, const GltfOptions& options, const std::vector<double>& frames,
                    int input, const std::vector<RigPose>& poses, BufferWriter* buffer,
                    tinygltf::Animation* animation) {
  if (a.root_path != animate::RootPath::kSpline || a.key_count() <= 1) {
    std::vector<float> root;
    for (const RigPose& pose : poses) Push(&root, pose.translation[0]);
    AddChannel(animation, buffer, input, 0, "translation", root, TINYGLTF_TYPE_VEC3, 3);
    return;
  }
  std::vector<double> root_frames = frames;
  if (options.samples != GltfSamples::kKeys) root_frames = GltfSampleFrames(a, {GltfSamples::kEveryFrame});
  std::vector<float> root_times, root;
  for (double f : root_frames) {
    root_times.push_back(static_cast<float>(f / a.fps));
    const Eigen::Vector3d tangent = animate::RootVelocity(a, f) * a.fps;
    Push(&root, tangent);
    Push(&root, animate::SampleAnimation(a, f).root_position);
    Push(&root, tangent);
  }
  const int root_input = root_frames == frames ? input : buffer->Add(root_times, TINYGLTF_TYPE_SCALAR, 1, true);
  AddChannel(animation, buffer, root_input, 0, "translation", root, TINYGLTF_TYPE_VEC3, 3, "CUBICSPLINE");
}

// Timing that glTF itself has no field for, for tools that want the frame numbers back.
tinygltf::Value TimingExtras(const animate::Animation& a) {
  tinygltf::Value::Object timing;
  timing["fps"] = tinygltf::Value(a.fps);
  tinygltf::Value::Array key_frames;
  for (int f : a.key_frames) key_frames.push_back(tinygltf::Value(f));
  timing["key_frames"] = tinygltf::Value(key_frames);
  tinygltf::Value::Object extras;
  extras["keysketch"] = tinygltf::Value(timing);
  return tinygltf::Value(extras);
}

// The animation: one sampler per animated property, all on the samples' times.
tinygltf::Animation GltfAnimation(const animate::Animation& a, const ExportRig& rig, const GltfOptions& options,
                                  BufferWriter* buffer) {
  const std::vector<double> frames = GltfSampleFrames(a, options);
  std::vector<float> times;
  for (double f : frames) times.push_back(static_cast<float>(f / a.fps));
  const int input = buffer->Add(times, TINYGLTF_TYPE_SCALAR, 1, true);
  std::vector<RigPose> poses;
  for (double f : frames) poses.push_back(PoseRig(rig, a.skeleton, animate::SampleAnimation(a, f)));
  tinygltf::Animation animation;
  animation.name = a.skeleton.name + " keyframes";
  const int nodes = static_cast<int>(rig.nodes.size());
  for (int n = 0; n < nodes; ++n) {
    if (rig.nodes[n].end) continue;  // end nodes never turn
    std::vector<float> rotations;
    for (const RigPose& pose : poses) Push(&rotations, pose.rotation[n]);
    AddChannel(&animation, buffer, input, n, "rotation", rotations, TINYGLTF_TYPE_VEC4, 4);
  }
  AddRootChannel(a, options, frames, input, poses, buffer, &animation);
  for (int n = 1; n < nodes; ++n) {
    if (!OffsetVaries(rig, a, n)) continue;
    std::vector<float> translations;
    for (const RigPose& pose : poses) Push(&translations, pose.translation[n]);
    AddChannel(&animation, buffer, input, n, "translation", translations, TINYGLTF_TYPE_VEC3, 3);
  }
  animation.extras = TimingExtras(a);
  return animation;
}

}  // namespace

Result<std::string> AnimationToGltf(const animate::Animation& a, GltfContainer container, const GltfOptions& options) {
  const ExportRig rig = MakeExportRig(a.skeleton);
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "KeySketch " KEYSKETCH_VERSION " (tinygltf)";
  BufferWriter buffer(&model);
  const std::vector<Eigen::Vector3d> rest_world = AddRestNodes(a, rig, &model);
  AddSkin(a, rest_world, &buffer, &model);
  tinygltf::Scene scene;
  scene.name = a.skeleton.name;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  AddStickMesh(a, rig, rest_world, &buffer, &model);
  model.animations.push_back(GltfAnimation(a, rig, options, &buffer));
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4);

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  const bool binary = container == GltfContainer::kBinary;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, /*writeBinary=*/binary)) {
    return Error{"tinygltf could not write the glTF model"};
  }
  return out.str();
}

}  // namespace keysketch::io
