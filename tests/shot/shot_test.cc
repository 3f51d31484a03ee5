// The shot recomputes only what an edit invalidates, and what it gives then is what a fresh shot gives for the
// same project.
#include "keysketch/shot/shot.h"

#include <gtest/gtest.h>

#include <random>

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/project_file.h"

namespace keysketch {
namespace {

io::Project Example() {
  Result<io::Project> p =
      io::ReadProject(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks.keysketch", KEYSKETCH_TEMPLATE_DIR);
  EXPECT_TRUE(p.ok()) << p.error();
  return *p;
}

std::unique_ptr<Shot> NewShot() {
  Result<std::unique_ptr<Shot>> shot = Shot::Create("human", KEYSKETCH_TEMPLATE_DIR);
  EXPECT_TRUE(shot.ok()) << shot.error();
  return std::move(*shot);
}

// `tolerance`: template units (metres); 0 asks for the same joints to the last bit.
void ExpectSame(const ShotResult& a, const ShotResult& b, double tolerance) {
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t k = 0; k < a.keyframes.size(); ++k) {
    const KeyframeResult &x = a.keyframes[k], &y = b.keyframes[k];
    ASSERT_EQ(x.posed, y.posed) << "keyframe " << k;
    EXPECT_EQ(x.problem, y.problem);
    if (!x.posed) continue;
    EXPECT_EQ(x.keyframe.labeling, y.keyframe.labeling);
    EXPECT_EQ(x.keyframe.search.best.signs, y.keyframe.search.best.signs) << "keyframe " << k;
    EXPECT_EQ(x.keyframe.search.valid_count, y.keyframe.search.valid_count);
    ASSERT_EQ(x.keyframe.search.flips.size(), y.keyframe.search.flips.size());
    for (size_t f = 0; f < x.keyframe.search.flips.size(); ++f) {
      EXPECT_EQ(x.keyframe.search.flips[f].pose.signs, y.keyframe.search.flips[f].pose.signs);
    }
    for (size_t j = 0; j < x.optimized.size(); ++j) {
      EXPECT_LE((x.chosen[j] - y.chosen[j]).norm(), 1e-12);
      EXPECT_LE((x.optimized[j] - y.optimized[j]).norm(), tolerance) << "keyframe " << k << " joint " << j;
    }
  }
  EXPECT_EQ(a.animation.has_value(), b.animation.has_value());
}

TEST(Shot, EachEditRecomputesOnlyWhatItInvalidates) {
  std::unique_ptr<Shot> shot = NewShot();
  io::Project p = Example();
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kEverything);
  EXPECT_EQ(shot->result().posed_count(), 8);
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kNothing);

  // A pin (a thumbnail click) on keyframe 4: re-ranked from there on, the same as a fresh shot.
  p.keyframes[3].pins.assign(shot->skeleton().bone_count(), Pin::kFree);
  p.keyframes[3].pins[shot->skeleton().FindBone("l_forearm")] = Pin::kAway;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kRerank);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);

  // A new squashiness: the optimization alone, and the same poses as a fresh shot's (not warm-started, which left
  // joints up to 8 cm off a fresh solve: the poses depended on the slider's path).
  p.squashiness = 0.8;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kResolve);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);
  p.squashiness = 0.3;  // and back, as an undo does: the poses it showed before
  shot->Update(p);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);

  // Lengths from the template (the example measures them on its drawings): everything again. Then a moved joint:
  // that keyframe and those after it (each is labeled and ranked after the one before).
  ASSERT_TRUE(p.longest_lengths);
  p.longest_lengths = false;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kEverything);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);
  p.keyframes[5].figure.joints_px[2].x() += 12;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kRedraw);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);

  // Another labeling (a right-click) on keyframe 3, with a pin on keyframe 2 in the same edit: from keyframe 2 on.
  const std::vector<Labeling>& labelings = shot->result().keyframes[2].keyframe.labelings;
  ASSERT_GT(labelings.size(), 1u);
  p.keyframes[2].labeling = labelings[(shot->result().keyframes[2].keyframe.labeling + 1) % labelings.size()];
  p.keyframes[1].pins.assign(shot->skeleton().bone_count(), Pin::kFree);
  p.keyframes[1].pins[shot->skeleton().FindBone("r_shin")] = Pin::kToward;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kRedraw);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);

  // Optimization turned off and on: the solve alone.
  p.optimize = false;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kResolve);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);
  p.optimize = true;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kResolve);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);

  // With lengths measured over the drawings, a moved joint changes every keyframe.
  p.longest_lengths = true;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kEverything);
  p.keyframes[6].figure.joints_px[4].y() -= 9;
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kEverything);
  ExpectSame(shot->result(), NewShot()->Update(p), 0);

  // Where the scan lies changes no result.
  p.keyframes[0].image = "elsewhere.jpg";
  shot->Update(p);
  EXPECT_EQ(shot->last_work(), Shot::Work::kNothing);
}

// Pins set and cleared on any keyframe, in a random order: each time, after re-ranking only the keyframes whose
// pins or whose neighbour's choice changed, the same as a fresh shot for that project.
TEST(Shot, ReRankingAfterAnyPinsIsAFreshShots) {
  std::unique_ptr<Shot> shot = NewShot();
  io::Project p = Example();
  shot->Update(p);
  const int bones = shot->skeleton().bone_count();
  std::mt19937 random(7);
  for (int edit = 0; edit < 24; ++edit) {
    io::ProjectKeyframe& k = p.keyframes[random() % p.keyframes.size()];
    if (random() % 5 == 0) {
      k.pins.clear();
    } else {
      if (k.pins.empty()) k.pins.assign(bones, Pin::kFree);
      k.pins[random() % bones] = static_cast<Pin>(static_cast<int>(random() % 3) - 1);
    }
    shot->Update(p);
    SCOPED_TRACE("edit " + std::to_string(edit));
    ExpectSame(shot->result(), NewShot()->Update(p), 0);
  }
}

// Drawings edited and relabeled at random keyframes, lengths from the template or measured on the drawings: each
// time the same as a fresh shot.
class RedrawingAnyKeyframe : public testing::TestWithParam<bool> {};

TEST_P(RedrawingAnyKeyframe, IsAFreshShots) {
  std::unique_ptr<Shot> shot = NewShot();
  io::Project p = Example();
  p.longest_lengths = GetParam();
  shot->Update(p);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> nudge(-15, 15);
  for (int edit = 0; edit < 16; ++edit) {
    const size_t k = random() % p.keyframes.size();
    const KeyframeResult& now = shot->result().keyframes[k];
    if (random() % 3 == 0 && now.posed && now.keyframe.labelings.size() > 1) {
      p.keyframes[k].labeling = now.keyframe.labelings[random() % now.keyframe.labelings.size()];
    } else {
      Figure& figure = p.keyframes[k].figure;
      figure.joints_px[random() % figure.joints_px.size()] += Eigen::Vector2d(nudge(random), nudge(random));
    }
    shot->Update(p);
    SCOPED_TRACE("edit " + std::to_string(edit) + " on keyframe " + std::to_string(k));
    ExpectSame(shot->result(), NewShot()->Update(p), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Shot, RedrawingAnyKeyframe, testing::Values(false, true),
                         [](const auto& info) { return info.param ? "LongestDrawnLengths" : "TemplateLengths"; });

// Asking what other pins would give changes nothing, and for the keyframe's own pins gives its own ranking.
TEST(Shot, RankWithOtherPinsLeavesTheShot) {
  std::unique_ptr<Shot> shot = NewShot();
  io::Project p = Example();
  shot->Update(p);
  const int bones = shot->skeleton().bone_count();
  for (int k = 0; k < 8; ++k) {
    Result<SearchResult> own = shot->RankWith(k, BonePins(bones, Pin::kFree));
    ASSERT_TRUE(own.ok()) << own.error();
    EXPECT_EQ(own->best.signs, shot->result().keyframes[k].keyframe.search.best.signs);
    BonePins pins(bones, Pin::kFree);
    const int bone = k % bones;
    pins[bone] = shot->result().keyframes[k].keyframe.search.best.signs[bone] ? Pin::kAway : Pin::kToward;
    Result<SearchResult> other = shot->RankWith(k, pins);
    ASSERT_TRUE(other.ok()) << other.error();
    EXPECT_EQ(other->best.signs[bone], pins[bone] == Pin::kToward);
  }
  ExpectSame(shot->result(), NewShot()->Update(p), 0);
  EXPECT_FALSE(shot->RankWith(8, BonePins(bones, Pin::kFree)).ok());
  EXPECT_FALSE(shot->RankWith(0, BonePins(bones - 1, Pin::kFree)).ok());
}

TEST(Shot, AnInBetweenLiesAmongItsKeys) {
  std::unique_ptr<Shot> shot = NewShot();
  const ShotResult& r = shot->Update(Example());
  ASSERT_TRUE(r.animation);
  // At a key the animation is that key's optimized pose, in the same units and place.
  const std::vector<Eigen::Vector3d> at_key = animate::JointPositions(
      r.animation->skeleton, animate::SampleAnimation(*r.animation, r.animation->key_frames[2]));
  for (size_t j = 0; j < at_key.size(); ++j) EXPECT_LE((at_key[j] - r.keyframes[2].optimized[j]).norm(), 1e-6);
}

}  // namespace
}  // namespace keysketch
