#include "keysketch/solve/sequence.h"

#include <algorithm>

#include "keysketch/solve/plausible_labeling.h"

namespace keysketch {

std::vector<Eigen::Vector3d> Keyframe::JointPositions(const Skeleton& skeleton) const {
  return keysketch::JointPositions(reconstruction, skeleton, search.best.signs);
}

namespace {

std::vector<Eigen::Vector3d> UnitDirections(const Reconstruction& r, const Skeleton& skeleton, const BoneSigns& signs) {
  std::vector<Eigen::Vector3d> directions = BoneVectors(r, skeleton, signs);
  for (auto& v : directions) {
    if (v.norm() > 0) v.normalize();
  }
  return directions;
}

}  // namespace

std::vector<Eigen::Vector3d> Keyframe::ChosenDirections(const Skeleton& skeleton) const {
  return UnitDirections(reconstruction, skeleton, search.best.signs);
}

Result<SearchResult> RankKeyframe(const Skeleton& skeleton, const Keyframe& keyframe, const BonePins& pins,
                                  const std::vector<Eigen::Vector3d>& previous, const ScoringOptions& scoring,
                                  const DirectionPrior* prior) {
  const PoseModel model(skeleton, keyframe.reconstruction, scoring, previous, prior);
  Result<PoseSearch> search = PoseSearch::Create(model);
  if (!search) return Error{search.error()};
  return search->Run(pins);
}

namespace {

// Keyframe k's labeling turned around when its choice asks for it; empty when done, else why not.
std::string TurnIfChosen(const Skeleton& skeleton, const std::vector<KeyframeChoice>& choices, size_t k,
                         const std::string& source, Keyframe* key) {
  if (k >= choices.size() || !choices[k].turn_around) return "";
  const int turned = TurnedAroundIndex(skeleton, key->labelings, key->labeling);
  if (turned < 0)
    return source + ": cannot turn the figure around: template `" + skeleton.name + "` has no left and right to swap";
  key->labeling = turned;
  return "";
}

// The labeled joints of the keyframe before keyframe k, or none for the first of a sequence not continued.
const std::vector<Eigen::Vector2d>* JointsBefore(const std::vector<Keyframe>& keyframes, size_t k,
                                                 const Keyframe* before) {
  if (k > 0) return &keyframes[k - 1].joints_px;
  return before ? &before->joints_px : nullptr;
}

// Labels first, closest to the keyframe before (or as chosen): lengths measured on the drawings need every
// keyframe labeled.
Status LabelEach(const Skeleton& skeleton, const std::vector<Figure>& figures, const std::vector<std::string>& sources,
                 const std::vector<KeyframeChoice>& choices, const Keyframe* before, std::vector<Keyframe>* keyframes) {
  for (size_t k = 0; k < figures.size(); ++k) {
    Keyframe& key = (*keyframes)[k];
    Result<std::vector<Labeling>> labelings = EnumerateLabelings(skeleton, figures[k], sources[k]);
    if (!labelings) return Error{labelings.error()};
    key.labelings = std::move(*labelings);
    const KeyframeChoice* choice = k < choices.size() ? &choices[k] : nullptr;
    if (choice && choice->labeling) {
      auto it = std::find(key.labelings.begin(), key.labelings.end(), *choice->labeling);
      if (it == key.labelings.end()) {
        return Error{sources[k] + ": the chosen labels do not match the figure's bones against template `" +
                     skeleton.name + "`"};
      }
      key.labeling = static_cast<int>(it - key.labelings.begin());
    } else {
      key.labeling = ChooseLabeling(skeleton, figures[k], key.labelings, JointsBefore(*keyframes, k, before));
      if (std::string why = TurnIfChosen(skeleton, choices, k, sources[k], &key); !why.empty()) return Error{why};
    }
    key.joints_px = LabeledJoints(figures[k], key.labelings[key.labeling]);
  }
  return {};
}

// The bone lengths the reconstruction uses, and their scale, from the source the options name.
Status SequenceLengths(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes, const SequenceOptions& options,
                       std::vector<double>* lengths, ScaleOptions* scale) {
  switch (options.lengths) {
    case LengthSource::kTemplate:
      if (!skeleton.HasRestLengths()) {
        return Error{"template `" + skeleton.name +
                     "` has no bone lengths: measure them on the drawings "
                     "(longest drawn length, or a rest-pose drawing)"};
      }
      for (const Bone& bone : skeleton.bones) lengths->push_back(bone.rest_length);
      scale->mode = ScaleMode::kRobust;
      break;
    case LengthSource::kLongestDrawn: {
      std::vector<std::vector<Eigen::Vector2d>> drawn;
      for (const Keyframe& key : keyframes) drawn.push_back(key.joints_px);
      *lengths = LengthsFromLongestDrawn(skeleton, drawn);
      *scale = {ScaleMode::kGiven, 1.0};
      break;
    }
    case LengthSource::kRestDrawing: {
      if (!options.rest_drawing) return Error{"no rest-pose drawing given for the bone lengths"};
      Result<std::vector<Labeling>> rest = EnumerateLabelings(skeleton, *options.rest_drawing, "rest-pose drawing");
      if (!rest) return Error{rest.error()};
      const Figure& figure = *options.rest_drawing;
      *lengths = LengthsFromRestDrawing(
          skeleton, LabeledJoints(figure, (*rest)[ChooseLabeling(skeleton, figure, *rest, nullptr)]));
      *scale = {ScaleMode::kGiven, 1.0};
      break;
    }
  }
  if (options.scale) *scale = *options.scale;
  for (size_t b = 0; b < lengths->size(); ++b) {
    if (!((*lengths)[b] > 0)) return Error{"bone '" + skeleton.bones[b].name + "' has zero length in every drawing"};
  }
  return {};
}

}  // namespace

Result<std::vector<Keyframe>> ReconstructSequence(const Skeleton& skeleton, const std::vector<Figure>& figures,
                                                  const std::vector<std::string>& sources,
                                                  const std::vector<KeyframeChoice>& choices,
                                                  const SequenceOptions& options) {
  std::string why;
  if (!options.scoring.Validate(&why)) return Error{"scoring options: " + why};
  const size_t count = figures.size();
  std::vector<Keyframe> keyframes(count);
  if (options.before && options.lengths == LengthSource::kLongestDrawn)
    return Error{"a sequence continued cannot measure its lengths on the keyframes"};
  if (Status labeled = LabelEach(skeleton, figures, sources, choices, options.before, &keyframes); !labeled) {
    return Error{labeled.error()};
  }
  std::vector<double> lengths;
  ScaleOptions scale;
  if (Status measured = SequenceLengths(skeleton, keyframes, options, &lengths, &scale); !measured) {
    return Error{measured.error()};
  }
  // With lengths known, prefer labelings under which some pose keeps the joint limits (a side view cannot tell
  // left from right in 2D; the knees can), then the one whose best pose follows the keyframe before's in 3D.
  // Two chains of coherence: each ranking follows the pose before as the artist left it (pins and all), each
  // labeling the pose before as drawn (no pins), so that a thumbnail click never relabels the keyframes after it.
  std::vector<Eigen::Vector3d> previous, previous_drawn;
  if (options.before) {
    previous = options.before->ChosenDirections(skeleton);
    previous_drawn = options.before->drawn_directions;
  }
  for (size_t k = 0; k < count; ++k) {
    Keyframe& key = keyframes[k];
    // The chosen labeling's search against the pose before as drawn, when the choice made one: ranking against
    // that pose is its Run, not a search made again (14% of a keyframe's instructions, docs/pose-search.md).
    std::unique_ptr<LabelingSearch> chosen;
    if (!(k < choices.size() && choices[k].labeling)) {
      key.labeling =
          ChoosePlausibleLabeling(skeleton, figures[k], key.labelings, JointsBefore(keyframes, k, options.before),
                                  lengths, scale, options.scoring, previous_drawn, options.prior, &chosen);
      const int unturned = key.labeling;
      if (std::string why = TurnIfChosen(skeleton, choices, k, sources[k], &key); !why.empty()) return Error{why};
      if (key.labeling != unturned || (chosen && !chosen->search)) chosen.reset();
      key.joints_px = LabeledJoints(figures[k], key.labelings[key.labeling]);
    }
    if (chosen) {
      key.reconstruction = chosen->reconstruction;
    } else {
      Result<Reconstruction> r = Reconstruct(skeleton, key.joints_px, lengths, scale);
      if (!r) return Error{sources[k] + ": " + r.error()};
      key.reconstruction = std::move(*r);
    }
    const BonePins free(skeleton.bone_count(), Pin::kFree);
    key.pins = free;
    if (k < choices.size() && !choices[k].pins.empty()) {
      if (choices[k].pins.size() != key.pins.size()) return Error{sources[k] + ": pins for a different template"};
      key.pins = choices[k].pins;
    }
    Result<SearchResult> ranked = chosen && previous == previous_drawn
                                      ? chosen->search->Run(key.pins)
                                      : RankKeyframe(skeleton, key, key.pins, previous, options.scoring, options.prior);
    if (!ranked) return Error{ranked.error()};
    key.search = std::move(*ranked);
    // As drawn: the ranking just made when nothing pinned it or the poses before it, else a ranking of its own.
    if (key.pins == free && previous == previous_drawn) {
      key.drawn_directions = key.ChosenDirections(skeleton);
    } else {
      Result<SearchResult> drawn =
          chosen ? chosen->search->Run(free)
                 : RankKeyframe(skeleton, key, free, previous_drawn, options.scoring, options.prior);
      if (!drawn) return Error{drawn.error()};
      key.drawn_directions = UnitDirections(key.reconstruction, skeleton, drawn->best.signs);
    }
    previous = key.ChosenDirections(skeleton);
    previous_drawn = key.drawn_directions;
  }
  return keyframes;
}

}  // namespace keysketch
