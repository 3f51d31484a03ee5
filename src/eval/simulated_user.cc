#include "simulated_user.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <memory>
#include "keysketch/eval/drawing_noise.h"
#include "keysketch/label/labeling.h"
#include "keysketch/shot/shot.h"

namespace keysketch::eval::internal {
namespace {

// Mean distance between the corresponding joints `joints` after both sets of them are centred (the drawing fixes
// neither depth nor, with drawing error, exact position).
double MeanJointError(const Joints& a, const Joints& b, const std::vector<int>& joints) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (const int j : joints) {
    ca += a[j];
    cb += b[j];
  }
  const double n = static_cast<double>(joints.size());
  ca /= n;
  cb /= n;
  double sum = 0;
  for (const int j : joints) sum += ((a[j] - ca) - (b[j] - cb)).norm();
  return sum / n;
}

// Σ over consecutive keyframe pairs of the mean over `joints` of |depth change − true depth change|, each keyframe's
// depths centred first (the drawing fixes no depth origin).
double DepthJitter(const std::vector<Joints>& estimate, const std::vector<Joints>& truth,
                   const std::vector<int>& joints) {
  auto centred_z = [&joints](const Joints& all) {
    double mean = 0;
    for (const int j : joints) mean += all[j].z();
    mean /= static_cast<double>(joints.size());
    std::vector<double> z;
    for (const int j : joints) z.push_back(all[j].z() - mean);
    return z;
  };
  double sum = 0;
  for (size_t k = 0; k + 1 < estimate.size(); ++k) {
    const auto e0 = centred_z(estimate[k]), e1 = centred_z(estimate[k + 1]);
    const auto t0 = centred_z(truth[k]), t1 = centred_z(truth[k + 1]);
    double step = 0;
    for (size_t j = 0; j < e0.size(); ++j) step += std::abs((e1[j] - e0[j]) - (t1[j] - t0[j]));
    sum += step / static_cast<double>(e0.size());
  }
  return sum;
}

// What every keyframe of the view shares: the shot the user works in, its project, and the scale of its units.
struct Scene {
  const View& view;
  std::unique_ptr<Shot> shot;
  io::Project project;
  double metres_per_unit = 1;
  const KeyframeResult& Update(int k) {
    shot->Update(project);
    return shot->result().keyframes[k];
  }
};

// The drawing's joints happen to be in template order: the true labeling is the identity.
Labeling TrueLabeling(const Skeleton& skeleton) {
  Labeling l(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) l[j] = j;
  return l;
}

// Right-clicks from labeling `start` until it is the true one (at most 8: the user gives up). The user sees which
// joints are wrong and right-clicks the first.
int RightClicksFrom(const std::vector<Labeling>& labelings, int start, const Labeling& truth) {
  int cycles = 0;
  for (int l = start; cycles < 8 && labelings[l] != truth; ++cycles) {
    int wrong = 0;
    while (labelings[l][wrong] == wrong) ++wrong;
    l = NextLabelingNear(labelings, l, wrong);
  }
  return cycles;
}

// The labeling actions when the keyframe was labeled `labeling`: none when that is the truth, else right-clicks,
// after a turn around when that and the right-clicks after it are fewer actions.
void CountLabelingActions(const Scene& s, const std::vector<Labeling>& labelings, int labeling, Tally* t) {
  const Labeling truth = TrueLabeling(s.view.skeleton);
  if (labelings[labeling] == truth) return;
  ++t->mislabeled;
  const int plain = RightClicksFrom(labelings, labeling, truth);
  const int turned = TurnedAroundIndex(s.view.skeleton, labelings, labeling);
  if (s.view.options.turn_around && turned >= 0 && 1 + RightClicksFrom(labelings, turned, truth) < plain) {
    ++t->turn_arounds;
    t->labeling_cycles += RightClicksFrom(labelings, turned, truth);
  } else {
    t->labeling_cycles += plain;
  }
}

// The truth's direction for each bone out of the image plane by more than 10°; the others are free.
BonePins TruthPins(const Skeleton& skeleton, const Joints& truth) {
  BonePins pins(skeleton.bone_count(), Pin::kFree);
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Eigen::Vector3d v = truth[skeleton.bones[b].child_joint] - truth[skeleton.bones[b].parent_joint];
    if (std::asin(std::min(1.0, std::abs(v.z()) / v.norm())) > 10 * M_PI / 180) {
      pins[b] = v.z() > 0 ? Pin::kToward : Pin::kAway;
    }
  }
  return pins;
}

bool AgreesWith(const BonePins& truth_pins, const BoneSigns& signs) {
  for (size_t b = 0; b < truth_pins.size(); ++b) {
    if (truth_pins[b] != Pin::kFree && static_cast<int>(truth_pins[b]) != static_cast<int>(signs[b])) return false;
  }
  return true;
}

double ErrorOf(const Scene& s, const Reconstruction& r, const BoneSigns& signs, const Joints& truth) {
  Joints p = JointPositions(r, s.view.skeleton, signs);
  for (auto& q : p) q *= s.metres_per_unit;
  return MeanJointError(p, truth, s.view.error_joints);
}

// Clicks the thumbnail that lowers the error most, while it lowers it by more than the click gain, pinning its
// bone as the app does; returns the error after the clicks.
double ClickThumbnails(Scene* s, int k, const Joints& truth, Tally* t) {
  const double height = s->view.height;
  const KeyframeResult* result = &s->shot->result().keyframes[k];
  double error = ErrorOf(*s, result->keyframe.reconstruction, result->keyframe.search.best.signs, truth);
  for (int clicks = 0; clicks < s->view.skeleton.bone_count(); ++clicks) {
    const Keyframe& key = result->keyframe;
    int best_bone = -1;
    double best_error = error;
    for (const FlipSuggestion& flip : key.search.flips) {
      if (key.reconstruction.depth_offset[flip.bone] == 0) continue;  // drawn in the plane: flipping changes nothing
      const double e = ErrorOf(*s, key.reconstruction, flip.pose.signs, truth);
      if (e < best_error) {
        best_error = e;
        best_bone = flip.bone;
      }
    }
    if (best_bone < 0 || error - best_error <= s->view.options.click_gain * height) break;
    BonePins& pins = s->project.keyframes[k].pins;
    if (pins.empty()) pins.assign(s->view.skeleton.bone_count(), Pin::kFree);
    pins[best_bone] = key.search.best.signs[best_bone] ? Pin::kAway : Pin::kToward;
    result = &s->Update(k);
    error = ErrorOf(*s, result->keyframe.reconstruction, result->keyframe.search.best.signs, truth);
    ++t->clicks;
  }
  return error;
}

// Keyframe k, labeled right and ranked with coherence to the keyframe before as the user left it: measured as the
// shot offers it, then corrected.
Result<Tally> PoseKeyframe(Scene* s, int k) {
  const Skeleton& skeleton = s->view.skeleton;
  const Joints& truth = s->view.truth[k];
  const KeyframeResult& result = s->shot->result().keyframes[k];
  Tally t;
  t.keyframes = 1;
  t.culled = 1 - result.keyframe.search.valid_count / std::ldexp(1.0, skeleton.bone_count());
  const BonePins truth_pins = TruthPins(skeleton, truth);
  Result<SearchResult> truth_ranked = s->shot->RankWith(k, truth_pins);
  if (!truth_ranked) return Error{s->view.clip_name + ": " + truth_ranked.error()};
  t.truth_survived = truth_ranked->best.within_limits;
  t.default_right = AgreesWith(truth_pins, result.keyframe.search.best.signs);
  t.error_default =
      ErrorOf(*s, result.keyframe.reconstruction, result.keyframe.search.best.signs, truth) / s->view.height;
  t.error_chosen = ClickThumbnails(s, k, truth, &t) / s->view.height;
  return t;
}

// The view's chosen keyframes optimized together (a failed solve keeps the chosen poses), and the errors and
// depth jitter before and after.
void OptimizeView(Scene* s, Tally* t) {
  const View& view = s->view;
  s->project.optimize = view.options.optimize;
  s->shot->Update(s->project);
  const ShotResult& result = s->shot->result();
  if (view.options.optimize && !result.optimizer_message.empty()) ++t->optimizations_failed;
  std::vector<Joints> chosen, optimized;
  for (const KeyframeResult& key : result.keyframes) {
    chosen.push_back(key.chosen);
    optimized.push_back(key.optimized);
    for (auto& q : chosen.back()) q *= s->metres_per_unit;
    for (auto& q : optimized.back()) q *= s->metres_per_unit;
  }
  t->error_optimized = 0;
  for (size_t k = 0; k < optimized.size(); ++k)
    t->error_optimized += MeanJointError(optimized[k], view.truth[k], view.error_joints) / view.height;
  t->steps = static_cast<int>(optimized.size()) - 1;
  t->jitter_chosen = DepthJitter(chosen, view.truth, view.error_joints) / view.height;
  t->jitter_optimized = DepthJitter(optimized, view.truth, view.error_joints) / view.height;
}

// The view as a shot: the template with the clip's lengths (or lengths measured on the drawings), every keyframe
// drawn with noise and unlabeled, not optimized until the user has posed them all.
Scene StartShot(const View& view, std::mt19937* random) {
  const EvaluationOptions& o = view.options;
  Skeleton skeleton = view.skeleton;
  for (int b = 0; b < skeleton.bone_count(); ++b) skeleton.bones[b].rest_length = view.lengths[b];
  Scene s{view, Shot::Create(std::move(skeleton), view.prior, o.scoring), {}};
  s.project.template_name = view.skeleton.name;
  s.project.optimize = false;
  s.project.squashiness = OptimizerOptions{}.squashiness;
  if (o.lengths == LengthChoice::kLongest) {
    s.project.longest_lengths = true;
    s.metres_per_unit = 1 / o.px_per_m;
  }
  for (size_t k = 0; k < view.truth.size(); ++k) {
    io::ProjectKeyframe& key = s.project.keyframes.emplace_back();
    key.frame = static_cast<int>(k) + 1;
    key.figure.joints_px = DrawWithNoise(view.skeleton, view.truth[k], o.px_per_m, o.noise, random);
    for (const Bone& b : view.skeleton.bones) key.figure.bones.emplace_back(b.parent_joint, b.child_joint);
  }
  return s;
}

}  // namespace

Result<Tally> SimulateView(const View& view, std::mt19937* random) {
  Scene s = StartShot(view, random);
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  s.shot->Update(s.project);
  tally.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The user labels each keyframe right in turn (each is labeled closest to the one before as the user left it),
  // then poses each in turn (each is ranked coherent with the one before as the user left it).
  const Labeling truth = TrueLabeling(view.skeleton);
  for (size_t k = 0; k < view.truth.size(); ++k) {
    const KeyframeResult& result = s.shot->result().keyframes[k];
    if (!result.posed) return Error{view.clip_name + ": " + result.problem};
    CountLabelingActions(s, result.keyframe.labelings, result.keyframe.labeling, &tally);
    if (result.labeling() != truth) {
      s.project.keyframes[k].labeling = truth;
      s.shot->Update(s.project);
    }
  }
  for (size_t k = 0; k < view.truth.size(); ++k) {
    if (!s.shot->result().keyframes[k].posed)
      return Error{view.clip_name + ": " + s.shot->result().keyframes[k].problem};
    Result<Tally> posed = PoseKeyframe(&s, static_cast<int>(k));
    if (!posed) return Error{posed.error()};
    tally.Add(*posed);
  }
  OptimizeView(&s, &tally);
  return tally;
}

}  // namespace keysketch::eval::internal
