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

  // A moved joint: everything.
  p.keyframes[5].figure.joints_px[2].x() += 12;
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
