// Choosing a figure's labeling with the joint limits' help: a labeling under which every pose breaks the limits
// (a knee bending forwards, say) is not what the artist drew. In a side view left and right cannot be told apart
// in 2D, but under the wrong labeling the knees bend the wrong way.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/figure.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/label/labeling.h"
#include "keysketch/solve/pose_model.h"
#include "keysketch/solve/pose_search.h"
#include "keysketch/solve/reconstruction.h"

namespace keysketch {

// The search a labeling was chosen with: its reconstruction, and the model and search made on it (scored against
// the pose before and the prior). Ranking the chosen labeling against the same pose before is this search's Run,
// and need not be made again.
struct LabelingSearch {
  Reconstruction reconstruction;
  std::unique_ptr<PoseModel> model;  // reads `reconstruction`: a LabelingSearch is never moved once made
  std::optional<PoseSearch> search;
};

// Index into `labelings` of the labeling to use: among those whose best pose breaks the joint limits least, the
// one whose best pose scores best against `previous_directions` (the keyframe before's pose, unit bone
// directions) and `prior`; with no pose before, the one ChooseLabeling prefers (closest to `previous`, the
// keyframe before's labeled joints, else facing the viewer). lengths: one per bone. With a pose before, `chosen`
// (when given) receives the chosen labeling's search; else it is left empty.
int ChoosePlausibleLabeling(const Skeleton& skeleton, const Figure& figure, const std::vector<Labeling>& labelings,
                            const std::vector<Eigen::Vector2d>* previous, const std::vector<double>& lengths,
                            const ScaleOptions& scale, const ScoringOptions& scoring,
                            const std::vector<Eigen::Vector3d>& previous_directions = {},
                            const DirectionPrior* prior = nullptr, std::unique_ptr<LabelingSearch>* chosen = nullptr);

}  // namespace keysketch
