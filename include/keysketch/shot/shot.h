// What a project's drawings become (Qt-free): for each keyframe its labelings, ranked poses and flips, the chosen
// poses optimized together, and the animation through them. The app re-evaluates after every edit; a squashiness
// change re-solves the optimization alone, warm-started.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/animation.h"
#include "keysketch/io/project_file.h"
#include "keysketch/label/figure_difference.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::app {

struct KeyframeResult {
  bool posed = false;      // labeled and reconstructed; the fields below are set
  std::string problem;     // why not, in a person's words, when !posed
  // Where the drawing and the template differ, for the canvas to mark (empty when the tree matches).
  std::vector<FigureDifference> differences;
  Keyframe keyframe;       // labelings, reconstruction, search (best pose and flips)
  std::vector<Eigen::Vector3d> chosen;     // the chosen pose's joints, template units (x right, y up, z to viewer)
  std::vector<Eigen::Vector3d> optimized;  // after optimization; equal to `chosen` when not optimized
  // The template joint of each drawn joint, or empty when not posed.
  const Labeling& labeling() const { return keyframe.labelings[keyframe.labeling]; }
};

struct Evaluation {
  std::vector<KeyframeResult> keyframes;  // one per project keyframe
  std::string optimizer_message;          // why the optimization failed or did not converge; empty when fine
  double optimizer_seconds = 0;
  // Through the posed keyframes, in their units and place (none when no keyframe is posed): a sample at a key's
  // frame is that key's optimized pose.
  std::optional<io::Animation> animation;
  int posed_count() const;
};

class ProjectEvaluator {
 public:
  // Loads `template_name` and its prior (`<name>.prior.json` beside it, when there is one) from `template_dir`.
  static Result<std::unique_ptr<ProjectEvaluator>> Create(const std::string& template_name,
                                                          const std::string& template_dir);

  const Skeleton& skeleton() const { return skeleton_; }

  // Everything, from the drawings.
  Evaluation Evaluate(const io::Project& project);
  // As Evaluate, after a change to pins alone (a click on a thumbnail) from keyframe `first` on: the labelings and
  // reconstructions are kept, and the keyframes from `first` on are ranked again (each one's ranking reads the
  // pose chosen before it). `evaluation` must come from the last Evaluate of this evaluator, for the project as
  // it was before the pins changed.
  void Rerank(const io::Project& project, int first, Evaluation* evaluation);
  // Only the optimization and the animation again, for a new squashiness (the slider); warm-started from the last
  // solve. `evaluation` must come from the last Evaluate of this evaluator.
  void Resolve(const io::Project& project, Evaluation* evaluation);

 private:
  ProjectEvaluator(Skeleton skeleton, DirectionPrior prior) : skeleton_(std::move(skeleton)), prior_(std::move(prior)) {}
  void Optimize(const io::Project& project, Evaluation* evaluation, bool warm);
  void Animate(const io::Project& project, Evaluation* evaluation) const;

  Skeleton skeleton_;
  DirectionPrior prior_;
  ScoringOptions scoring_;
  std::optional<KeyframeOptimizer> optimizer_;
  std::vector<int> optimized_keyframes_;  // project keyframe index of each optimizer keyframe
};

}  // namespace keysketch::app
