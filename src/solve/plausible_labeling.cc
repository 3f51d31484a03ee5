#include "keysketch/solve/plausible_labeling.h"

#include <limits>

#include "keysketch/solve/pose_search.h"

namespace keysketch {

int ChoosePlausibleLabeling(const Skeleton& skeleton, const Figure& figure, const std::vector<Labeling>& labelings,
                            const std::vector<Eigen::Vector2d>* previous, const std::vector<double>& lengths,
                            const ScaleOptions& scale, const ScoringOptions& scoring) {
  std::vector<int64_t> penalty(labelings.size(), std::numeric_limits<int64_t>::max());
  int64_t least = std::numeric_limits<int64_t>::max();
  const BonePins free(skeleton.bone_count(), Pin::kFree);
  for (size_t l = 0; l < labelings.size(); ++l) {
    Result<Reconstruction> r = Reconstruct(skeleton, LabeledJoints(figure, labelings[l]), lengths, scale);
    if (!r) continue;
    const PoseModel model(skeleton, *r, scoring);
    Result<PoseSearch> search = PoseSearch::Create(model);
    if (!search) continue;
    penalty[l] = search->Run(free).best.score.penalty;
    least = std::min(least, penalty[l]);
  }
  std::vector<Labeling> plausible;
  std::vector<int> index;
  for (size_t l = 0; l < labelings.size(); ++l) {
    if (penalty[l] == least) {
      plausible.push_back(labelings[l]);
      index.push_back(static_cast<int>(l));
    }
  }
  if (plausible.empty()) return ChooseLabeling(skeleton, figure, labelings, previous);
  return index[ChooseLabeling(skeleton, figure, plausible, previous)];
}

}  // namespace keysketch
