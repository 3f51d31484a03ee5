#include "project_evaluation.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/label/labeling.h"

namespace keysketch::app {

int Evaluation::posed_count() const {
  return static_cast<int>(std::count_if(keyframes.begin(), keyframes.end(), [](auto& k) { return k.posed; }));
}

Result<std::unique_ptr<ProjectEvaluator>> ProjectEvaluator::Create(const std::string& template_name,
                                                                   const std::string& template_dir) {
  Result<Skeleton> skeleton = io::LoadSkeleton(template_name, template_dir);
  if (!skeleton) return Error{skeleton.error()};
  DirectionPrior prior;
  const std::string prior_path = template_dir + "/" + template_name + ".prior.json";
  if (std::filesystem::exists(prior_path)) {
    Result<DirectionPrior> read = io::ReadPrior(prior_path, *skeleton);
    if (!read) return Error{read.error()};
    prior = std::move(*read);
  }
  return std::unique_ptr<ProjectEvaluator>(new ProjectEvaluator(std::move(*skeleton), std::move(prior)));
}

Evaluation ProjectEvaluator::Evaluate(const io::Project& project) {
  Evaluation evaluation;
  evaluation.keyframes.resize(project.keyframes.size());
  std::vector<Figure> figures;
  std::vector<std::string> names;
  std::vector<KeyframeChoice> choices;
  std::vector<int> index;  // project keyframe of each figure handed on
  for (size_t k = 0; k < project.keyframes.size(); ++k) {
    const io::ProjectKeyframe& drawn = project.keyframes[k];
    KeyframeResult& result = evaluation.keyframes[k];
    const std::string name = "keyframe " + std::to_string(k + 1);
    // A drawing whose tree is not the template's says where they differ (the canvas marks the places).
    result.differences = CompareWithTemplate(skeleton_, drawn.figure);
    if (!result.differences.empty()) {
      result.problem = result.differences.front().message;
      if (result.differences.size() > 1) result.problem += " (and " + std::to_string(result.differences.size() - 1) + " more)";
      result.problem[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(result.problem[0])));
      continue;
    }
    if (Status valid = ValidateFigure(drawn.figure, name); !valid) {
      result.problem = valid.error();
      continue;
    }
    Result<std::vector<Labeling>> labelings = EnumerateLabelings(skeleton_, drawn.figure, name);
    if (!labelings) {
      result.problem = labelings.error();
      continue;
    }
    KeyframeChoice choice;
    if (drawn.labeling) {
      if (std::find(labelings->begin(), labelings->end(), *drawn.labeling) == labelings->end()) {
        result.problem = name + ": the saved labels are not a labeling of the figure as drawn";
        continue;
      }
      choice.labeling = drawn.labeling;
    }
    choice.pins = drawn.pins;
    figures.push_back(drawn.figure);
    names.push_back(name);
    choices.push_back(std::move(choice));
    index.push_back(static_cast<int>(k));
  }
  if (!figures.empty()) {
    SequenceOptions options;
    options.lengths = project.longest_lengths ? LengthSource::kLongestDrawn : LengthSource::kTemplate;
    options.prior = prior_.empty() ? nullptr : &prior_;
    options.scoring = scoring_;
    Result<std::vector<Keyframe>> keys = ReconstructSequence(skeleton_, figures, names, choices, options);
    for (size_t i = 0; i < index.size(); ++i) {
      KeyframeResult& result = evaluation.keyframes[index[i]];
      if (!keys) {
        result.problem = keys.error();
        continue;
      }
      result.posed = true;
      result.keyframe = std::move((*keys)[i]);
      result.chosen = result.keyframe.JointPositions(skeleton_);
      result.optimized = result.chosen;
    }
  }
  Optimize(project, &evaluation, /*warm=*/false);
  Animate(project, &evaluation);
  return evaluation;
}

void ProjectEvaluator::Rerank(const io::Project& project, int first, Evaluation* evaluation) {
  std::vector<Eigen::Vector3d> previous;  // the chosen unit bone directions of the posed keyframe before
  for (size_t k = 0; k < evaluation->keyframes.size(); ++k) {
    KeyframeResult& result = evaluation->keyframes[k];
    if (!result.posed) continue;
    Keyframe& key = result.keyframe;
    if (static_cast<int>(k) >= first) {
      key.pins = project.keyframes[k].pins.empty() ? BonePins(skeleton_.bone_count(), Pin::kFree)
                                                   : project.keyframes[k].pins;
      const PoseModel model(skeleton_, key.reconstruction, scoring_, previous, prior_.empty() ? nullptr : &prior_);
      Result<PoseSearch> search = PoseSearch::Create(model);
      if (!search) {  // cannot happen for a template that evaluated before; say so rather than keep a stale pose
        result.posed = false;
        result.problem = search.error();
        continue;
      }
      key.search = search->Run(key.pins);
      result.chosen = key.JointPositions(skeleton_);
    }
    previous = BoneVectors(key.reconstruction, skeleton_, key.search.best.signs);
    for (auto& v : previous) {
      if (v.norm() > 0) v.normalize();
    }
  }
  Optimize(project, evaluation, /*warm=*/false);
  Animate(project, evaluation);
}

void ProjectEvaluator::Resolve(const io::Project& project, Evaluation* evaluation) {
  Optimize(project, evaluation, /*warm=*/true);
  Animate(project, evaluation);
}

void ProjectEvaluator::Optimize(const io::Project& project, Evaluation* evaluation, bool warm) {
  evaluation->optimizer_message.clear();
  evaluation->optimizer_seconds = 0;
  for (KeyframeResult& k : evaluation->keyframes) k.optimized = k.chosen;
  if (!warm) {
    optimizer_.reset();
    optimized_keyframes_.clear();
    if (!project.optimize) return;
    std::vector<Keyframe> posed;
    for (size_t k = 0; k < evaluation->keyframes.size(); ++k) {
      if (!evaluation->keyframes[k].posed) continue;
      posed.push_back(evaluation->keyframes[k].keyframe);
      optimized_keyframes_.push_back(static_cast<int>(k));
    }
    if (posed.empty()) return;
    OptimizerOptions options;
    options.squashiness = project.squashiness;
    Result<KeyframeOptimizer> optimizer = KeyframeOptimizer::Create(skeleton_, posed, options);
    if (!optimizer) {
      evaluation->optimizer_message = optimizer.error();
      return;
    }
    optimizer_.emplace(std::move(*optimizer));
  }
  if (!optimizer_ || !project.optimize) return;
  OptimizationResult solved = optimizer_->Solve(project.squashiness);
  evaluation->optimizer_seconds = solved.seconds;
  if (!solved.converged) {
    evaluation->optimizer_message = "optimization: " + solved.message + "; showing the unoptimized poses";
    return;
  }
  for (size_t i = 0; i < optimized_keyframes_.size(); ++i) {
    evaluation->keyframes[optimized_keyframes_[i]].optimized = solved.joints[i];
  }
}

void ProjectEvaluator::Animate(const io::Project& project, Evaluation* evaluation) const {
  evaluation->animation.reset();
  std::vector<std::vector<Eigen::Vector3d>> joints;
  io::AnimationOptions options;
  options.fps = project.fps;
  // The animation is shown beside the keyframes' own poses: it stays in their units and where they stand, so an
  // in-between falls between its keys on screen (an export scales and places it on the ground instead).
  options.scale = 1;
  options.place_on_ground = false;
  for (size_t k = 0; k < evaluation->keyframes.size(); ++k) {
    if (!evaluation->keyframes[k].posed) continue;
    joints.push_back(evaluation->keyframes[k].optimized);
    options.key_frames.push_back(project.keyframes[k].frame);
  }
  if (joints.empty() || !skeleton_.has_rest_pose) return;
  Result<io::Animation> animation = io::MakeAnimation(skeleton_, joints, options);
  if (animation) evaluation->animation = std::move(*animation);
}

}  // namespace keysketch::app
