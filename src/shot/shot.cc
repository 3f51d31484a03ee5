#include "keysketch/shot/shot.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/label/labeling.h"

namespace keysketch {

namespace {

// What an edit changed, for recomputing no more than it needs.
struct Change {
  bool drawings = true;  // anything the labelings and reconstructions read: redo everything
  int first_pins = -1;   // else: the first keyframe whose pins changed, or -1 when none did
  bool squashiness = false;
};

Change Compare(const io::Project& a, const io::Project& b) {
  Change change;
  if (a.keyframes.size() != b.keyframes.size() || a.template_name != b.template_name || a.fps != b.fps ||
      a.optimize != b.optimize || a.longest_lengths != b.longest_lengths) {
    return change;
  }
  for (size_t k = 0; k < a.keyframes.size(); ++k) {
    const io::ProjectKeyframe &x = a.keyframes[k], &y = b.keyframes[k];
    if (x.frame != y.frame || x.figure != y.figure || x.labeling != y.labeling || x.note != y.note) {
      return change;
    }
    if (x.pins != y.pins && change.first_pins < 0) change.first_pins = static_cast<int>(k);
  }
  change.drawings = false;
  change.squashiness = a.squashiness != b.squashiness;
  return change;
}

}  // namespace

int ShotResult::posed_count() const {
  return static_cast<int>(std::count_if(keyframes.begin(), keyframes.end(), [](auto& k) { return k.posed; }));
}

Result<std::unique_ptr<Shot>> Shot::Create(const std::string& template_name, const std::string& template_dir) {
  Result<Skeleton> skeleton = io::LoadSkeleton(template_name, template_dir);
  if (!skeleton) return Error{skeleton.error()};
  DirectionPrior prior;
  const std::string prior_path = template_dir + "/" + template_name + ".prior.json";
  if (std::filesystem::exists(prior_path)) {
    Result<DirectionPrior> read = io::ReadPrior(prior_path, *skeleton);
    if (!read) return Error{read.error()};
    prior = std::move(*read);
  }
  return std::unique_ptr<Shot>(new Shot(std::move(*skeleton), std::move(prior)));
}

const ShotResult& Shot::Update(const io::Project& project) {
  const Change change = project_ ? Compare(*project_, project) : Change{};
  if (change.drawings) {
    last_work_ = Work::kEverything;
    Evaluate(project);
  } else if (change.first_pins >= 0) {
    last_work_ = Work::kRerank;
    Rerank(project, change.first_pins);
  } else if (change.squashiness) {
    // Solved afresh, not warm from the last solution: the solver stops within a tolerance, so a warm start would
    // make the poses depend on the path the slider took (undo would not give back the poses it showed).
    last_work_ = Work::kResolve;
    Optimize(project);
    Animate(project);
  } else {
    last_work_ = Work::kNothing;  // image paths and other fields no result reads
  }
  project_ = project;
  return result_;
}

namespace {

// The choice a drawn keyframe is posed with, or none, with the reason in `result`: a figure the scan could not read
// keeps its place and reason until it is drawn; a drawing whose tree is not the template's says where they differ
// (the canvas marks the places); a saved labeling must be one of the figure's.
std::optional<KeyframeChoice> ChoiceToPose(const Skeleton& skeleton, const io::ProjectKeyframe& drawn,
                                           const std::string& name, KeyframeResult* result) {
  if (drawn.figure.joints_px.empty() && !drawn.note.empty()) {
    result->problem = drawn.note;
    return std::nullopt;
  }
  result->differences = CompareWithTemplate(skeleton, drawn.figure);
  if (!result->differences.empty()) {
    result->problem = result->differences.front().message;
    if (result->differences.size() > 1)
      result->problem += " (and " + std::to_string(result->differences.size() - 1) + " more)";
    result->problem[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(result->problem[0])));
    return std::nullopt;
  }
  if (Status valid = ValidateFigure(drawn.figure, name); !valid) {
    result->problem = valid.error();
    return std::nullopt;
  }
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(skeleton, drawn.figure, name);
  if (!labelings) {
    result->problem = labelings.error();
    return std::nullopt;
  }
  KeyframeChoice choice;
  if (drawn.labeling) {
    if (std::find(labelings->begin(), labelings->end(), *drawn.labeling) == labelings->end()) {
      result->problem = name + ": the saved labels are not a labeling of the figure as drawn";
      return std::nullopt;
    }
    choice.labeling = drawn.labeling;
  }
  choice.pins = drawn.pins;
  return choice;
}

}  // namespace

void Shot::Evaluate(const io::Project& project) {
  result_ = ShotResult{};
  result_.keyframes.resize(project.keyframes.size());
  std::vector<Figure> figures;
  std::vector<std::string> names;
  std::vector<KeyframeChoice> choices;
  std::vector<int> index;  // project keyframe of each figure handed on
  for (size_t k = 0; k < project.keyframes.size(); ++k) {
    const std::string name = "keyframe " + std::to_string(k + 1);
    std::optional<KeyframeChoice> choice = ChoiceToPose(skeleton_, project.keyframes[k], name, &result_.keyframes[k]);
    if (!choice) continue;
    figures.push_back(project.keyframes[k].figure);
    names.push_back(name);
    choices.push_back(std::move(*choice));
    index.push_back(static_cast<int>(k));
  }
  if (!figures.empty()) {
    SequenceOptions options;
    options.lengths = project.longest_lengths ? LengthSource::kLongestDrawn : LengthSource::kTemplate;
    options.prior = prior_.empty() ? nullptr : &prior_;
    options.scoring = scoring_;
    Result<std::vector<Keyframe>> keys = ReconstructSequence(skeleton_, figures, names, choices, options);
    for (size_t i = 0; i < index.size(); ++i) {
      KeyframeResult& result = result_.keyframes[index[i]];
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
  Optimize(project);
  Animate(project);
}

void Shot::Rerank(const io::Project& project, int first) {
  std::vector<Eigen::Vector3d> previous;  // the chosen unit bone directions of the posed keyframe before
  // A keyframe's search depends on its pins and the keyframe before's choice alone: once both are as they were,
  // its result is too, and the re-ranking moves on without searching again.
  bool previous_changed = false;
  for (size_t k = 0; k < result_.keyframes.size(); ++k) {
    KeyframeResult& result = result_.keyframes[k];
    if (!result.posed) continue;
    Keyframe& key = result.keyframe;
    if (static_cast<int>(k) >= first) {
      BonePins pins =
          project.keyframes[k].pins.empty() ? BonePins(skeleton_.bone_count(), Pin::kFree) : project.keyframes[k].pins;
      if (static_cast<int>(k) == first || previous_changed || pins != key.pins) {
        key.pins = std::move(pins);
        const PoseModel model(skeleton_, key.reconstruction, scoring_, previous, prior_.empty() ? nullptr : &prior_);
        Result<PoseSearch> search = PoseSearch::Create(model);
        if (!search) {  // cannot happen for a template that evaluated before; say so rather than keep a stale pose
          result.posed = false;
          result.problem = search.error();
          previous_changed = true;
          continue;
        }
        const BoneSigns before = key.search.best.signs;
        key.search = search->Run(key.pins);
        result.chosen = key.JointPositions(skeleton_);
        previous_changed = key.search.best.signs != before;
      } else {
        previous_changed = false;
      }
    }
    previous = BoneVectors(key.reconstruction, skeleton_, key.search.best.signs);
    for (auto& v : previous) {
      if (v.norm() > 0) v.normalize();
    }
  }
  Optimize(project);
  Animate(project);
}

void Shot::Optimize(const io::Project& project) {
  result_.optimizer_message.clear();
  result_.optimizer_seconds = 0;
  result_.optimization.reset();
  for (KeyframeResult& k : result_.keyframes) k.optimized = k.chosen;
  if (!project.optimize) return;
  std::vector<Keyframe> posed;
  std::vector<int> index;  // project keyframe of each optimized keyframe
  for (size_t k = 0; k < result_.keyframes.size(); ++k) {
    if (!result_.keyframes[k].posed) continue;
    posed.push_back(result_.keyframes[k].keyframe);
    index.push_back(static_cast<int>(k));
  }
  if (posed.empty()) return;
  OptimizerOptions options;
  options.squashiness = project.squashiness;
  Result<OptimizationResult> solved = OptimizeKeyframes(skeleton_, posed, options);
  if (!solved) {
    result_.optimizer_message = solved.error();
    return;
  }
  result_.optimizer_seconds = solved->seconds;
  result_.optimization = *solved;
  if (!solved->converged) {
    result_.optimizer_message = "optimization: " + solved->message + "; showing the unoptimized poses";
    return;
  }
  for (size_t i = 0; i < index.size(); ++i) result_.keyframes[index[i]].optimized = solved->joints[i];
}

void Shot::Animate(const io::Project& project) {
  result_.animation.reset();
  std::vector<std::vector<Eigen::Vector3d>> joints;
  animate::AnimationOptions options;
  options.fps = project.fps;
  // The animation is shown beside the keyframes' own poses: it stays in their units and where they stand, so an
  // in-between falls between its keys on screen (an export scales and places it on the ground instead).
  options.scale = 1;
  options.place_on_ground = false;
  for (size_t k = 0; k < result_.keyframes.size(); ++k) {
    if (!result_.keyframes[k].posed) continue;
    joints.push_back(result_.keyframes[k].optimized);
    options.key_frames.push_back(project.keyframes[k].frame);
  }
  if (joints.empty() || !skeleton_.has_rest_pose) return;
  Result<animate::Animation> animation = animate::MakeAnimation(skeleton_, joints, options);
  if (animation) result_.animation = std::move(*animation);
}

}  // namespace keysketch
