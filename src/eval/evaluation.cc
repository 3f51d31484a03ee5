#include "keysketch/eval/evaluation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "keysketch/core/direction_prior_fitter.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/mocap_map.h"
#include "simulated_user.h"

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

// The view turned by `elevation_deg` (down) and `azimuth_deg` (about the vertical).
Eigen::Matrix3d ViewRotation(double elevation_deg, double azimuth_deg) {
  return (Eigen::AngleAxisd(elevation_deg * M_PI / 180, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(azimuth_deg * M_PI / 180, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

void ReportProgress(const EvaluationOptions& o, const EvaluationReport& report, size_t clips, const ClipResult& clip) {
  if (!o.progress) return;
  const Tally& t = clip.tally;
  char line[256];
  std::snprintf(line, sizeof line, "[%zu/%zu] %s: %d keyframes, %.2f choices each, error %.1f%% → %.1f%%",
                report.clips.size() + 1, clips, clip.name.c_str(), t.keyframes,
                static_cast<double>(t.clicks) / t.keyframes, 100 * t.error_default / t.keyframes,
                100 * t.error_chosen / t.keyframes);
  o.progress(line);
}

Result<EvaluationReport> RunEvaluation(const Skeleton& skeleton, EvaluationOptions o) {
  std::string why;
  if (!o.Validate(&why)) return Error{why};
  std::vector<int> error_joints;
  for (const std::string& name : o.error_joints) {
    const int j = skeleton.FindJoint(name);
    if (j < 0) return Error{"template `" + skeleton.name + "` has no joint `" + name + "` to measure errors on"};
    error_joints.push_back(j);
  }
  if (error_joints.empty()) {
    for (int j = 0; j < skeleton.joint_count(); ++j) error_joints.push_back(j);
  }
  Result<std::vector<Clip>> clips = LoadClips(skeleton, o);
  if (!clips) return Error{clips.error()};
  EvaluationReport report;
  std::mt19937 random(o.seed);
  DirectionPriorFitter fitter(skeleton);
  const bool fit = o.learned_prior && !o.prior;
  if (fit) {
    for (size_t c = 0; c < clips->size(); ++c) {
      for (const Joints& frame : (*clips)[c].frames) fitter.AddPose(frame, static_cast<int>(c));
    }
  }
  for (size_t clip_index = 0; clip_index < clips->size(); ++clip_index) {
    const Clip& clip = (*clips)[clip_index];
    // Leave one clip out: the prior that poses a clip never saw it.
    const DirectionPrior prior =
        o.prior ? *o.prior : (fit ? fitter.Fit(static_cast<int>(clip_index)) : DirectionPrior{});
    ClipResult clip_result{clip.name, clip.map, {}};
    const std::vector<int> keys = SelectKeyframes(clip.frames, skeleton.root_joint, o.keyframes, o.selection);
    for (double elevation : o.elevations_deg) {
      for (double azimuth : o.azimuths_deg) {
        internal::View view{skeleton, o,           prior, clip.name, clip.lengths, skeleton.Diameter(clip.lengths),
                            {},       error_joints};
        const Eigen::Matrix3d turn = ViewRotation(elevation, azimuth);
        for (int f : keys) {
          Joints& v = view.truth.emplace_back();
          for (const auto& p : clip.frames[f]) v.push_back(turn * p);
        }
        Result<Tally> tally = internal::SimulateView(view, &random);
        if (!tally) return Error{tally.error()};
        clip_result.tally.Add(*tally);
      }
    }
    report.total.Add(clip_result.tally);
    ReportProgress(o, report, clips->size(), clip_result);
    report.clips.push_back(std::move(clip_result));
  }
  return report;
}

}  // namespace keysketch::eval
