#include "simulated_user.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "keysketch/eval/drawing_noise.h"
#include "keysketch/label/labeling.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "keysketch/solve/plausible_labeling.h"
#include "keysketch/solve/pose_search.h"
#include "keysketch/solve/reconstruction.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::eval::internal {
namespace {

// Mean distance between corresponding joints after both sets are centred (the drawing fixes neither depth nor,
// with drawing error, exact position).
double MeanJointError(const Joints& a, const Joints& b) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < a.size(); ++j) {
    ca += a[j];
    cb += b[j];
  }
  ca /= a.size();
  cb /= b.size();
  double sum = 0;
  for (size_t j = 0; j < a.size(); ++j) sum += ((a[j] - ca) - (b[j] - cb)).norm();
  return sum / a.size();
}

// Σ over consecutive keyframe pairs of the mean over joints of |depth change − true depth change|, each keyframe's
// depths centred first (the drawing fixes no depth origin).
double DepthJitter(const std::vector<Joints>& estimate, const std::vector<Joints>& truth) {
  auto centred_z = [](const Joints& joints) {
    double mean = 0;
    for (const auto& p : joints) mean += p.z();
    mean /= joints.size();
    std::vector<double> z;
    for (const auto& p : joints) z.push_back(p.z() - mean);
    return z;
  };
  double sum = 0;
  for (size_t k = 0; k + 1 < estimate.size(); ++k) {
    const auto e0 = centred_z(estimate[k]), e1 = centred_z(estimate[k + 1]);
    const auto t0 = centred_z(truth[k]), t1 = centred_z(truth[k + 1]);
    double step = 0;
    for (size_t j = 0; j < e0.size(); ++j) step += std::abs((e1[j] - e0[j]) - (t1[j] - t0[j]));
    sum += step / e0.size();
  }
  return sum;
}

// What every keyframe of the view shares: the bone lengths the reconstruction uses and the scale they are in.
struct Scene {
  const View& view;
  std::vector<double> lengths;
  ScaleOptions scale{ScaleMode::kRobust};
  double metres_per_unit = 1;
};

// The keyframe as the user left it, for the optimizer, and its joints in metres.
struct Posed {
  Tally tally;
  Keyframe key;
  Joints joints;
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
  return MeanJointError(p, truth);
}

// Clicks the thumbnail that lowers the error most, while it lowers it by more than the click gain; returns the
// error after the clicks.
double ClickThumbnails(const Scene& s, const PoseSearch& search, const Reconstruction& r, const Joints& truth,
                       BonePins* pins, SearchResult* result, Tally* t) {
  const double height = s.view.height;
  double error = ErrorOf(s, r, result->best.signs, truth);
  for (int clicks = 0; clicks < s.view.skeleton.bone_count(); ++clicks) {
    int best_bone = -1;
    double best_error = error;
    for (const FlipSuggestion& flip : result->flips) {
      if (r.depth_offset[flip.bone] == 0) continue;  // drawn in the plane: flipping changes nothing
      const double e = ErrorOf(s, r, flip.pose.signs, truth);
      if (e < best_error) {
        best_error = e;
        best_bone = flip.bone;
      }
    }
    if (best_bone < 0 || error - best_error <= s.view.options.click_gain * height) break;
    (*pins)[best_bone] = result->best.signs[best_bone] ? Pin::kAway : Pin::kToward;
    *result = search.Run(*pins);
    error = ErrorOf(s, r, result->best.signs, truth);
    ++t->clicks;
  }
  return error;
}

// One keyframe: labeled closest to the one before (`previous_px`, or facing the viewer for the first), posed with
// coherence to the one before's chosen bone directions, then corrected.
Result<Posed> PoseKeyframe(const Scene& s, const std::vector<Eigen::Vector2d>& drawn, const Joints& truth,
                           const std::vector<Eigen::Vector2d>* previous_px,
                           const std::vector<Eigen::Vector3d>& previous_directions) {
  const Skeleton& skeleton = s.view.skeleton;
  const EvaluationOptions& o = s.view.options;
  const int n = skeleton.bone_count();
  Posed posed;
  Tally& t = posed.tally;
  t.keyframes = 1;
  const auto start = std::chrono::steady_clock::now();
  Figure figure;
  figure.joints_px = drawn;
  for (const Bone& b : skeleton.bones) figure.bones.emplace_back(b.parent_joint, b.child_joint);
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(skeleton, figure, s.view.clip_name);
  if (!labelings) return Error{labelings.error()};
  const int labeling =
      ChoosePlausibleLabeling(skeleton, figure, *labelings, previous_px, s.lengths, s.scale, o.scoring);
  Result<Reconstruction> r = Reconstruct(skeleton, drawn, s.lengths, s.scale);
  if (!r) return Error{s.view.clip_name + ": " + r.error()};
  PoseModel model(skeleton, *r, o.scoring, previous_directions, &s.view.prior);
  Result<PoseSearch> search = PoseSearch::Create(model);
  if (!search) return Error{search.error()};
  BonePins pins(n, Pin::kFree);
  SearchResult result = search->Run(pins);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.culled = 1 - result.valid_count / std::ldexp(1.0, n);

  CountLabelingActions(s, *labelings, labeling, &t);
  // (The pose search ran on the drawing's joints in template order, which is the true labeling.)
  const BonePins truth_pins = TruthPins(skeleton, truth);
  t.truth_survived = search->Run(truth_pins).best.within_limits;
  t.default_right = AgreesWith(truth_pins, result.best.signs);
  t.error_default = ErrorOf(s, *r, result.best.signs, truth) / s.view.height;
  t.error_chosen = ClickThumbnails(s, *search, *r, truth, &pins, &result, &t) / s.view.height;

  posed.joints = JointPositions(*r, skeleton, result.best.signs);
  for (auto& q : posed.joints) q *= s.metres_per_unit;
  posed.key.labelings = {TrueLabeling(skeleton)};
  posed.key.joints_px = drawn;
  posed.key.reconstruction = std::move(*r);
  posed.key.pins = std::move(pins);
  posed.key.search = std::move(result);
  return posed;
}

// The view's chosen keyframes optimized together (a failed solve keeps the chosen poses), and the errors and
// depth jitter before and after.
void OptimizeView(const Scene& s, const std::vector<Keyframe>& chosen, const std::vector<Joints>& chosen_joints,
                  Tally* t) {
  const View& view = s.view;
  std::vector<Joints> optimized = chosen_joints;
  if (view.options.optimize) {
    Result<OptimizationResult> solved = OptimizeKeyframes(view.skeleton, chosen, OptimizerOptions{});
    if (solved && solved->converged) {
      for (size_t k = 0; k < optimized.size(); ++k) {
        optimized[k] = solved->joints[k];
        for (auto& q : optimized[k]) q *= s.metres_per_unit;
      }
    } else {
      ++t->optimizations_failed;
    }
  }
  t->error_optimized = 0;
  for (size_t k = 0; k < optimized.size(); ++k)
    t->error_optimized += MeanJointError(optimized[k], view.truth[k]) / view.height;
  t->steps = static_cast<int>(optimized.size()) - 1;
  t->jitter_chosen = DepthJitter(chosen_joints, view.truth) / view.height;
  t->jitter_optimized = DepthJitter(optimized, view.truth) / view.height;
}

}  // namespace

Result<Tally> SimulateView(const View& view, std::mt19937* random) {
  const EvaluationOptions& o = view.options;
  std::vector<std::vector<Eigen::Vector2d>> drawn;
  for (const Joints& pose : view.truth)
    drawn.push_back(DrawWithNoise(view.skeleton, pose, o.px_per_m, o.noise, random));
  Scene s{view, view.lengths};
  if (o.lengths == LengthChoice::kLongest) {
    s.lengths = LengthsFromLongestDrawn(view.skeleton, drawn);
    for (double& l : s.lengths) l = std::max(l, 1e-3);
    s.scale = {ScaleMode::kGiven, 1.0};
    s.metres_per_unit = 1 / o.px_per_m;
  }
  std::vector<Eigen::Vector3d> previous_directions;
  std::vector<Keyframe> chosen;
  std::vector<Joints> chosen_joints;
  Tally tally;
  for (size_t k = 0; k < drawn.size(); ++k) {
    Result<Posed> posed =
        PoseKeyframe(s, drawn[k], view.truth[k], k > 0 ? &drawn[k - 1] : nullptr, previous_directions);
    if (!posed) return Error{posed.error()};
    previous_directions = BoneVectors(posed->key.reconstruction, view.skeleton, posed->key.search.best.signs);
    for (auto& v : previous_directions) {
      if (v.norm() > 0) v.normalize();
    }
    tally.Add(posed->tally);
    chosen.push_back(std::move(posed->key));
    chosen_joints.push_back(std::move(posed->joints));
  }
  OptimizeView(s, chosen, chosen_joints, &tally);
  return tally;
}

}  // namespace keysketch::eval::internal
