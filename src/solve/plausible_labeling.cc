#include "keysketch/solve/plausible_labeling.h"

#include <algorithm>
#include <optional>

#include "keysketch/solve/pose_search.h"

namespace keysketch {

int ChoosePlausibleLabeling(const Skeleton& skeleton, const Figure& figure, const std::vector<Labeling>& labelings,
                            const std::vector<Eigen::Vector2d>* previous, const std::vector<double>& lengths,
                            const ScaleOptions& scale, const ScoringOptions& scoring,
                            const std::vector<Eigen::Vector3d>& previous_directions, const DirectionPrior* prior,
                            std::unique_ptr<LabelingSearch>* chosen_search) {
  if (chosen_search) chosen_search->reset();
  // Each labeling's best pose, searched without pins. The limits alone decide its penalty; the prior and the
  // coherence with the pose before only rank.
  std::vector<std::optional<PoseScore>> best(labelings.size());
  std::vector<std::unique_ptr<LabelingSearch>> searches(labelings.size());
  std::optional<int64_t> least;
  const BonePins free(skeleton.bone_count(), Pin::kFree);
  SharedFactorTables shared;  // the labelings' models share all but their reconstructions
  const PoseModel* first = nullptr;
  for (size_t l = 0; l < labelings.size(); ++l) {
    Result<Reconstruction> r = Reconstruct(skeleton, LabeledJoints(figure, labelings[l]), lengths, scale);
    if (!r) continue;
    auto& s = searches[l] = std::make_unique<LabelingSearch>();
    s->reconstruction = std::move(*r);
    // With no pose before, only the penalty is read: the prior would cost a search's worth of factors for nothing.
    // The labelings' models differ only in their reconstructions: the first one's factors serve them all.
    s->model = first ? std::make_unique<PoseModel>(*first, s->reconstruction)
                     : std::make_unique<PoseModel>(skeleton, s->reconstruction, scoring, previous_directions,
                                                   previous_directions.empty() ? nullptr : prior);
    if (!first) first = s->model.get();
    Result<PoseSearch> search = PoseSearch::Create(*s->model, &shared);
    if (!search) continue;
    s->search = std::move(*search);
    best[l] = s->search->BestScore(free);
    least = std::min(least.value_or(best[l]->penalty), best[l]->penalty);
  }
  if (!least) return ChooseLabeling(skeleton, figure, labelings, previous);
  std::vector<int> plausible;
  for (size_t l = 0; l < labelings.size(); ++l) {
    if (best[l] && best[l]->penalty == *least) plausible.push_back(static_cast<int>(l));
  }
  if (!previous_directions.empty()) {
    // The labeling whose best pose follows the pose before best: a figure that turns or crosses its limbs between
    // keyframes far apart in time fools closeness in 2D, not in 3D.
    int chosen = plausible.front();
    for (int l : plausible) {
      if (best[l]->log_preference > best[chosen]->log_preference) chosen = l;
    }
    if (chosen_search) *chosen_search = std::move(searches[chosen]);
    return chosen;
  }
  std::vector<Labeling> candidates;
  for (int l : plausible) candidates.push_back(labelings[l]);
  return plausible[ChooseLabeling(skeleton, figure, candidates, previous)];
}

}  // namespace keysketch
