#include "keysketch/io/bvh_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/euler_angles.h"
#include "keysketch/io/export_rig.h"

namespace keysketch::io {
namespace {

constexpr double kPi = std::numbers::pi;

using Euler = std::array<double, 3>;  // radians: z, x, y of R = Rz(z)·Rx(x)·Ry(y)
constexpr std::array<int, 3> kZxy = {2, 0, 1};

struct Column {
  int node;
  bool position;  // else rotation
};

// The clip's joints and channels from the rig, depth first, so the joints are in file order; `columns` says what
// each motion column holds.
class Hierarchy {
 public:
  Hierarchy(const animate::Animation& a, const ExportRig& rig, BvhClip* clip, std::vector<Column>* columns)
      : a_(a), rig_(rig), clip_(clip), columns_(columns), children_(rig.nodes.size()) {
    for (size_t n = 1; n < rig.nodes.size(); ++n) children_[rig.nodes[n].parent].push_back(static_cast<int>(n));
  }

  // Node `n` as a joint under the clip's joint `parent` (-1: the root), and its subtree after it.
  void Add(int n, int parent) {
    static const std::vector<BvhChannel> positions{BvhChannel::kXposition, BvhChannel::kYposition,
                                                   BvhChannel::kZposition};
    static const std::vector<BvhChannel> rotations{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                                   BvhChannel::kYrotation};
    const RigNode& node = rig_.nodes[n];
    const bool varies = node.parent < 0 || OffsetVaries(rig_, a_, n);
    BvhJoint joint;
    joint.parent = parent;
    joint.offset = node.parent < 0 ? Eigen::Vector3d::Zero() : RestOffset(n);
    joint.first_channel = static_cast<int>(columns_->size());
    if (node.end && !varies) {
      joint.name = rig_.nodes[node.parent].name + "_end";
      joint.end_site = true;
      clip_->joints.push_back(joint);
      return;
    }
    joint.name = node.name;
    if (varies) {
      joint.channels = positions;
      for (int i = 0; i < 3; ++i) columns_->push_back({n, true});
    }
    if (!node.end) {
      joint.channels.insert(joint.channels.end(), rotations.begin(), rotations.end());
      for (int i = 0; i < 3; ++i) columns_->push_back({n, false});
    }
    const int index = static_cast<int>(clip_->joints.size());
    clip_->joints.push_back(joint);
    if (node.end) {
      // A leaf that moves needs channels, which an End Site cannot have: a short End Site follows it.
      BvhJoint site;
      site.name = node.name + "_end";
      site.parent = index;
      site.end_site = true;
      site.offset = 0.1 * RestOffset(n);
      site.first_channel = static_cast<int>(columns_->size());
      clip_->joints.push_back(site);
    }
    for (int child : children_[n]) Add(child, index);
  }

 private:
  Eigen::Vector3d RestOffset(int n) const {
    const int b = rig_.nodes[n].offset_bone;
    return b < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(a_.rest_lengths[b] * a_.skeleton.rest_pose.direction[b]);
  }

  const animate::Animation& a_;
  const ExportRig& rig_;
  BvhClip* clip_;
  std::vector<Column>* columns_;
  std::vector<std::vector<int>> children_;
};

// Every whole frame from the first key to the last: positions in units, rotations as ZXY Euler angles in degrees,
// each continuous with the frame before (no 360° jumps).
Eigen::MatrixXd Motion(const animate::Animation& a, const ExportRig& rig, const std::vector<Column>& columns) {
  const int nodes = static_cast<int>(rig.nodes.size());
  const int first = a.key_frames.front(), last = a.key_frames.back();
  Eigen::MatrixXd motion(last - first + 1, static_cast<Eigen::Index>(columns.size()));
  std::vector<Euler> previous(nodes, Euler{0, 0, 0});
  for (int f = first; f <= last; ++f) {
    const RigPose pose = PoseRig(rig, a.skeleton, animate::SampleAnimation(a, f));
    std::vector<Euler> angles(nodes);
    for (int n = 0; n < nodes; ++n) {
      angles[n] = ContinuousEulerAngles(pose.rotation[n].toRotationMatrix(), kZxy, previous[n]);
    }
    previous = angles;
    for (size_t c = 0; c < columns.size();) {
      const Column col = columns[c];
      for (int i = 0; i < 3; ++i, ++c) {
        motion(f - first, static_cast<Eigen::Index>(c)) =
            col.position ? pose.translation[col.node][i] : angles[col.node][i] * (180 / kPi);
      }
    }
  }
  return motion;
}

}  // namespace

BvhClip AnimationToBvhClip(const animate::Animation& a) {
  const ExportRig rig = MakeExportRig(a.skeleton);
  BvhClip clip;
  clip.frame_time_s = 1.0 / a.fps;
  std::vector<Column> columns;
  Hierarchy(a, rig, &clip, &columns).Add(0, -1);
  clip.motion = Motion(a, rig, columns);
  return clip;
}

std::string AnimationToBvh(const animate::Animation& a) { return WriteBvh(AnimationToBvhClip(a)); }

std::vector<std::string> BvhJointNames(const animate::Animation& a) {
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
