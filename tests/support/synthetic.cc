#include "synthetic.h"

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>

#include "keysketch/core/skeleton_builder.h"
#include "keysketch/io/template_file.h"

namespace keysketch::testing {

RawTemplate Centipede(int bones) {
  RawTemplate t;
  t.name = "centipede" + std::to_string(bones);
  t.root = "s0";
  t.joints = {"s0", "l_h", "r_h"};
  t.bones = {{"l_pelvis", "s0", "l_h", 0.2}, {"r_pelvis", "s0", "r_h", 0.2}};
  t.pairs = {{"l_h", "r_h"}};
  t.frames = {{"base", {"s0", "s1"}, {"r_h", "l_h"}}};
  RawLimit pelvis;
  pelvis.type = "angle";
  pelvis.joint = "pelvis";
  pelvis.a = {"s0", "l_h"};
  pelvis.b = {"s0", "r_h"};
  pelvis.range = {0, 150};
  t.limits.push_back(pelvis);
  int segment = 0;
  auto add_bone = [&](const std::string& name, const std::string& parent, const std::string& child, double length) {
    t.joints.push_back(child);
    t.bones.push_back({name, parent, child, length});
  };
  while (static_cast<int>(t.bones.size()) < bones) {
    ++segment;
    const std::string prev = "s" + std::to_string(segment - 1), cur = "s" + std::to_string(segment);
    add_bone("spine" + std::to_string(segment), prev, cur, 0.3 + 0.02 * (segment % 3));
    if (segment >= 2) {
      RawLimit bend;
      bend.type = "angle";
      bend.joint = "segment " + std::to_string(segment);
      bend.a = {"s" + std::to_string(segment - 2), prev};
      bend.b = {prev, cur};
      bend.range = {0, 60};
      t.limits.push_back(bend);
    }
    for (const char* side : {"l", "r"}) {
      if (static_cast<int>(t.bones.size()) >= bones) break;
      const std::string s = side, a = s + "_" + std::to_string(segment) + "a",
                        b = s + "_" + std::to_string(segment) + "b";
      add_bone(s + "_thigh" + std::to_string(segment), cur, a, 0.25);
      if (segment == 1) {
        RawLimit swing;
        swing.type = "swing";
        swing.joint = "hip";
        swing.bones = {s + "_thigh1"};
        swing.frame = "base";
        swing.pole = {0, 0, 1};
        swing.zero = {1, 0, 0};
        swing.toward = {0, 1, 0};
        swing.ranges = {{30, 0, 150}, {90, 30, 150}, {150, 0, 150}};
        t.limits.push_back(swing);
      } else {
        RawLimit leg;
        leg.type = "angle";
        leg.joint = s + " leg " + std::to_string(segment);
        leg.a = {prev, cur};
        leg.b = {cur, a};
        leg.range = {0, 120};
        t.limits.push_back(leg);
      }
      if (static_cast<int>(t.bones.size()) >= bones) break;
      add_bone(s + "_shin" + std::to_string(segment), a, b, 0.22);
      RawLimit knee;
      knee.type = "hinge";
      knee.joint = "knee";
      knee.bones = {s + "_shin" + std::to_string(segment)};
      knee.range = {0, 120};
      t.limits.push_back(knee);
    }
  }
  // Mark left/right legs as pairs where both exist.
  for (int s = 1; s <= segment; ++s) {
    for (const char* part : {"a", "b"}) {
      const std::string l = "l_" + std::to_string(s) + part, r = "r_" + std::to_string(s) + part;
      bool has_l = false, has_r = false;
      for (const auto& j : t.joints) {
        has_l = has_l || j == l;
        has_r = has_r || j == r;
      }
      if (has_l && has_r) t.pairs.push_back({l, r});
    }
  }
  return t;
}

Skeleton Build(const RawTemplate& raw) {
  Result<Skeleton> s = BuildSkeleton(raw, raw.name);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().c_str());
    std::abort();
  }
  return std::move(*s);
}

Skeleton LoadBundled(const std::string& name) {
  Result<Skeleton> s = io::LoadSkeleton(name, KEYSKETCH_TEMPLATE_DIR);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().c_str());
    std::abort();
  }
  return std::move(*s);
}

std::vector<double> RestLengths(const Skeleton& skeleton) {
  std::vector<double> lengths;
  for (const Bone& b : skeleton.bones) lengths.push_back(b.rest_length);
  return lengths;
}

namespace {

// A direction within `max_angle_rad` of `rest`, uniform on that cap.
Eigen::Vector3d Around(const Eigen::Vector3d& rest, std::mt19937* random, double max_angle_rad) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, 1);
  Eigen::Vector3d axis;
  for (int i = 0; i < 3; ++i) axis[i] = normal(*random);  // in sequence: argument order is unspecified
  axis -= axis.dot(rest) * rest;
  axis.normalize();
  const double cos_angle = 1 - uniform(*random) * (1 - std::cos(max_angle_rad));
  return Eigen::AngleAxisd(std::acos(cos_angle), axis) * rest;
}

}  // namespace

std::vector<Eigen::Vector3d> RandomPose(const Skeleton& skeleton, const std::vector<double>& lengths,
                                        std::mt19937* random, double max_angle_rad,
                                        const Eigen::Vector3d& rest_direction) {
  std::vector<Eigen::Vector3d> joints(skeleton.joint_count(), Eigen::Vector3d::Zero());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    joints[bone.child_joint] = joints[bone.parent_joint] + lengths[b] * Around(rest_direction, random, max_angle_rad);
  }
  return joints;
}

std::vector<Eigen::Vector3d> RandomStandingHuman(const Skeleton& human, std::mt19937* random, double max_angle_rad) {
  std::vector<Eigen::Vector3d> joints(human.joint_count(), Eigen::Vector3d::Zero());
  for (const Bone& bone : human.bones) {
    const double side = human.joint_side[bone.child_joint] == Side::kLeft ? 1 : -1;
    Eigen::Vector3d rest = -Eigen::Vector3d::UnitY();
    if (bone.name == "spine" || bone.name == "neck") rest = Eigen::Vector3d::UnitY();
    if (bone.name.find("clavicle") != std::string::npos) rest = {side, 0, 0};
    if (bone.name.find("pelvis") != std::string::npos) rest = Eigen::Vector3d(side, -0.3, 0).normalized();
    // Short torso bones stay close to their rest, or the figure stops being a person.
    const bool torso = bone.name == "spine" || rest.y() > -0.5;
    const Eigen::Vector3d d = Around(rest, random, torso ? std::min(max_angle_rad, 0.3) : max_angle_rad);
    joints[bone.child_joint] = joints[bone.parent_joint] + bone.rest_length * d;
  }
  return joints;
}

Figure Draw(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& joints, double scale_px,
            const Eigen::Vector2d& offset_px) {
  Figure f;
  for (const auto& p : joints) f.joints_px.push_back(offset_px + scale_px * Eigen::Vector2d(p.x(), -p.y()));
  for (const Bone& b : skeleton.bones) f.bones.emplace_back(b.parent_joint, b.child_joint);
  return f;
}

BoneSigns TrueSigns(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& joints) {
  BoneSigns signs(skeleton.bone_count());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    signs[b] = joints[skeleton.bones[b].child_joint].z() > joints[skeleton.bones[b].parent_joint].z();
  }
  return signs;
}

std::vector<Eigen::Vector3d> RotateAboutY(const std::vector<Eigen::Vector3d>& joints, double azimuth_rad) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(azimuth_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : joints) out.push_back(r * p);
  return out;
}

}  // namespace keysketch::testing
