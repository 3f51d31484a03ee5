// A shot: the animator's unit of work, a project's keyframes, choices and settings, and what they become — for
// each keyframe its labelings, ranked poses and flips, the chosen poses optimized together, and the animation
// through them. Qt-free: the app's document drives it after every edit. Update() recomputes only what an edit
// invalidates: new pins re-rank from the first keyframe they touch; a new drawing or labeling redoes the keyframes
// from it on; a new squashiness, or the optimization turned on or off, re-solves the optimization alone; a
// keyframe added or removed, or a setting the drawings are read with, redoes everything. The result never depends
// on the path taken.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/direction_prior.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/project_file.h"
#include "keysketch/label/figure_difference.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "keysketch/solve/sequence.h"

namespace keysketch {

struct KeyframeResult {
  bool posed = false;   // labeled and reconstructed; the fields below are set
  std::string problem;  // why not, in a person's words, when !posed
  // Where the drawing and the template differ, for the canvas to mark (empty when the tree matches).
  std::vector<FigureDifference> differences;
  Keyframe keyframe;                       // labelings, reconstruction, search (best pose and flips)
  std::vector<Eigen::Vector3d> chosen;     // the chosen pose's joints, template units (x right, y up, z to viewer)
  std::vector<Eigen::Vector3d> optimized;  // after optimization; equal to `chosen` when not optimized
  // The template joint of each drawn joint, or empty when not posed.
  const Labeling& labeling() const { return keyframe.labelings[keyframe.labeling]; }
};

struct ShotResult {
  std::vector<KeyframeResult> keyframes;  // one per project keyframe
  std::string optimizer_message;          // why the optimization failed or did not converge; empty when fine
  double optimizer_seconds = 0;
  // The solve, when the project optimizes and a keyframe is posed: its costs, its joints (posed keyframes only,
  // in order) and the problem's size, for reports.
  std::optional<OptimizationResult> optimization;
  // Through the posed keyframes, in their units and place (none when no keyframe is posed): a sample at a key's
  // frame is that key's optimized pose.
  std::optional<animate::Animation> animation;
  int posed_count() const;
};

class Shot {
 public:
  // Loads a template, bundled in `template_dir` or a file (as io::LoadSkeleton takes it: io::ProjectTemplate gives
  // a project's), and its prior when there is one (io::PriorFilePath: NAME.prior.json beside it).
  static Result<std::unique_ptr<Shot>> Create(const std::string& template_name_or_path,
                                              const std::string& template_dir);
  // A shot of a template already loaded, its prior (empty for none) and the ranking's options.
  static std::unique_ptr<Shot> Create(Skeleton skeleton, DirectionPrior prior, ScoringOptions scoring = {});

  const Skeleton& skeleton() const { return skeleton_; }
  const ShotResult& result() const { return result_; }

  // What the last Update had to recompute.
  enum class Work {
    kNothing,     // the project was as before
    kResolve,     // the optimization and the animation, solved afresh (the squashiness or optimize changed)
    kRerank,      // the ranking from the first keyframe whose pins changed on, then the optimization
    kRedraw,      // labelings, reconstructions and ranking from the first keyframe whose drawing or labeling
                  // changed on (the template's lengths: a keyframe depends on those before it alone), then the rest
    kEverything,  // labelings, reconstructions, ranking, optimization (the drawings, frames or settings changed)
  };
  // Brings the result up to date with `project` (of this shot's template), recomputing only what changed since
  // the last Update; the result equals a fresh shot's for the same project.
  const ShotResult& Update(const io::Project& project);
  Work last_work() const { return last_work_; }

  // What posed keyframe `k`'s ranking gives under `pins` instead of its own, the shot unchanged: the best pose
  // that keeps them, whether it is within the limits, and its flips.
  Result<SearchResult> RankWith(int k, const BonePins& pins) const;

 private:
  Shot(Skeleton skeleton, DirectionPrior prior, ScoringOptions scoring)
      : skeleton_(std::move(skeleton)), prior_(std::move(prior)), scoring_(scoring) {}
  // The chosen directions of the last posed keyframe before `k` (empty when none): what k's ranking is coherent with.
  std::vector<Eigen::Vector3d> DirectionsBefore(int k) const;
  const DirectionPrior* prior() const { return prior_.empty() ? nullptr : &prior_; }
  void Evaluate(const io::Project& project, int first);
  void Rerank(const io::Project& project, int first);
  void Optimize(const io::Project& project);
  void Animate(const io::Project& project);

  Skeleton skeleton_;
  DirectionPrior prior_;
  ScoringOptions scoring_;
  std::optional<io::Project> project_;  // as of the last Update
  ShotResult result_;
  Work last_work_ = Work::kNothing;
  bool sequence_failed_ = false;  // the last sequence's error is every keyframe's problem
};

}  // namespace keysketch
