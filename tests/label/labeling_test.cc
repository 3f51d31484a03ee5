#include "keysketch/label/labeling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "keysketch/solve/pose_search.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::Draw;
using testing::LoadBundled;
using testing::RestLengths;

// A figure of the human template facing the viewer: left joints at +X.
std::vector<Eigen::Vector3d> FacingPose(const Skeleton& human) {
  std::mt19937 random(3);
  return testing::RandomStandingHuman(human, &random, 0.35);
}

// Shuffles a figure's joints; returns the figure and, per new index, the template joint it shows.
std::pair<Figure, Labeling> Shuffled(const Figure& f, std::mt19937* random) {
  const int n = static_cast<int>(f.joints_px.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), *random);  // order[new] = old
  std::vector<int> new_of_old(n);
  Figure g;
  for (int i = 0; i < n; ++i) {
    g.joints_px.push_back(f.joints_px[order[i]]);
    new_of_old[order[i]] = i;
  }
  for (auto [a, b] : f.bones) g.bones.emplace_back(new_of_old[b], new_of_old[a]);
  std::shuffle(g.bones.begin(), g.bones.end(), *random);
  return {g, Labeling(order.begin(), order.end())};
}

TEST(LabelingTest, HumanHasFourLabelings) {
  const Skeleton human = LoadBundled("human");
  const Figure f = Draw(human, FacingPose(human), 300);
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, f, "figure");
  ASSERT_TRUE(labelings.ok()) << labelings.error();
  ASSERT_EQ(labelings->size(), 4u);  // left/right arms × left/right legs
  // Each is an isomorphism: it maps every drawn bone onto a template bone.
  for (const Labeling& l : *labelings) {
    for (auto [a, b] : f.bones) {
      const bool is_bone = std::any_of(human.bones.begin(), human.bones.end(), [&](const Bone& bone) {
        return (bone.parent_joint == l[a] && bone.child_joint == l[b]) ||
               (bone.parent_joint == l[b] && bone.child_joint == l[a]);
      });
      EXPECT_TRUE(is_bone);
    }
  }
}

TEST(LabelingTest, ShuffledFacingFigureGetsTheRightLabels) {
  const Skeleton human = LoadBundled("human");
  std::mt19937 random(5);
  const Figure f = Draw(human, FacingPose(human), 300);
  for (int trial = 0; trial < 20; ++trial) {
    auto [g, truth] = Shuffled(f, &random);
    Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, g, "figure");
    ASSERT_TRUE(labelings.ok());
    EXPECT_EQ((*labelings)[ChooseLabeling(human, g, *labelings, nullptr)], truth);
  }
}

TEST(LabelingTest, MirroredFigureIsTakenAsFacingTheViewer) {
  // Mirrored left to right, the figure's left joints are on the image's left: facing the viewer, they must be
  // labeled as its right side.
  const Skeleton human = LoadBundled("human");
  Figure f = Draw(human, FacingPose(human), 300);
  for (auto& p : f.joints_px) p.x() = 1000 - p.x();
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, f, "figure");
  ASSERT_TRUE(labelings.ok());
  const Labeling& chosen = (*labelings)[ChooseLabeling(human, f, *labelings, nullptr)];
  for (int j = 0; j < human.joint_count(); ++j) EXPECT_EQ(chosen[j], human.mirror_joint[j]);
}

TEST(LabelingTest, FollowsThePreviousKeyframe) {
  // A figure seen from behind: facing the viewer would swap it; the previous keyframe (a little earlier in the
  // same motion) keeps it right.
  const Skeleton human = LoadBundled("human");
  const std::vector<Eigen::Vector3d> pose = testing::RotateAboutY(FacingPose(human), M_PI);
  std::vector<Eigen::Vector3d> earlier = pose;
  for (auto& p : earlier) p += Eigen::Vector3d(0.2, 0, 0);  // moved across the page
  earlier[human.FindJoint("l_wrist")] += Eigen::Vector3d(0.03, 0.05, 0);
  const Figure before = Draw(human, earlier, 300);
  std::mt19937 random(9);
  auto [now, truth] = Shuffled(Draw(human, pose, 300), &random);
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, now, "figure");
  ASSERT_TRUE(labelings.ok());
  EXPECT_NE((*labelings)[ChooseLabeling(human, now, *labelings, nullptr)], truth);
  EXPECT_EQ((*labelings)[ChooseLabeling(human, now, *labelings, &before.joints_px)], truth);
}

TEST(LabelingTest, CyclingNearAJointChangesOnlyThatLimbPair) {
  const Skeleton human = LoadBundled("human");
  const Figure f = Draw(human, FacingPose(human), 300);
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, f, "figure");
  ASSERT_TRUE(labelings.ok());
  const int start = ChooseLabeling(human, f, *labelings, nullptr);
  const int elbow = human.FindJoint("l_elbow");  // figure joint index = template index (identity drawing)
  const int next = NextLabelingNear(*labelings, start, elbow);
  ASSERT_NE(next, start);
  const Labeling& a = (*labelings)[start];
  const Labeling& b = (*labelings)[next];
  EXPECT_EQ(b[elbow], human.FindJoint("r_elbow"));
  for (const char* leg : {"l_hip", "l_knee", "l_ankle", "r_hip", "r_knee", "r_ankle"}) {
    EXPECT_EQ(a[human.FindJoint(leg)], b[human.FindJoint(leg)]) << leg;  // the legs stay
  }
  // Twice near the same joint comes back; near a leg, then an arm, visits all four.
  EXPECT_EQ(NextLabelingNear(*labelings, next, elbow), start);
  const int legs = NextLabelingNear(*labelings, start, human.FindJoint("r_knee"));
  const int both = NextLabelingNear(*labelings, legs, elbow);
  std::vector<int> seen{start, next, legs, both};
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::unique(seen.begin(), seen.end()) - seen.begin(), 4);
  // A joint no labeling moves (the pelvis) stays.
  EXPECT_EQ(NextLabelingNear(*labelings, start, human.FindJoint("pelvis")), start);
}

TEST(LabelingTest, WrongJointCountAndWrongShapeAreExplained) {
  const Skeleton human = LoadBundled("human");
  Figure f = Draw(human, FacingPose(human), 300);
  Figure fewer = f;
  fewer.joints_px.pop_back();
  fewer.bones.pop_back();
  Result<std::vector<Labeling>> r = EnumerateLabelings(human, fewer, "a.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "a.json: found 14 joints, template `human` has 15");
  // Same counts, different tree: the right wrist hangs off the left wrist.
  Figure wrong = f;
  for (auto& [a, b] : wrong.bones) {
    if (b == human.FindJoint("r_wrist")) a = human.FindJoint("l_wrist");
  }
  r = EnumerateLabelings(human, wrong, "b.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("b.json: its bones do not match template `human`"), std::string::npos) << r.error();
}

TEST(LabelingTest, QuadrupedTellsHeadFromTail) {
  const Skeleton dog = LoadBundled("quadruped");
  std::mt19937 random(2);
  const Figure f = Draw(dog, testing::RandomPose(dog, RestLengths(dog), &random, 0.4), 300);
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(dog, f, "dog");
  ASSERT_TRUE(labelings.ok()) << labelings.error();
  EXPECT_EQ(labelings->size(), 4u);  // front pair × hind pair; withers and pelvis never swap
}

}  // namespace
}  // namespace keysketch

namespace keysketch {
namespace {

// The other side's joint name: l_elbow ↔ r_elbow; a centre joint is itself.
std::string OtherSide(const std::string& name) {
  if (name.rfind("l_", 0) == 0) return "r_" + name.substr(2);
  if (name.rfind("r_", 0) == 0) return "l_" + name.substr(2);
  return name;
}

TEST(LabelingTest, TurningAroundSwapsEveryJointWithItsPartner) {
  for (const char* name : {"human", "stick", "quadruped"}) {
    SCOPED_TRACE(name);
    const Skeleton s = LoadBundled(name);
    std::mt19937 random(9);
    const Figure f = Draw(s, testing::RandomPose(s, RestLengths(s), &random, 1.0), 300);
    Result<std::vector<Labeling>> labelings = EnumerateLabelings(s, f, "figure");
    ASSERT_TRUE(labelings.ok()) << labelings.error();
    for (int current = 0; current < static_cast<int>(labelings->size()); ++current) {
      const int turned = TurnedAroundIndex(s, *labelings, current);
      ASSERT_GE(turned, 0);
      ASSERT_NE(turned, current);
      for (size_t j = 0; j < f.joints_px.size(); ++j) {
        EXPECT_EQ(s.joint_names[(*labelings)[turned][j]], OtherSide(s.joint_names[(*labelings)[current][j]]));
      }
      EXPECT_EQ(TurnedAroundIndex(s, *labelings, turned), current) << "turning around twice is no turn";
    }
  }
}

TEST(LabelingTest, TurningAroundMovesEachPinToThePartnerBonePointingTheOtherWay) {
  const Skeleton human = LoadBundled("human");
  BonePins pins(human.bone_count(), Pin::kFree);
  pins[human.FindBone("l_thigh")] = Pin::kToward;
  pins[human.FindBone("spine")] = Pin::kAway;
  const BonePins turned = TurnedAroundPins(human, pins);
  EXPECT_EQ(turned[human.FindBone("r_thigh")], Pin::kAway);
  EXPECT_EQ(turned[human.FindBone("l_thigh")], Pin::kFree);
  EXPECT_EQ(turned[human.FindBone("spine")], Pin::kToward);
  EXPECT_EQ(TurnedAroundPins(human, turned), pins);
  EXPECT_TRUE(TurnedAroundPins(human, {}).empty());
}

}  // namespace
}  // namespace keysketch
