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
  bool everything = true;  // a setting the labelings and reconstructions read, or the number of keyframes
  int first_drawn = -1;    // else: the first keyframe whose drawing, frame, labeling or note changed, or -1
  int first_pins = -1;     // the first keyframe whose pins changed, or -1
  bool solve = false;      // whether the optimization's settings changed
};

Change Compare(const io::Project& a, const io::Project& b) {
  Change change;
  if (a.keyframes.size() != b.keyframes.size() || a.template_name != b.template_name ||
      a.template_file != b.template_file || a.fps != b.fps || a.longest_lengths != b.longest_lengths) {
    return change;
  }
  change.everything = false;
  for (size_t k = a.keyframes.size(); k-- > 0;) {
    const io::ProjectKeyframe &x = a.keyframes[k], &y = b.keyframes[k];
    if (x.frame != y.frame || x.figure != y.figure || x.labeling != y.labeling || x.note != y.note)
      change.first_drawn = static_cast<int>(k);
    if (x.pins != y.pins) change.first_pins = static_cast<int>(k);
  }
  change.solve = a.squashiness != b.squashiness || a.optimize != b.optimize;
  return change;
}

}  // namespace

int ShotResult::posed_count() const {
  return static_cast<int>(std::count_if(keyframes.begin(), keyframes.end(), [](auto& k) { return k.posed; }));
}

Result<std::unique_ptr<Shot>> Shot::Create(const std::string& template_name_or_path, const std::string& template_dir) {
  Result<Skeleton> skeleton = io::LoadSkeleton(template_name_or_path, template_dir);
  if (!skeleton) return Error{skeleton.error()};
  DirectionPrior prior;
  const std::string prior_path = io::PriorFilePath(template_name_or_path, template_dir);
  if (std::filesystem::exists(prior_path)) {
    Result<DirectionPrior> read = io::ReadPrior(prior_path, *skeleton);
    if (!read) return Error{read.error()};
    prior = std::move(*read);
  }
  return Create(std::move(*skeleton), std::move(prior));
}

std::unique_ptr<Shot> Shot::Create(Skeleton skeleton, DirectionPrior prior, ScoringOptions scoring) {
  return std::unique_ptr<Shot>(new Shot(std::move(skeleton), std::move(prior), scoring));
}

std::vector<Eigen::Vector3d> Shot::DirectionsBefore(int k) const {
  for (int before = k - 1; before >= 0; --before) {
    if (result_.keyframes[before].posed) return result_.keyframes[before].keyframe.ChosenDirections(skeleton_);
  }
  return {};
}

Result<SearchResult> Shot::RankWith(int k, const BonePins& pins) const {
  if (k < 0 || k >= static_cast<int>(result_.keyframes.size()) || !result_.keyframes[k].posed)
    return Error{"keyframe " + std::to_string(k + 1) + " is not posed"};
  if (pins.size() != static_cast<size_t>(skeleton_.bone_count())) return Error{"pins for a different template"};
  return RankKeyframe(skeleton_, result_.keyframes[k].keyframe, pins, DirectionsBefore(k), scoring_, prior());
}

const ShotResult& Shot::Update(const io::Project& project) {
  const Change change = project_ ? Compare(*project_, project) : Change{};
  if (change.everything) {
    last_work_ = Work::kEverything;
    Evaluate(project, 0);
  } else if (change.first_drawn >= 0) {
    // Lengths measured over the keyframes change with any of them; else a keyframe depends on those before it.
    const int first = project.longest_lengths  ? 0
                      : change.first_pins >= 0 ? std::min(change.first_drawn, change.first_pins)
                                               : change.first_drawn;
    last_work_ = first == 0 ? Work::kEverything : Work::kRedraw;
    Evaluate(project, first);
  } else if (change.first_pins >= 0) {
    last_work_ = Work::kRerank;
    Rerank(project, change.first_pins);
  } else if (change.solve) {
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

void Shot::Evaluate(const io::Project& project, int first) {
  // The keyframes before `first` are kept, unless the last sequence failed: its error is every keyframe's.
  if (sequence_failed_) first = 0;
  sequence_failed_ = false;
  const Keyframe* before = nullptr;  // the last posed keyframe before `first`, which the sequence continues from
  if (first == 0) {
    result_ = ShotResult{};
    result_.keyframes.resize(project.keyframes.size());
  } else {
    std::fill(result_.keyframes.begin() + first, result_.keyframes.end(), KeyframeResult{});
    for (int k = first - 1; k >= 0 && !before; --k) {
      if (result_.keyframes[k].posed) before = &result_.keyframes[k].keyframe;
    }
  }
  std::vector<Figure> figures;
  std::vector<std::string> names;
  std::vector<KeyframeChoice> choices;
  std::vector<int> index;  // project keyframe of each figure handed on
  for (size_t k = first; k < project.keyframes.size(); ++k) {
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
    options.prior = prior();
    options.scoring = scoring_;
    options.before = before;
    Result<std::vector<Keyframe>> keys = ReconstructSequence(skeleton_, figures, names, choices, options);
    if (!keys && first > 0) return Evaluate(project, 0);  // as a fresh shot says it: on every keyframe
    sequence_failed_ = !keys;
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
  // A keyframe's search depends on its pins and the keyframe before's choice alone: once both are as they were,
  // its result is too, and the re-ranking moves on without searching again. The labelings follow the poses as
  // drawn, without pins (Keyframe::drawn_directions): no pin changes them.
  bool previous_changed = false;
  for (size_t k = first; k < result_.keyframes.size(); ++k) {
    KeyframeResult& result = result_.keyframes[k];
    if (!result.posed) continue;
    Keyframe& key = result.keyframe;
    BonePins pins =
        project.keyframes[k].pins.empty() ? BonePins(skeleton_.bone_count(), Pin::kFree) : project.keyframes[k].pins;
    if (static_cast<int>(k) != first && !previous_changed && pins == key.pins) continue;
    Result<SearchResult> ranked =
        RankKeyframe(skeleton_, key, pins, DirectionsBefore(static_cast<int>(k)), scoring_, prior());
    if (!ranked) {  // cannot happen for a template that evaluated before; say so rather than keep a stale pose
      result.posed = false;
      result.problem = ranked.error();
      previous_changed = true;
      continue;
    }
    key.pins = std::move(pins);
    previous_changed = ranked->best.signs != key.search.best.signs;
    key.search = std::move(*ranked);
    result.chosen = key.JointPositions(skeleton_);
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
