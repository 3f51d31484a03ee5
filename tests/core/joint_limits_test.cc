// Joint limits against angles worked out by hand on a figure standing upright, facing the viewer.
#include "keysketch/core/joint_limits.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "synthetic.h"

namespace keysketch {
namespace {

constexpr double kDeg = M_PI / 180;

class JointLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    human_ = testing::LoadBundled("human");
    // Standing: spine up, clavicles and pelvis bones level, arms and legs straight down.
    auto set = [&](const char* bone, Eigen::Vector3d v) { vectors_[human_.FindBone(bone)] = v; };
    vectors_.assign(human_.bone_count(), Eigen::Vector3d::Zero());
    set("spine", {0, 0.5, 0});
    set("neck", {0, 0.2, 0});
    set("l_clavicle", {0.19, 0, 0});
    set("r_clavicle", {-0.19, 0, 0});
    set("l_pelvis", {0.09, -0.01, 0});
    set("r_pelvis", {-0.09, -0.01, 0});
    for (const char* b : {"l_upper_arm", "r_upper_arm", "l_forearm", "r_forearm"}) set(b, {0, -0.3, 0});
    for (const char* b : {"l_thigh", "r_thigh", "l_shin", "r_shin"}) set(b, {0, -0.43, 0});
  }

  // Violation in degrees of the limit named `name`, with no tolerance.
  double Violation(const std::string& name) const {
    for (const JointLimit& l : human_.limits) {
      if (l.name == name) return EvaluateLimit(human_, l, vectors_, {}).violation / kDeg;
    }
    ADD_FAILURE() << "no limit " << name;
    return -1;
  }

  // Turns a bone about `axis` (world) by `degrees`.
  void Turn(const char* bone, const Eigen::Vector3d& axis, double degrees) {
    Eigen::Vector3d& v = vectors_[human_.FindBone(bone)];
    v = Eigen::AngleAxisd(degrees * kDeg, axis.normalized()) * v;
  }

  Skeleton human_;
  std::vector<Eigen::Vector3d> vectors_;
};

TEST_F(JointLimitsTest, StandingIsWithinEveryLimit) {
  for (const JointLimit& l : human_.limits) {
    EXPECT_EQ(EvaluateLimit(human_, l, vectors_, {}).violation, 0) << l.name;
  }
}

TEST_F(JointLimitsTest, KneeBendsBackwardsNotForwards) {
  Turn("l_shin", Eigen::Vector3d::UnitX(), 90);  // about +x, −y turns to −z: the shin swings backwards
  EXPECT_LT(vectors_[human_.FindBone("l_shin")].z(), 0);
  EXPECT_EQ(Violation("l_shin knee hinge"), 0);
  Turn("l_shin", Eigen::Vector3d::UnitX(), 60);  // 150 > 135
  EXPECT_NEAR(Violation("l_shin knee hinge"), 15, 1e-6);
  SetUp();
  Turn("r_shin", Eigen::Vector3d::UnitX(), -30);  // forwards 30: hyperextension beyond 10
  EXPECT_NEAR(Violation("r_shin knee hinge"), 20, 1e-6);
}

TEST_F(JointLimitsTest, ElbowLimitsOnlyTheAmountOfBend) {
  Turn("l_forearm", Eigen::Vector3d::UnitX(), 140);
  EXPECT_EQ(Violation("l_forearm elbow hinge"), 0);
  Turn("l_forearm", Eigen::Vector3d::UnitZ(), 0);
  SetUp();
  Turn("l_forearm", Eigen::Vector3d(1, 0, 1), 160);  // any direction, 160 > 150
  EXPECT_NEAR(Violation("l_forearm elbow hinge"), 10, 1e-6);
}

TEST_F(JointLimitsTest, ShoulderExtensionBeyondItsRangeIsCulled) {
  // Straight back and horizontal is extension 90 in the sagittal plane (polar 90), where 60 is the limit.
  Turn("l_upper_arm", Eigen::Vector3d::UnitX(), 90);  // −y → −z: backwards, horizontal
  EXPECT_NEAR(Violation("l_upper_arm shoulder swing"), 30, 1e-6);
  SetUp();
  Turn("l_upper_arm", Eigen::Vector3d::UnitX(), 55);  // extension 55: fine
  EXPECT_EQ(Violation("l_upper_arm shoulder swing"), 0);
  SetUp();
  // Out to the side and 30 behind the frontal plane (horizontal abduction 30 < 45): fine; 70 behind is not.
  Turn("l_upper_arm", Eigen::Vector3d::UnitZ(), 90);
  Turn("l_upper_arm", Eigen::Vector3d::UnitY(), 30);
  EXPECT_EQ(Violation("l_upper_arm shoulder swing"), 0);
  Turn("l_upper_arm", Eigen::Vector3d::UnitY(), 40);
  EXPECT_GT(Violation("l_upper_arm shoulder swing"), 5);
  SetUp();
  Turn("l_upper_arm", Eigen::Vector3d::UnitX(), -190);  // raised overhead, 10 past vertical: fine
  EXPECT_EQ(Violation("l_upper_arm shoulder swing"), 0);
  SetUp();
  Turn("l_upper_arm", Eigen::Vector3d::UnitX(), -90);  // forwards, horizontal: flexion 90
  EXPECT_EQ(Violation("l_upper_arm shoulder swing"), 0);
  SetUp();
  Turn("r_upper_arm", Eigen::Vector3d::UnitZ(), -90);  // the right arm out to its side (−x): abduction 90
  EXPECT_EQ(Violation("r_upper_arm shoulder swing"), 0);
  Turn("r_upper_arm", Eigen::Vector3d::UnitZ(), 0);
}

TEST_F(JointLimitsTest, ShoulderSwingIsMirroredForTheRightArm) {
  // Raised sideways 90 towards its own side is fine for either arm; towards the other side (across the body,
  // horizontal) is adduction 90, past the 45 allowed.
  Turn("l_upper_arm", Eigen::Vector3d::UnitZ(), 90);   // −y → +x: the left arm out to the left
  Turn("r_upper_arm", Eigen::Vector3d::UnitZ(), -90);  // −y → −x: the right arm out to the right
  EXPECT_EQ(Violation("l_upper_arm shoulder swing"), 0);
  EXPECT_EQ(Violation("r_upper_arm shoulder swing"), 0);
  SetUp();
  Turn("l_upper_arm", Eigen::Vector3d::UnitZ(), -90);
  Turn("r_upper_arm", Eigen::Vector3d::UnitZ(), 90);
  const double left = Violation("l_upper_arm shoulder swing"), right = Violation("r_upper_arm shoulder swing");
  EXPECT_GT(left, 0);
  EXPECT_NEAR(left, right, 1e-9);
}

TEST_F(JointLimitsTest, TorsoTwistBetweenShoulderAndHipLines) {
  Turn("l_clavicle", Eigen::Vector3d::UnitY(), 40);
  Turn("r_clavicle", Eigen::Vector3d::UnitY(), 40);
  EXPECT_EQ(Violation("torso twist"), 0);
  Turn("l_clavicle", Eigen::Vector3d::UnitY(), 10);
  Turn("r_clavicle", Eigen::Vector3d::UnitY(), 10);
  EXPECT_NEAR(Violation("torso twist"), 5, 1e-6);
}

TEST_F(JointLimitsTest, SpineLateralBendAgainstTheHipLine) {
  vectors_[human_.FindBone("l_pelvis")] = {0.09, 0, 0};
  vectors_[human_.FindBone("r_pelvis")] = {-0.09, 0, 0};
  Turn("spine", Eigen::Vector3d::UnitZ(), 30);
  EXPECT_EQ(Violation("spine lateral bend angle"), 0);
  Turn("spine", Eigen::Vector3d::UnitZ(), 10);  // 40 > 35
  EXPECT_NEAR(Violation("spine lateral bend angle"), 5, 1e-6);
}

TEST_F(JointLimitsTest, DrawingErrorWidensLimitsMostForShortForeshortenedBones) {
  const double e = 0.01;
  const double long_in_plane = DirectionUncertainty({0.43, 0, 0.0}, e);
  const double long_foreshortened = DirectionUncertainty({0.1, 0, 0.418}, e);
  const double short_foreshortened = DirectionUncertainty({0.02, 0, 0.08}, e);
  EXPECT_LT(long_foreshortened, short_foreshortened);
  EXPECT_GT(long_in_plane, 0);
  EXPECT_EQ(DirectionUncertainty({0.005, 0, 0}, e), M_PI / 2);  // shorter than the error: anything goes
  EXPECT_EQ(DirectionUncertainty({0.3, 0, 0.1}, 0), 0);
  // A limit just broken by 2 degrees is forgiven once the drawing may be off.
  Turn("l_shin", Eigen::Vector3d::UnitX(), 137);
  const JointLimit* knee = nullptr;
  for (const JointLimit& l : human_.limits) knee = l.name == "l_shin knee hinge" ? &l : knee;
  ASSERT_NE(knee, nullptr);
  EXPECT_NEAR(EvaluateLimit(human_, *knee, vectors_, {}).violation / kDeg, 2, 1e-6);
  EXPECT_EQ(EvaluateLimit(human_, *knee, vectors_, {0.02, 0}).violation, 0);
  EXPECT_EQ(EvaluateLimit(human_, *knee, vectors_, {0, 3 * kDeg}).violation, 0);
}

TEST_F(JointLimitsTest, PreferenceIsHighestAtThePreferredAngle) {
  const JointLimit* elbow = nullptr;
  for (const JointLimit& l : human_.limits) elbow = l.name == "l_forearm elbow hinge" ? &l : elbow;
  ASSERT_NE(elbow, nullptr);
  Turn("l_forearm", Eigen::Vector3d::UnitX(), 75);  // the midpoint of 0..150
  EXPECT_NEAR(EvaluateLimit(human_, *elbow, vectors_, {}).preference, 1.0, 1e-9);
  Turn("l_forearm", Eigen::Vector3d::UnitX(), -75);  // straight: at the limit
  EXPECT_NEAR(EvaluateLimit(human_, *elbow, vectors_, {}).preference, 0.5, 1e-9);
}

TEST_F(JointLimitsTest, BalancePenalisesLeaningBackOnly) {
  EXPECT_EQ(EvaluateBalance(human_.balance, vectors_), 1.0);
  Turn("spine", Eigen::Vector3d::UnitX(), 30);  // +y → +z: the head comes forward (towards the viewer)
  EXPECT_EQ(EvaluateBalance(human_.balance, vectors_), 1.0);
  Turn("spine", Eigen::Vector3d::UnitX(), -60);  // 30 back
  EXPECT_LT(EvaluateBalance(human_.balance, vectors_), 1.0);
  EXPECT_GE(EvaluateBalance(human_.balance, vectors_), 0.5);
}

}  // namespace
}  // namespace keysketch
