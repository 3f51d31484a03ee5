#include "keysketch/io/bvh_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>

#include "keysketch/io/euler_angles.h"
#include "keysketch/io/export_rig.h"
#include "keysketch/io/inbetween.h"

namespace keysketch::io {
namespace {

constexpr double kPi = std::numbers::pi;

using Euler = std::array<double, 3>;  // radians: z, x, y of R = Rz(z)·Rx(x)·Ry(y)
constexpr std::array<int, 3> kZxy = {2, 0, 1};

struct Column {
  int node;
  bool position;  // else rotation
};

}  // namespace

BvhClip AnimationToBvhClip(const Animation& a) {
  const ExportRig rig = MakeExportRig(a.skeleton);
  const int nodes = static_cast<int>(rig.nodes.size());
  std::vector<std::vector<int>> children(nodes);
  for (int n = 1; n < nodes; ++n) children[rig.nodes[n].parent].push_back(n);
  auto rest_offset = [&](int n) -> Eigen::Vector3d {
    const int b = rig.nodes[n].offset_bone;
    return b < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(a.rest_lengths[b] * a.skeleton.rest_pose.direction[b]);
  };

  BvhClip clip;
  clip.frame_time_s = 1.0 / a.fps;
  std::vector<Column> columns;
  const std::vector<BvhChannel> positions{BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
  const std::vector<BvhChannel> rotations{BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation};
  // Depth first, so the joints are in file order.
  std::function<void(int, int)> add = [&](int n, int parent) {
    const RigNode& node = rig.nodes[n];
    const bool varies = node.parent < 0 || OffsetVaries(rig, a, n);
    BvhJoint joint;
    joint.parent = parent;
    joint.offset = node.parent < 0 ? Eigen::Vector3d::Zero() : rest_offset(n);
    if (node.end && !varies) {
      joint.name = rig.nodes[node.parent].name + "_end";
      joint.end_site = true;
      joint.first_channel = static_cast<int>(columns.size());
      clip.joints.push_back(joint);
      return;
    }
    joint.name = node.name;
    joint.first_channel = static_cast<int>(columns.size());
    if (varies) {
      joint.channels = positions;
      for (int i = 0; i < 3; ++i) columns.push_back({n, true});
    }
    if (!node.end) {
      joint.channels.insert(joint.channels.end(), rotations.begin(), rotations.end());
      for (int i = 0; i < 3; ++i) columns.push_back({n, false});
    }
    const int index = static_cast<int>(clip.joints.size());
    clip.joints.push_back(joint);
    if (node.end) {
      // A leaf that moves needs channels, which an End Site cannot have: a short End Site follows it.
      BvhJoint site;
      site.name = node.name + "_end";
      site.parent = index;
      site.end_site = true;
      site.offset = 0.1 * rest_offset(n);
      site.first_channel = static_cast<int>(columns.size());
      clip.joints.push_back(site);
    }
    for (int child : children[n]) add(child, index);
  };
  add(0, -1);

  const int first = a.key_frames.front(), last = a.key_frames.back();
  clip.motion.resize(last - first + 1, static_cast<Eigen::Index>(columns.size()));
  std::vector<Euler> previous(nodes, Euler{0, 0, 0});
  for (int f = first; f <= last; ++f) {
    const RigPose pose = PoseRig(rig, a.skeleton, SampleAnimation(a, f));
    std::vector<Euler> angles(nodes);
    for (int n = 0; n < nodes; ++n) {
      angles[n] = ContinuousEulerAngles(pose.rotation[n].toRotationMatrix(), kZxy, previous[n]);
    }
    previous = angles;
    for (size_t c = 0; c < columns.size();) {
      const Column col = columns[c];
      for (int i = 0; i < 3; ++i, ++c) {
        clip.motion(f - first, static_cast<Eigen::Index>(c)) =
            col.position ? pose.translation[col.node][i] : angles[col.node][i] * (180 / kPi);
      }
    }
  }
  return clip;
}

std::string AnimationToBvh(const Animation& a) { return WriteBvh(AnimationToBvhClip(a)); }

std::vector<std::string> BvhJointNames(const Animation& a) {
  const ExportRig rig = MakeExportRig(a.skeleton);
  std::vector<std::string> names;
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const int n = rig.joint_node[j];
    const RigNode& node = rig.nodes[n];
    names.push_back(node.end && !OffsetVaries(rig, a, n) ? rig.nodes[node.parent].name + "_end" : node.name);
  }
  return names;
}

}  // namespace keysketch::io
