// The `stick` template's limits are `human`'s carried over to a figure without collar bones and hip joints. This
// checks the carry-over against its source: poses sampled under `human`'s limits alone (sequential rejection from
// uniform directions, so every pose `human` allows can be drawn) must all keep `stick`'s limits, and each of
// `stick`'s ranges must not reach far beyond what `human` allows (a limit that admits everything is no limit).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "keysketch/core/joint_limits.h"
#include "synthetic.h"

namespace keysketch {
namespace {

constexpr double kDeg = M_PI / 180;

Eigen::Vector3d UniformDirection(std::mt19937* random) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d[i] = normal(*random);  // in sequence: argument order is unspecified
  return d.normalized();
}

// A pose keeping every one of `skeleton`'s limits exactly (no drawing tolerance): bones are drawn in order, each
// redrawn until the limits it completes hold. Joint positions, template units.
std::vector<Eigen::Vector3d> SamplePose(const Skeleton& skeleton, std::mt19937* random) {
  std::vector<std::vector<int>> completed_by(skeleton.bone_count());
  for (size_t l = 0; l < skeleton.limits.size(); ++l) {
    const std::vector<int> scope = LimitScope(skeleton, skeleton.limits[l]);
    completed_by[scope.back()].push_back(static_cast<int>(l));
  }
  const LimitTolerance exact;
  for (;;) {
    std::vector<Eigen::Vector3d> bones(skeleton.bone_count(), Eigen::Vector3d::Zero());
    bool stuck = false;
    for (int b = 0; b < skeleton.bone_count() && !stuck; ++b) {
      int tries = 0;
      for (;; ++tries) {
        if (tries == 5000) {
          stuck = true;
          break;
        }
        bones[b] = skeleton.bones[b].rest_length * UniformDirection(random);
        bool kept = true;
        for (int l : completed_by[b]) {
          kept = kept && EvaluateLimit(skeleton, skeleton.limits[l], bones, exact).violation == 0;
        }
        if (kept) break;
      }
    }
    if (stuck) continue;
    std::vector<Eigen::Vector3d> joints(skeleton.joint_count(), Eigen::Vector3d::Zero());
    for (const Bone& bone : skeleton.bones)
      joints[bone.child_joint] = joints[bone.parent_joint] + bones[&bone - skeleton.bones.data()];
    return joints;
  }
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// What a limit of `stick` measures (radians): an angle limit's angle, a hinge's unsigned flexion.
double Measure(const Skeleton& stick, const JointLimit& limit, const std::vector<Eigen::Vector3d>& bones) {
  if (limit.type == LimitType::kAngle)
    return AngleBetween(VectorOf(limit.angle.a, bones), VectorOf(limit.angle.b, bones));
  EXPECT_EQ(limit.type, LimitType::kHinge) << limit.name;
  EXPECT_LT(limit.hinge.frame, 0) << limit.name << ": the stick figure's frames do not fix a bend axis";
  return AngleBetween(bones[stick.bones[limit.hinge.bone].parent_bone], bones[limit.hinge.bone]);
}

TEST(StickTemplate, KeepsEveryPoseHumansLimitsAllowAndLittleMore) {
  const Skeleton human = testing::LoadBundled("human");
  const Skeleton stick = testing::LoadBundled("stick");
  std::vector<int> joint_in_human;
  for (const std::string& name : stick.joint_names) {
    joint_in_human.push_back(human.FindJoint(name));
    ASSERT_GE(joint_in_human.back(), 0) << "stick joint " << name << " is not one of human's";
  }
  std::mt19937 random(20261218);
  const int samples = 1000;
  std::vector<double> lowest(stick.limits.size(), 1e9), highest(stick.limits.size(), -1e9);
  const LimitTolerance exact;
  for (int s = 0; s < samples; ++s) {
    const std::vector<Eigen::Vector3d> joints = SamplePose(human, &random);
    std::vector<Eigen::Vector3d> bones;
    for (const Bone& bone : stick.bones) {
      bones.push_back(joints[joint_in_human[bone.child_joint]] - joints[joint_in_human[bone.parent_joint]]);
    }
    for (size_t l = 0; l < stick.limits.size(); ++l) {
      const double angle = Measure(stick, stick.limits[l], bones);
      lowest[l] = std::min(lowest[l], angle);
      highest[l] = std::max(highest[l], angle);
      ASSERT_EQ(EvaluateLimit(stick, stick.limits[l], bones, exact).violation, 0)
          << stick.limits[l].name << " culls a pose human allows: " << angle / kDeg << " degrees (sample " << s << ")";
    }
  }
  for (size_t l = 0; l < stick.limits.size(); ++l) {
    const JointLimit& limit = stick.limits[l];
    const double min = limit.type == LimitType::kAngle ? limit.angle.min : limit.hinge.min;
    const double max = limit.type == LimitType::kAngle ? limit.angle.max : limit.hinge.max;
    std::printf("%-24s human allows %6.1f..%6.1f   stick keeps %6.1f..%6.1f degrees\n", limit.name.c_str(),
                lowest[l] / kDeg, highest[l] / kDeg, min / kDeg, max / kDeg);
    // Sampling finds the extremes from inside, so a range reaches past what was seen: the knee's bound is 135
    // degrees plus the turn of the thigh against the line pelvis to knee, asin(0.09 / 0.43) = 12, where 1000 samples
    // reach 140. 15 is that, rounded to the nearest 5.
    EXPECT_LT(lowest[l] - min, 15 * kDeg) << limit.name << ": its minimum is far below anything human allows";
    EXPECT_LT(max - highest[l], 15 * kDeg) << limit.name << ": its maximum is far above anything human allows";
  }
}

}  // namespace
}  // namespace keysketch
