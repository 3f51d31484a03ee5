// PoseSearch: the best pose, the number of poses within the limits and, for every bone, the best pose with that
// bone flipped — without enumerating 2^n poses.
//
// Every factor reads one bone, its parent bone and a few torso bones (the bones that span the body frames).
// Conditioned on the torso bones' 2^k states, the rest is a forest with pairwise factors, solved by max-sum
// (best pose and, with an outward pass, max-marginals for the flips) and sum-product (the count) in time linear
// in the bones: O(2^k · (factors + bones)). Materialising the n alternative poses is n² bits on top.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/result.h"
#include "keysketch/solve/pose_model.h"

namespace keysketch {

// The pins of a figure turned around (labeling.h's TurnedAround): each pinned bone's pin moves to its left/right
// partner, pointing the other way (the same stroke, seen from behind).
BonePins TurnedAroundPins(const Skeleton& skeleton, const BonePins& pins);

// More torso bones than this would make 2^k too large; such a template is rejected.
inline constexpr int kMaxTorsoBones = 16;

struct RankedPose {
  BoneSigns signs;
  PoseScore score;  // pins included in the penalty
  bool within_limits = false;
};

struct FlipSuggestion {
  int bone = -1;    // the flipped bone
  RankedPose pose;  // the best pose with this bone flipped, other pins kept (this bone's own pin overridden)
};

struct SearchResult {
  RankedPose best;                    // the best pose under the pins
  double valid_count = 0;             // poses within all limits and pins (exact up to 2^53)
  std::vector<FlipSuggestion> flips;  // one per bone, in bone order
};

// Factor tables shared by the searches of one keyframe's labelings, whose models are made with one skeleton,
// options, pose before and prior. A factor whose inputs are the same in two of them, bit for bit
// (PoseModel::FactorKey), gets the same values, evaluated once: when a template's left and right bones are as
// long as each other, a labeling that swaps the arms leaves every factor of the legs as it was.
class SharedFactorTables {
 public:
  // The values stored for this factor and key, or null. They stay where they are as long as this lives.
  const PoseScore* Find(int factor, const std::vector<double>& key) const;
  // Stores the values and returns where they are.
  const PoseScore* Add(int factor, std::vector<double> key, std::vector<PoseScore> values);
  int size() const { return count_; }  // tables stored

 private:
  struct Entry {
    std::vector<double> key;
    std::vector<PoseScore> values;  // its buffer stays put when entries grow
  };
  std::vector<std::vector<Entry>> by_factor_;
  int count_ = 0;
};

class PoseSearch {
 public:
  // Precomputes the factor tables of one keyframe. Fails when a factor does not fit the tree-plus-torso shape
  // or the torso needs more than kMaxTorsoBones bones. The model must outlive the search. With `shared`, a
  // factor's table is taken from it when another model of the keyframe gave the factor the same inputs, and
  // else added to it.
  static Result<PoseSearch> Create(const PoseModel& model, SharedFactorTables* shared = nullptr);

  SearchResult Run(const BonePins& pins) const;
  // The best pose's score under `pins` alone (Run's best.score): no count, no flips. Choosing a labeling compares
  // only that, for every labeling of every keyframe.
  PoseScore BestScore(const BonePins& pins) const;
  // The bones conditioned on (the torso), in bone order.
  const std::vector<int>& torso_bones() const { return torso_; }

 private:
  struct Pass;
  struct FactorTable;

  PoseSearch() = default;
  // Create's steps: the torso's slots and the forest's tree from `torso` (per bone), then each factor's table,
  // summed into the torso's or into the bone it is anchored to.
  Status PlaceBones(const Skeleton& skeleton, const std::vector<bool>& torso);
  Status AddFactorTables(const PoseModel& model, const std::vector<bool>& torso, SharedFactorTables* shared);
  // AddFactorTables' sums: the torso's own factors for every torso state, and one forest bone's for every state
  // of the torso slots they read (appended to psi_).
  void SumTorsoFactors(const std::vector<FactorTable>& tables, std::span<const int> factors);
  void SumBoneFactors(int bone, const std::vector<FactorTable>& tables, std::span<const int> factors);
  // The torso's own factors and pins in a torso state.
  PoseScore TorsoScore(uint32_t torso_state, const BonePins& pins) const;
  // The forest's pass in a torso state whose own score (TorsoScore) is `torso_score`.
  void Forward(uint32_t torso_state, const PoseScore& torso_score, const BonePins& pins, Pass* pass) const;
  void Outward(Pass* pass) const;
  BoneSigns Decode(const Pass& pass, int fixed_bone, int fixed_state) const;
  // The pass's best pose, and per forest bone whether, in its best state, the walk up from it in Decode gives
  // every ancestor its best state too (`settled`): where a flip's walk can stop.
  struct BestPose {
    BoneSigns signs;
    std::vector<bool> settled;
  };
  BestPose DecodeBest(const Pass& pass) const;
  // Decode(pass, fixed_bone, fixed_state) for a forest bone, given `best`, the pass's own: only what the fixed
  // bone reaches is decoded again. `stack` is scratch space.
  BoneSigns DecodeFromBest(const Pass& pass, const BestPose& best, int fixed_bone, int fixed_state,
                           std::vector<int>* stack) const;
  // The state of `child`'s forest parent in the best pose with `child` in `child_state`.
  int8_t BestParentState(const Pass& pass, int child, int child_state) const;

  int n_ = 0;
  std::vector<int> torso_;          // torso bones
  std::vector<int> torso_slot_;     // per bone: slot in torso_, or −1
  std::vector<int> forest_;         // non-torso bones, parents first
  std::vector<int> forest_parent_;  // per bone: parent bone when both are in the forest, else −1
  std::vector<std::vector<int>> forest_children_;
  // Per torso state, the torso's own factors summed (pins apart).
  std::vector<PoseScore> torso_sum_;
  // Per forest bone, the factors anchored on it summed (pins apart) for each state of the torso bones they read,
  // of the bone and of its forest parent: psi_[psi_start_[b] + 4 * s + 2 * xp + x], where s packs the states of
  // the torso slots psi_slots_[psi_slot_start_[b] ...] (one bit each, in order). Summed once here, not in each
  // torso state's pass: most of `human`'s bones read 3 of its 5 torso slots, 2^3 of its 2^5 states.
  std::vector<PoseScore> psi_;
  std::vector<uint32_t> psi_start_;
  std::vector<int> psi_slots_;
  std::vector<uint32_t> psi_slot_start_;  // per bone, and one past the last
  // Over the forest's bones, the sum of each one's least penalty and of its most preference: what any torso
  // state's best pose adds to the torso's own score at least (penalty) and at most (preference).
  int64_t forest_least_penalty_ = 0;
  double forest_most_preference_ = 0;
};

}  // namespace keysketch
