#include "keysketch/animate/rotations_from_positions.h"

#include <gtest/gtest.h>

#include <random>

#include "export_matchers.h"
#include "keysketch/animate/animation.h"
#include "mocap_fixture.h"
#include "synthetic.h"

namespace keysketch::animate {
namespace {

using testing::AngleBetween;
using testing::SamePoints;

std::vector<Eigen::Vector3d> RestJoints(const Skeleton& s) {
  std::vector<Eigen::Vector3d> p(s.joint_count(), Eigen::Vector3d(0.3, 1.0, -0.2));
  for (const Bone& b : s.bones) {
    p[b.child_joint] = p[b.parent_joint] + b.rest_length * s.rest_pose.direction[s.FindBone(b.name)];
  }
  return p;
}

TEST(RestPoseTest, BundledTemplatesHaveOne) {
  for (const char* name : {"human", "quadruped"}) {
    const Skeleton s = testing::LoadBundled(name);
    ASSERT_TRUE(s.has_rest_pose) << name;
    for (int b = 0; b < s.bone_count(); ++b) EXPECT_NEAR(s.rest_pose.direction[b].norm(), 1, 1e-12);
  }
}

TEST(RotationsFromPositionsTest, RestPoseTurnsNothing) {
  for (const char* name : {"human", "quadruped"}) {
    const Skeleton s = testing::LoadBundled(name);
    const AnimationPose pose = RotationsFromPositions(s, RestJoints(s));
    EXPECT_LT(AngleBetween(pose.root_rotation, Eigen::Quaterniond::Identity()), 1e-9) << name;
    for (int b = 0; b < s.bone_count(); ++b) {
      EXPECT_LT(AngleBetween(pose.bone_rotation[b], Eigen::Quaterniond::Identity()), 1e-9) << s.bones[b].name;
    }
  }
}

TEST(RotationsFromPositionsTest, ForwardKinematicsGivesThePositionsBack) {
  std::mt19937 random(3);
  const Skeleton human = testing::LoadBundled("human");
  const Skeleton quadruped = testing::LoadBundled("quadruped");
  for (int trial = 0; trial < 200; ++trial) {
    const auto joints = testing::RandomStandingHuman(human, &random, 2.5);
    EXPECT_TRUE(SamePoints(JointPositions(human, RotationsFromPositions(human, joints)), joints, 1e-12));
    const auto any = testing::RandomPose(quadruped, testing::RestLengths(quadruped), &random, M_PI);
    EXPECT_TRUE(SamePoints(JointPositions(quadruped, RotationsFromPositions(quadruped, any)), any, 1e-12));
  }
}

TEST(RotationsFromPositionsTest, ZeroLengthBoneKeepsItsCarriedDirection) {
  const Skeleton s = testing::LoadBundled("human");
  std::vector<Eigen::Vector3d> joints = RestJoints(s);
  joints[s.FindJoint("l_wrist")] = joints[s.FindJoint("l_elbow")];
  const AnimationPose pose = RotationsFromPositions(s, joints);
  EXPECT_TRUE(SamePoints(JointPositions(s, pose), joints, 1e-12));
  EXPECT_EQ(pose.bone_length[s.FindBone("l_forearm")], 0);
}

// The elbow's and the knee's local rotation is about the bend-plane normal only: the hinge turns, the long bone
// above it carries the twist.
TEST(RotationsFromPositionsTest, HingesTurnAboutTheBendPlaneNormal) {
  std::mt19937 random(5);
  const Skeleton s = testing::LoadBundled("human");
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto joints = testing::RandomStandingHuman(s, &random, 2.0);
    const AnimationPose pose = RotationsFromPositions(s, joints);
    const std::vector<Eigen::Quaterniond> world = WorldRotations(s, pose);
    for (const char* name : {"l_forearm", "r_forearm", "l_shin", "r_shin"}) {
      const int c = s.FindBone(name);
      const int p = s.bones[c].parent_bone;
      const Eigen::Vector3d dp = joints[s.bones[p].child_joint] - joints[s.bones[p].parent_joint];
      const Eigen::Vector3d dc = joints[s.bones[c].child_joint] - joints[s.bones[c].parent_joint];
      const double bend = std::atan2(dp.cross(dc).norm(), dp.dot(dc));
      if (bend < kBendPlaneFull || bend > M_PI - 0.1) continue;
      const Eigen::AngleAxisd local(pose.bone_rotation[c]);
      const Eigen::Vector3d axis_world = world[p] * local.axis();
      const Eigen::Vector3d normal = dp.cross(dc).normalized();
      EXPECT_GT(std::abs(axis_world.dot(normal)), 1 - 1e-9) << name << " trial " << trial;
      EXPECT_NEAR(local.angle(), bend, 1e-9) << name;
      // The rest bend axis, carried by the parent bone, is the normal: no twist hides in the hinge.
      EXPECT_GT(std::abs((world[p] * s.rest_pose.bend_axis[c]).dot(normal)), 1 - 1e-9) << name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
}

// The torso: the spine's x axis follows the shoulder line, the root's the hip line.
TEST(RotationsFromPositionsTest, TorsoTwistFollowsTheShoulderAndHipLines) {
  std::mt19937 random(9);
  const Skeleton s = testing::LoadBundled("human");
  for (int trial = 0; trial < 100; ++trial) {
    const auto joints = testing::RandomStandingHuman(s, &random, 1.0);
    const AnimationPose pose = RotationsFromPositions(s, joints);
    const std::vector<Eigen::Quaterniond> world = WorldRotations(s, pose);
    auto line = [&](const char* from, const char* to) {
      return Eigen::Vector3d(joints[s.FindJoint(to)] - joints[s.FindJoint(from)]);
    };
    const Eigen::Vector3d spine = line("pelvis", "neck").normalized();
    Eigen::Vector3d shoulders = line("r_shoulder", "l_shoulder");
    shoulders = (shoulders - shoulders.dot(spine) * spine).normalized();
    Eigen::Vector3d hips = line("r_hip", "l_hip");
    hips = (hips - hips.dot(spine) * spine).normalized();
    EXPECT_GT((world[s.FindBone("spine")] * Eigen::Vector3d::UnitX()).dot(shoulders), 1 - 1e-9);
    EXPECT_GT((pose.root_rotation * Eigen::Vector3d::UnitX()).dot(hips), 1 - 1e-9);
  }
}

// Real motion, frame to frame: no joint's rotation jumps (a flip of the twist convention would turn a bone by
// up to 180° while its direction barely moves).
TEST(RotationsFromPositionsTest, NoFlipsOnRealMotion) {
  const Skeleton s = testing::LoadBundled("human");
  std::string why;
  const auto clips = testing::LoadSharedMocap(s, 240, &why);
  if (clips.empty()) GTEST_SKIP() << why;
  double worst_jump = 0;
  std::string worst;
  for (const auto& clip : clips) {
    std::vector<AnimationPose> poses;
    for (const auto& frame : clip.frames) poses.push_back(RotationsFromPositions(s, frame));
    for (size_t f = 1; f < poses.size(); ++f) {
      const auto& a = clip.frames[f - 1];
      const auto& b = clip.frames[f];
      // How far any bone's direction moved between the two frames.
      double moved = 0;
      for (const Bone& bone : s.bones) {
        const Eigen::Vector3d da = (a[bone.child_joint] - a[bone.parent_joint]).normalized();
        const Eigen::Vector3d db = (b[bone.child_joint] - b[bone.parent_joint]).normalized();
        moved = std::max(moved, std::acos(std::clamp(da.dot(db), -1.0, 1.0)));
      }
      const auto wa = WorldRotations(s, poses[f - 1]), wb = WorldRotations(s, poses[f]);
      for (int bone = 0; bone < s.bone_count(); ++bone) {
        const double jump = AngleBetween(wa[bone], wb[bone]);
        if (moved < 0.2 && jump > worst_jump) {
          worst_jump = jump;
          worst = clip.name + " frame " + std::to_string(f) + " bone " + s.bones[bone].name;
        }
      }
    }
  }
  // Frames where no bone moves more than 11°: no rotation may turn more than 60°.
  EXPECT_LT(worst_jump, 60 * M_PI / 180) << worst;
  std::printf("largest frame-to-frame turn where no bone moved over 11 degrees: %.1f degrees (%s)\n",
              worst_jump * 180 / M_PI, worst.c_str());
}

}  // namespace
}  // namespace keysketch::animate
