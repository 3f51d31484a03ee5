#include "keysketch/solve/sequence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "keysketch/solve/plausible_labeling.h"
#include "matchers.h"
#include "mocap_fixture.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::Draw;
using testing::LoadBundled;
using testing::RestLengths;

std::vector<Figure> Walk(const Skeleton& human, int count, std::vector<std::vector<Eigen::Vector3d>>* truth = nullptr) {
  std::mt19937 random(8);
  std::vector<Figure> figures;
  for (int k = 0; k < count; ++k) {
    const auto pose = testing::RandomStandingHuman(human, &random, 0.5);
    if (truth) truth->push_back(pose);
    figures.push_back(Draw(human, pose, 300));
  }
  return figures;
}

TEST(SequenceTest, EveryKeyframeIsLabeledReconstructedAndRanked) {
  const Skeleton human = LoadBundled("human");
  const std::vector<Figure> figures = Walk(human, 4);
  Result<std::vector<Keyframe>> keys = ReconstructSequence(human, figures, {"a", "b", "c", "d"}, {}, {});
  ASSERT_TRUE(keys.ok()) << keys.error();
  ASSERT_EQ(keys->size(), 4u);
  for (size_t k = 0; k < keys->size(); ++k) {
    const Keyframe& key = (*keys)[k];
    EXPECT_EQ(key.labelings.size(), 4u);
    // Drawn facing the viewer in template order: the identity labeling.
    for (int j = 0; j < human.joint_count(); ++j) EXPECT_EQ(key.labelings[key.labeling][j], j);
    EXPECT_TRUE(testing::ProjectsOnto(key.JointPositions(human), key.joints_px, key.reconstruction.scale, 1e-6));
    EXPECT_GT(key.search.valid_count, 0);
    EXPECT_EQ(key.search.flips.size(), static_cast<size_t>(human.bone_count()));
  }
}

TEST(SequenceTest, ChoicesArePinnedAndLabelsHonoured) {
  const Skeleton human = LoadBundled("human");
  const std::vector<Figure> figures = Walk(human, 2);
  Result<std::vector<Keyframe>> free = ReconstructSequence(human, figures, {"a", "b"}, {}, {});
  ASSERT_TRUE(free.ok());
  const int forearm = human.FindBone("l_forearm");
  std::vector<KeyframeChoice> choices(2);
  choices[1].pins.assign(human.bone_count(), Pin::kFree);
  choices[1].pins[forearm] = (*free)[1].search.best.signs[forearm] ? Pin::kAway : Pin::kToward;
  Labeling swapped(human.joint_count());
  for (int j = 0; j < human.joint_count(); ++j) swapped[j] = human.mirror_joint[j];
  choices[0].labeling = swapped;
  Result<std::vector<Keyframe>> chosen = ReconstructSequence(human, figures, {"a", "b"}, choices, {});
  ASSERT_TRUE(chosen.ok()) << chosen.error();
  EXPECT_EQ((*chosen)[0].labelings[(*chosen)[0].labeling], swapped);
  EXPECT_NE((*chosen)[1].search.best.signs[forearm], (*free)[1].search.best.signs[forearm]);
  // A labeling the figure does not have is refused.
  choices[0].labeling = Labeling(human.joint_count(), 0);
  Result<std::vector<Keyframe>> bad = ReconstructSequence(human, figures, {"a.json", "b.json"}, choices, {});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "a.json: the chosen labels do not match the figure's bones against template `human`");
}

// Issue 17: turning one keyframe around is one action; the keyframes after it, labeled closest to it, turn too.
// The truth is the labeling the artist would otherwise give by hand: every joint's left/right partner.
TEST(SequenceTest, TurningAKeyframeAroundCarriesOnToTheKeyframesAfterIt) {
  const Skeleton human = LoadBundled("human");
  const std::vector<Figure> figures = Walk(human, 4);
  Result<std::vector<Keyframe>> free = ReconstructSequence(human, figures, {"a", "b", "c", "d"}, {}, {});
  ASSERT_TRUE(free.ok()) << free.error();
  std::vector<KeyframeChoice> choices(4);
  choices[1].turn_around = true;
  Result<std::vector<Keyframe>> turned = ReconstructSequence(human, figures, {"a", "b", "c", "d"}, choices, {});
  ASSERT_TRUE(turned.ok()) << turned.error();
  auto labels = [](const Keyframe& key) { return key.labelings[key.labeling]; };
  EXPECT_EQ(labels((*turned)[0]), labels((*free)[0]));  // before the turn: as it was
  for (size_t k = 1; k < 4; ++k) {
    Labeling mirrored(human.joint_count());
    for (int j = 0; j < human.joint_count(); ++j) mirrored[j] = human.mirror_joint[labels((*free)[k])[j]];
    EXPECT_EQ(labels((*turned)[k]), mirrored) << "keyframe " << k;
  }
  // The same as giving keyframe 1 the mirrored labels by hand.
  std::vector<KeyframeChoice> by_hand(4);
  by_hand[1].labeling = labels((*turned)[1]);
  Result<std::vector<Keyframe>> hand = ReconstructSequence(human, figures, {"a", "b", "c", "d"}, by_hand, {});
  ASSERT_TRUE(hand.ok());
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(labels((*hand)[k]), labels((*turned)[k]));
    EXPECT_EQ((*hand)[k].search.best.signs, (*turned)[k].search.best.signs);
  }
}

// Issue 17, item 1: a keyframe's labeling follows the pose the artist left on the keyframe before, in 3D. On the
// shared motion capture (16 keyframes a clip from four views, drawn exactly, the first of each pair labeled as
// the truth), the next keyframe's labeling is chosen with and against the labeling closest in 2D to the keyframe
// before: a figure that turns or crosses its limbs between keyframes far apart in time fools the 2D closeness.
TEST(SequenceTest, AKeyframeIsLabeledAsThePoseBeforeItInThreeDimensions) {
  const Skeleton human = LoadBundled("human");
  std::string why;
  const auto clips = testing::LoadSharedMocap(human, 16, &why);
  if (clips.empty()) GTEST_SKIP() << why;
  Labeling truth(human.joint_count());
  for (int j = 0; j < human.joint_count(); ++j) truth[j] = j;
  int pairs = 0, right_3d = 0, right_2d = 0, right_plausible_2d = 0;
  const std::vector<double> lengths = RestLengths(human);
  for (const auto& clip : clips) {
    for (double azimuth : {0.0, 45.0, 90.0, 135.0}) {
      std::vector<Figure> figures;
      for (const auto& frame : clip.frames)
        figures.push_back(Draw(human, testing::RotateAboutY(frame, azimuth * M_PI / 180), 300));
      for (size_t k = 1; k < figures.size(); ++k) {
        std::vector<KeyframeChoice> choices(2);
        choices[0].labeling = truth;
        Result<std::vector<Keyframe>> keys =
            ReconstructSequence(human, {figures[k - 1], figures[k]}, {"before", "now"}, choices, {});
        ASSERT_TRUE(keys.ok()) << keys.error();
        const Keyframe& now = (*keys)[1];
        ++pairs;
        right_3d += now.labelings[now.labeling] == truth;
        const std::vector<Eigen::Vector2d> before = LabeledJoints(figures[k - 1], truth);
        right_2d += now.labelings[ChooseLabeling(human, figures[k], now.labelings, &before)] == truth;
        // As before the pose was searched first: among the labelings that keep the limits best, the closest in 2D.
        const int plausible =
            ChoosePlausibleLabeling(human, figures[k], now.labelings, &before, lengths, {ScaleMode::kRobust}, {});
        right_plausible_2d += now.labelings[plausible] == truth;
      }
    }
  }
  std::printf(
      "  %d keyframe pairs labeled right: %d following the pose before, %d closest in 2D among the most "
      "plausible, %d closest in 2D\n",
      pairs, right_3d, right_plausible_2d, right_2d);
  EXPECT_GE(right_3d, right_plausible_2d + pairs / 40);  // today 1471 against 1395 of 1680
  EXPECT_GT(right_plausible_2d, right_2d);
}

// The labelings follow the poses as drawn, not as pinned: a thumbnail click on one keyframe re-ranks the
// keyframes after it (their poses follow it) but relabels none of them, so no label the artist has seen moves.
// Side and back views of the shared motion capture, where left and right are hardest to tell.
TEST(SequenceTest, APinRelabelsNoKeyframeAfterIt) {
  const Skeleton human = LoadBundled("human");
  std::string why;
  const auto clips = testing::LoadSharedMocap(human, 6, &why);
  if (clips.empty()) GTEST_SKIP() << why;
  const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f"};
  int reposed = 0, checked = 0;
  for (size_t c = 0; c < clips.size(); c += 4) {
    for (double azimuth : {90.0, 135.0}) {
      std::vector<Figure> figures;
      for (const auto& frame : clips[c].frames)
        figures.push_back(Draw(human, testing::RotateAboutY(frame, azimuth * M_PI / 180), 300));
      Result<std::vector<Keyframe>> free = ReconstructSequence(human, figures, names, {}, {});
      ASSERT_TRUE(free.ok()) << free.error();
      for (int b = 0; b < human.bone_count(); ++b) {
        std::vector<KeyframeChoice> choices(figures.size());
        choices[1].pins.assign(human.bone_count(), Pin::kFree);
        choices[1].pins[b] = (*free)[1].search.best.signs[b] ? Pin::kAway : Pin::kToward;  // its thumbnail, clicked
        Result<std::vector<Keyframe>> pinned = ReconstructSequence(human, figures, names, choices, {});
        ASSERT_TRUE(pinned.ok()) << pinned.error();
        for (size_t k = 2; k < figures.size(); ++k) {
          EXPECT_EQ((*pinned)[k].labeling, (*free)[k].labeling) << clips[c].name << ", keyframe " << k;
          reposed += (*pinned)[k].search.best.signs != (*free)[k].search.best.signs;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(reposed, 0) << "the poses after a click follow it";
  std::printf("  %d keyframes after a click: %d posed differently, none relabeled\n", checked, reposed);
}

TEST(SequenceTest, LengthsFromARestDrawingOrTheLongestDrawnBone) {
  const Skeleton human = LoadBundled("human");
  const std::vector<Figure> figures = Walk(human, 3);
  // A rest pose drawn flat (all bones in the image plane) at 300 px/m: its lengths are the template's × 300.
  std::vector<Eigen::Vector3d> rest(human.joint_count(), Eigen::Vector3d::Zero());
  for (const Bone& b : human.bones) {
    const Eigen::Vector3d d =
        b.name.find("clavicle") != std::string::npos || b.name.find("pelvis") != std::string::npos
            ? Eigen::Vector3d(human.joint_side[b.child_joint] == Side::kLeft ? 1 : -1, 0, 0)
            : (b.name == "spine" || b.name == "neck" ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, -1, 0));
    rest[b.child_joint] = rest[b.parent_joint] + b.rest_length * d;
  }
  SequenceOptions options;
  options.lengths = LengthSource::kRestDrawing;
  options.rest_drawing = Draw(human, rest, 300);
  Result<std::vector<Keyframe>> keys = ReconstructSequence(human, figures, {"a", "b", "c"}, {}, options);
  ASSERT_TRUE(keys.ok()) << keys.error();
  for (const Keyframe& key : *keys) {
    EXPECT_EQ(key.reconstruction.scale, 1.0);
    // The drawn poses used the template's lengths at 300 px/m, so the rest drawing gives them back exactly.
    EXPECT_TRUE(testing::PreservesBoneLengths(
        human, key.JointPositions(human),
        [&] {
          std::vector<double> l = RestLengths(human);
          for (double& x : l) x *= 300;
          return l;
        }(),
        1e-6));
  }
  options = {};
  options.lengths = LengthSource::kLongestDrawn;
  keys = ReconstructSequence(human, figures, {"a", "b", "c"}, {}, options);
  ASSERT_TRUE(keys.ok());
  for (int b = 0; b < human.bone_count(); ++b) {
    double longest = 0;
    for (const Keyframe& key : *keys) {
      longest = std::max(
          longest, (key.joints_px[human.bones[b].child_joint] - key.joints_px[human.bones[b].parent_joint]).norm());
    }
    EXPECT_NEAR((*keys)[0].reconstruction.length[b], longest, 1e-9);
  }
}

TEST(SequenceTest, TemplateWithoutLengthsNeedsDrawnLengths) {
  RawTemplate raw = testing::Centipede(7);
  for (RawBone& b : raw.bones) b.length.reset();
  const Skeleton s = testing::Build(raw);
  std::mt19937 random(1);
  std::vector<double> ones(s.bone_count(), 0.3);
  const Figure f = Draw(s, testing::RandomPose(s, ones, &random, 0.5), 300);
  Result<std::vector<Keyframe>> keys = ReconstructSequence(s, {f}, {"f"}, {}, {});
  ASSERT_FALSE(keys.ok());
  EXPECT_NE(keys.error().find("has no bone lengths"), std::string::npos) << keys.error();
  SequenceOptions longest;
  longest.lengths = LengthSource::kLongestDrawn;
  EXPECT_TRUE(ReconstructSequence(s, {f}, {"f"}, {}, longest).ok());
}

}  // namespace
}  // namespace keysketch
