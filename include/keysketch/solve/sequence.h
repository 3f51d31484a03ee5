// A sequence of drawn keyframes from figures to ranked 3D poses: label each keyframe (closest to the previous,
// else facing the viewer), fix bone lengths, reconstruct, and rank with coherence to the previous keyframe's
// chosen pose, honouring the user's choices (labeling, pinned bones).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/label/labeling.h"
#include "keysketch/solve/pose_model.h"
#include "keysketch/solve/pose_search.h"
#include "keysketch/solve/reconstruction.h"

namespace keysketch {

enum class LengthSource {
  kTemplate,      // the template's rest lengths
  kLongestDrawn,  // each bone's longest drawn length over the keyframes (pixels; scale 1)
  kRestDrawing,   // a rest-pose figure drawn parallel to the image plane (pixels; scale 1)
};

struct Keyframe {
  std::vector<Labeling> labelings;         // every labeling of the figure
  int labeling = 0;                        // the one in use
  std::vector<Eigen::Vector2d> joints_px;  // the figure's joints in template order, pixels
  Reconstruction reconstruction;
  BonePins pins;
  SearchResult search;  // search.best is the keyframe's pose
  // The best pose's unit bone directions without pins, ranked coherent with the keyframe before's own: what the
  // next keyframe's labeling follows. Free of pins, so a thumbnail click relabels no keyframe after it.
  std::vector<Eigen::Vector3d> drawn_directions;
  std::vector<Eigen::Vector3d> JointPositions(const Skeleton& skeleton) const;
  // The chosen pose's unit bone directions: what the next keyframe's ranking is coherent with.
  std::vector<Eigen::Vector3d> ChosenDirections(const Skeleton& skeleton) const;
};

struct SequenceOptions {
  LengthSource lengths = LengthSource::kTemplate;
  std::optional<Figure> rest_drawing;  // for kRestDrawing
  // Scale: when unset, kRobust for template lengths and 1 (kGiven) for lengths measured on drawings.
  std::optional<ScaleOptions> scale;
  ScoringOptions scoring;
  const DirectionPrior* prior = nullptr;  // learned bone-direction densities (must outlive the call), or none
  // A sequence continued: the keyframe before the first figure, already posed (the first is labeled closest to its
  // joints and ranked coherent with its pose), or none. Lengths measured over the keyframes (kLongestDrawn) would
  // leave it out: not with those.
  const Keyframe* before = nullptr;
};

// The keyframe's reconstruction ranked under `pins`, coherent with `previous` (the keyframe before's
// ChosenDirections, or empty for the first) and scored with `prior` when given.
Result<SearchResult> RankKeyframe(const Skeleton& skeleton, const Keyframe& keyframe, const BonePins& pins,
                                  const std::vector<Eigen::Vector3d>& previous, const ScoringOptions& scoring,
                                  const DirectionPrior* prior);

// `sources` name the figures in messages (one per figure). Fails on the first keyframe that cannot be labeled
// or reconstructed, naming it.
Result<std::vector<Keyframe>> ReconstructSequence(const Skeleton& skeleton, const std::vector<Figure>& figures,
                                                  const std::vector<std::string>& sources,
                                                  const std::vector<KeyframeChoice>& choices,
                                                  const SequenceOptions& options);

}  // namespace keysketch
