#include "keysketch/eval/evaluation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "keysketch/core/direction_prior_fitter.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/label/labeling.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "keysketch/solve/plausible_labeling.h"
#include "keysketch/solve/pose_search.h"
#include "keysketch/solve/reconstruction.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::eval {
namespace {

namespace fs = std::filesystem;
using Joints = std::vector<Eigen::Vector3d>;

// Keyframe frames of a clip: farthest-point sampling on poses relative to the root (so a walk's extremes are its
// strides, not its distance travelled), or evenly spaced; returned in time order.
std::vector<int> SelectKeyframes(const std::vector<Joints>& frames, int root, int count, KeyframeSelection selection) {
  const int n = static_cast<int>(frames.size());
  std::vector<int> chosen;
  if (n == 0) return chosen;
  count = std::min(count, n);
  if (selection == KeyframeSelection::kEven || count == 1) {
    for (int k = 0; k < count; ++k)
      chosen.push_back(count == 1 ? 0 : static_cast<int>(static_cast<long>(k) * (n - 1) / (count - 1)));
    return chosen;
  }
  auto distance = [&](int a, int b) {
    double d = 0;
    for (size_t j = 0; j < frames[a].size(); ++j) {
      d += ((frames[a][j] - frames[a][root]) - (frames[b][j] - frames[b][root])).squaredNorm();
    }
    return d;
  };
  // Start from the pose farthest from the first frame, then keep adding the pose farthest from all chosen.
  int start = 0;
  for (int f = 0; f < n; ++f) start = distance(f, 0) > distance(start, 0) ? f : start;
  chosen.push_back(start);
  std::vector<double> nearest(n);
  for (int f = 0; f < n; ++f) nearest[f] = distance(f, start);
  while (static_cast<int>(chosen.size()) < count) {
    const int next = static_cast<int>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    chosen.push_back(next);
    for (int f = 0; f < n; ++f) nearest[f] = std::min(nearest[f], distance(f, next));
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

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

struct Clip {
  std::string name, map;
  std::vector<Joints> frames;   // sampled frames, template joints, metres, Y up
  std::vector<double> lengths;  // median bone lengths
};

Result<std::vector<Clip>> LoadClips(const Skeleton& skeleton, const EvaluationOptions& o) {
  Result<std::vector<io::MocapMap>> maps = io::ReadMocapMaps(o.maps);
  if (!maps) return Error{maps.error()};
  Result<std::vector<std::string>> listed = io::ListBvhClips(o.clips);
  if (!listed) return Error{listed.error()};
  std::vector<fs::path> files(listed->begin(), listed->end());
  if (o.max_clips > 0 && static_cast<int>(files.size()) > o.max_clips) files.resize(o.max_clips);
  std::vector<Clip> clips;
  for (const fs::path& file : files) {
    Result<io::BvhClip> bvh = io::ReadBvh(file.string());
    if (!bvh) return Error{bvh.error()};
    Result<io::MocapMap> map = io::SelectMocapMap(*maps, *bvh, file.string());
    if (!map) return Error{map.error()};
    Clip clip;
    clip.name = fs::is_directory(o.clips) ? fs::relative(file, o.clips).string() : file.filename().string();
    clip.map = map->name;
    // At most ~240 candidate frames: extremes need spread, not every mocap sample.
    const int count = bvh->frame_count();
    const int step = std::max(1, count / 240);
    for (int f = 0; f < count; f += step) {
      Result<Joints> joints = io::MapFrame(*bvh, *map, f, skeleton.joint_names);
      if (!joints) return Error{file.string() + ": " + joints.error()};
      clip.frames.push_back(std::move(*joints));
    }
    if (clip.frames.empty()) return Error{file.string() + ": the clip has no frames"};
    for (const Bone& bone : skeleton.bones) {
      std::vector<double> l;
      for (const Joints& f : clip.frames) l.push_back((f[bone.child_joint] - f[bone.parent_joint]).norm());
      std::nth_element(l.begin(), l.begin() + l.size() / 2, l.end());
      clip.lengths.push_back(std::max(1e-3, l[l.size() / 2]));
    }
    clips.push_back(std::move(clip));
  }
  return clips;
}

}  // namespace

void Tally::Add(const Tally& o) {
  keyframes += o.keyframes;
  clicks += o.clicks;
  labeling_cycles += o.labeling_cycles;
  turn_arounds += o.turn_arounds;
  mislabeled += o.mislabeled;
  default_right += o.default_right;
  truth_survived += o.truth_survived;
  culled += o.culled;
  error_default += o.error_default;
  error_chosen += o.error_chosen;
  error_optimized += o.error_optimized;
  steps += o.steps;
  jitter_chosen += o.jitter_chosen;
  jitter_optimized += o.jitter_optimized;
  optimizations_failed += o.optimizations_failed;
  seconds += o.seconds;
}

bool EvaluationOptions::Validate(std::string* error) {
  if (!DrawingNoise::FromPreset(noise_preset, &noise)) {
    *error = "unknown noise preset '" + noise_preset + "' (exact, careful or sloppy)";
    return false;
  }
  if (keyframes < 1 || keyframes > 1000) {
    *error = "keyframes per clip must be 1..1000";
    return false;
  }
  if (azimuths_deg.empty() || elevations_deg.empty()) {
    *error = "at least one azimuth and one elevation";
    return false;
  }
  for (double e : elevations_deg) {
    if (!(std::abs(e) < 89)) {
      *error = "elevations must lie within (-89, 89) degrees";
      return false;
    }
  }
  if (!(click_gain >= 0 && click_gain < 1) || !(px_per_m > 0)) {
    *error = "click gain must lie in [0, 1) and the drawing scale be positive";
    return false;
  }
  return scoring.Validate(error);
}

Result<EvaluationReport> RunEvaluation(const Skeleton& skeleton, EvaluationOptions o) {
  std::string why;
  if (!o.Validate(&why)) return Error{why};
  Result<std::vector<Clip>> clips = LoadClips(skeleton, o);
  if (!clips) return Error{clips.error()};
  EvaluationReport report;
  std::mt19937 random(o.seed);
  const int n = skeleton.bone_count();
  DirectionPriorFitter fitter(skeleton);
  if (o.learned_prior) {
    for (size_t c = 0; c < clips->size(); ++c) {
      for (const Joints& frame : (*clips)[c].frames) fitter.AddPose(frame, static_cast<int>(c));
    }
  }
  for (size_t clip_index = 0; clip_index < clips->size(); ++clip_index) {
    const Clip& clip = (*clips)[clip_index];
    const DirectionPrior prior = o.learned_prior ? fitter.Fit(static_cast<int>(clip_index)) : DirectionPrior{};
    ClipResult clip_result{clip.name, clip.map, {}};
    const std::vector<int> keys = SelectKeyframes(clip.frames, skeleton.root_joint, o.keyframes, o.selection);
    const double height = skeleton.Diameter(clip.lengths);  // head to ankle: the figure's size
    for (double elevation : o.elevations_deg) {
      for (double azimuth : o.azimuths_deg) {
        const Eigen::Matrix3d view = (Eigen::AngleAxisd(elevation * M_PI / 180, Eigen::Vector3d::UnitX()) *
                                      Eigen::AngleAxisd(azimuth * M_PI / 180, Eigen::Vector3d::UnitY()))
                                         .toRotationMatrix();
        std::vector<Joints> truth;
        std::vector<std::vector<Eigen::Vector2d>> drawn;
        for (int f : keys) {
          Joints v;
          for (const auto& p : clip.frames[f]) v.push_back(view * p);
          drawn.push_back(DrawWithNoise(skeleton, v, o.px_per_m, o.noise, &random));
          truth.push_back(std::move(v));
        }
        std::vector<double> lengths = clip.lengths;
        ScaleOptions scale{ScaleMode::kRobust};
        double metres_per_unit = 1;
        if (o.lengths == LengthChoice::kLongest) {
          lengths = LengthsFromLongestDrawn(skeleton, drawn);
          for (double& l : lengths) l = std::max(l, 1e-3);
          scale = {ScaleMode::kGiven, 1.0};
          metres_per_unit = 1 / o.px_per_m;
        }
        std::vector<Eigen::Vector3d> previous_directions;
        std::vector<Eigen::Vector2d> previous_px;
        std::vector<Keyframe> chosen;  // the view's keyframes as the user left them, for the optimizer
        std::vector<Joints> chosen_joints;
        Tally view_tally;
        for (size_t k = 0; k < keys.size(); ++k) {
          Tally t;
          t.keyframes = 1;
          const auto start = std::chrono::steady_clock::now();
          // The drawing, unlabeled (its joints happen to be in template order: the true labeling is the identity).
          Figure figure;
          figure.joints_px = drawn[k];
          for (const Bone& b : skeleton.bones) figure.bones.emplace_back(b.parent_joint, b.child_joint);
          Result<std::vector<Labeling>> labelings = EnumerateLabelings(skeleton, figure, clip.name);
          if (!labelings) return Error{labelings.error()};
          int labeling = ChoosePlausibleLabeling(skeleton, figure, *labelings, k > 0 ? &previous_px : nullptr, lengths,
                                                 scale, o.scoring);
          Result<Reconstruction> r = Reconstruct(skeleton, drawn[k], lengths, scale);
          if (!r) return Error{clip.name + ": " + r.error()};
          PoseModel model(skeleton, *r, o.scoring, previous_directions, &prior);
          Result<PoseSearch> search = PoseSearch::Create(model);
          if (!search) return Error{search.error()};
          BonePins pins(n, Pin::kFree);
          SearchResult result = search->Run(pins);
          t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          t.culled = 1 - result.valid_count / std::ldexp(1.0, n);

          // Right-clicks until the labeling is the true one (the user sees which joints are wrong).
          const Labeling identity = [&] {
            Labeling l(skeleton.joint_count());
            for (int j = 0; j < skeleton.joint_count(); ++j) l[j] = j;
            return l;
          }();
          if ((*labelings)[labeling] != identity) {
            ++t.mislabeled;
            // Right-clicks from a labeling until it is the true one (at most 8: the user gives up).
            auto cycles_from = [&](int start) {
              int cycles = 0;
              for (int l = start; cycles < 8 && (*labelings)[l] != identity; ++cycles) {
                int wrong = 0;
                while ((*labelings)[l][wrong] == wrong) ++wrong;
                l = NextLabelingNear(*labelings, l, wrong);
              }
              return cycles;
            };
            // The user turns the figure around first when that and the right-clicks after it are fewer actions.
            const int plain = cycles_from(labeling);
            const int turned = TurnedAroundIndex(skeleton, *labelings, labeling);
            if (o.turn_around && turned >= 0 && 1 + cycles_from(turned) < plain) {
              ++t.turn_arounds;
              t.labeling_cycles += cycles_from(turned);
            } else {
              t.labeling_cycles += plain;
            }
          }
          // (The pose search ran on the drawing's joints in template order, which is the true labeling.)

          // The truth in the view, and which bones are out of the image plane enough to have a direction.
          BonePins truth_pins(n, Pin::kFree);
          for (int b = 0; b < n; ++b) {
            const Eigen::Vector3d v =
                truth[k][skeleton.bones[b].child_joint] - truth[k][skeleton.bones[b].parent_joint];
            if (std::asin(std::min(1.0, std::abs(v.z()) / v.norm())) > 10 * M_PI / 180) {
              truth_pins[b] = v.z() > 0 ? Pin::kToward : Pin::kAway;
            }
          }
          t.truth_survived = search->Run(truth_pins).best.within_limits;
          auto right = [&](const BoneSigns& signs) {
            for (int b = 0; b < n; ++b) {
              if (truth_pins[b] != Pin::kFree && static_cast<int>(truth_pins[b]) != static_cast<int>(signs[b]))
                return false;
            }
            return true;
          };
          t.default_right = right(result.best.signs);
          auto error_of = [&](const BoneSigns& signs) {
            Joints p = JointPositions(*r, skeleton, signs);
            for (auto& q : p) q *= metres_per_unit;
            return MeanJointError(p, truth[k]);
          };
          double error = error_of(result.best.signs);
          t.error_default = error / height;
          // Clicks: the thumbnail that lowers the error most, while it lowers it by more than the gain.
          for (int clicks = 0; clicks < n; ++clicks) {
            int best_bone = -1;
            double best_error = error;
            for (const FlipSuggestion& flip : result.flips) {
              if (r->depth_offset[flip.bone] == 0) continue;  // drawn in the plane: flipping changes nothing
              const double e = error_of(flip.pose.signs);
              if (e < best_error) {
                best_error = e;
                best_bone = flip.bone;
              }
            }
            if (best_bone < 0 || error - best_error <= o.click_gain * height) break;
            pins[best_bone] = result.best.signs[best_bone] ? Pin::kAway : Pin::kToward;
            result = search->Run(pins);
            error = error_of(result.best.signs);
            ++t.clicks;
          }
          t.error_chosen = error / height;
          Keyframe key;
          key.labelings = {identity};
          key.joints_px = drawn[k];
          key.reconstruction = *r;
          key.pins = pins;
          key.search = result;
          chosen_joints.push_back(JointPositions(*r, skeleton, result.best.signs));
          for (auto& q : chosen_joints.back()) q *= metres_per_unit;
          chosen.push_back(std::move(key));
          previous_px = drawn[k];
          previous_directions = BoneVectors(*r, skeleton, result.best.signs);
          for (auto& v : previous_directions) {
            if (v.norm() > 0) v.normalize();
          }
          view_tally.Add(t);
        }
        // Optimize the view's chosen keyframes together; a failed solve keeps the chosen poses.
        std::vector<Joints> optimized = chosen_joints;
        if (o.optimize) {
          Result<OptimizationResult> solved = OptimizeKeyframes(skeleton, chosen, OptimizerOptions{});
          if (solved && solved->converged) {
            for (size_t k = 0; k < optimized.size(); ++k) {
              optimized[k] = solved->joints[k];
              for (auto& q : optimized[k]) q *= metres_per_unit;
            }
          } else {
            ++view_tally.optimizations_failed;
          }
        }
        view_tally.error_optimized = 0;
        for (size_t k = 0; k < optimized.size(); ++k)
          view_tally.error_optimized += MeanJointError(optimized[k], truth[k]) / height;
        view_tally.steps = static_cast<int>(optimized.size()) - 1;
        view_tally.jitter_chosen = DepthJitter(chosen_joints, truth) / height;
        view_tally.jitter_optimized = DepthJitter(optimized, truth) / height;
        clip_result.tally.Add(view_tally);
      }
    }
    report.total.Add(clip_result.tally);
    if (o.progress) {
      const Tally& t = clip_result.tally;
      char line[256];
      std::snprintf(line, sizeof line, "[%zu/%zu] %s: %d keyframes, %.2f choices each, error %.1f%% → %.1f%%",
                    report.clips.size() + 1, clips->size(), clip.name.c_str(), t.keyframes,
                    static_cast<double>(t.clicks) / t.keyframes, 100 * t.error_default / t.keyframes,
                    100 * t.error_chosen / t.keyframes);
      o.progress(line);
    }
    report.clips.push_back(std::move(clip_result));
  }
  return report;
}

}  // namespace keysketch::eval
