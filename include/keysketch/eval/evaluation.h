// The evaluation on real motion capture (docs/evaluation.md): clips mapped onto a template, keyframes drawn from
// several views with a model of drawing error, reconstructed, and a simulated user who clicks the thumbnail that
// brings the pose closest to the truth until no click helps. Reports what the paper's table 2 does and more.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/eval/drawing_noise.h"
#include "keysketch/solve/pose_model.h"

namespace keysketch::eval {

enum class KeyframeSelection {
  kExtremes,  // the clip's most different poses (farthest-point sampling), in time order
  kEven,      // evenly spaced in time
};

enum class LengthChoice {
  kSkeleton,  // the clip's own bone lengths, as if drawn in a rest pose (metres; scale found per keyframe)
  kLongest,   // each bone's longest drawn length over the clip's keyframes in that view (pixels; scale 1)
};

struct EvaluationOptions {
  std::string clips;  // a folder, read recursively for *.bvh, or one .bvh file
  std::string maps;   // the folder of joint maps (docs/mocap-maps.md)
  int keyframes = 8;  // per clip
  KeyframeSelection selection = KeyframeSelection::kExtremes;
  std::vector<double> azimuths_deg{0, 45, 90, 135};  // views about the vertical axis
  std::vector<double> elevations_deg{0, 20};         // and above the horizon
  std::string noise_preset = "careful";
  DrawingNoise noise;  // set from noise_preset by Validate
  LengthChoice lengths = LengthChoice::kSkeleton;
  ScoringOptions scoring;
  // A bone-direction prior fitted, for each clip, to all the other clips (never to the clip it scores).
  bool learned_prior = true;
  // Given: every clip is ranked with this prior instead (a prior as shipped, for clips it was not fitted on).
  std::optional<DirectionPrior> prior;
  bool optimize = true;     // optimize each view's chosen keyframes (docs/optimization.md), squashiness 0.3
  bool turn_around = true;  // the simulated user may turn a figure around (one action) instead of right-clicks
  // The joints every error is measured on, and the simulated user judges a click by: all the template's when
  // empty, else these (names of the template's joints). Another template's joints measure two templates alike: a
  // mean over fewer joints moves more when one limb is corrected.
  std::vector<std::string> error_joints;
  double click_gain = 0.005;  // a click must lower the error by this fraction of figure height
  double px_per_m = 250;      // drawing scale
  unsigned seed = 1;
  int max_clips = 0;                                 // 0: all
  std::function<void(const std::string&)> progress;  // called with a line per clip done
  bool Validate(std::string* error);
};

// Sums over keyframes; the report divides.
struct Tally {
  int keyframes = 0;
  int clicks = 0;                // thumbnail clicks by the simulated user
  int labeling_cycles = 0;       // right-clicks where the default labeling was wrong
  int turn_arounds = 0;          // whole-figure turn arounds (left and right swapped), one action each
  int mislabeled = 0;            // keyframes whose default labeling was wrong
  int default_right = 0;         // default pose right on every bone out of the image plane by more than 10°
  int truth_survived = 0;        // the true directions pass the joint limits
  double culled = 0;             // share of 2^n culled
  double error_default = 0;      // mean per-joint error, fraction of figure height
  double error_chosen = 0;       // after the clicks
  double error_optimized = 0;    // after optimizing the view's chosen keyframes together
  int steps = 0;                 // consecutive keyframe pairs (for the depth jitter)
  double jitter_chosen = 0;      // Σ over pairs of the mean |depth change − true depth change|, fraction of height
  double jitter_optimized = 0;   // the same after optimization
  int optimizations_failed = 0;  // views whose solve did not converge (their poses stay unoptimized)
  double seconds = 0;            // labeling + reconstruction + search, per keyframe
  void Add(const Tally& o);
};

struct ClipResult {
  std::string name;
  std::string map;
  Tally tally;
};

struct EvaluationReport {
  std::vector<ClipResult> clips;
  Tally total;
  std::string command;  // how it was run, for the report's header
  std::string ToMarkdown() const;
  std::string ToJson() const;
};

// Runs the evaluation. Fails with a message on an unreadable clip, a clip no joint map fits, or bad options.
Result<EvaluationReport> RunEvaluation(const Skeleton& skeleton, EvaluationOptions options);

}  // namespace keysketch::eval
