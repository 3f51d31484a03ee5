#include "keysketch/solve/pose_search.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <span>

namespace keysketch {

// One torso state's messages. psi[b][xp][x]: the factors anchored on bone b (with its pin) for its state x and
// its forest parent's state xp (xp = 0 when it has none).
struct PoseSearch::Pass {
  struct Bone {
    std::array<std::array<PoseScore, 2>, 2> psi;
    std::array<PoseScore, 2> inside, up, outside;
    std::array<int8_t, 2> arg_up;
    PoseScore root_value;
    std::array<double, 2> count_inside{1.0, 1.0};  // poses within the limits below the bone, per its state
  };
  uint32_t torso_state = 0;
  PoseScore torso_score;
  PoseScore total;
  std::vector<Bone> bone;  // one allocation per torso state: this runs 2^k times a keyframe
  double count = 0;
};

namespace {

PoseScore PinScore(Pin pin, int state) {
  return {pin != Pin::kFree && static_cast<int>(pin) != state ? kPinPenalty : 0, 0.0};
}

}  // namespace

BonePins TurnedAroundPins(const Skeleton& skeleton, const BonePins& pins) {
  if (pins.empty()) return pins;
  BonePins turned(pins.size(), Pin::kFree);
  for (size_t b = 0; b < pins.size(); ++b) {
    if (pins[b] == Pin::kFree) continue;
    const int partner = skeleton.bone_into_joint[skeleton.mirror_joint[skeleton.bones[b].child_joint]];
    turned[partner] = pins[b] == Pin::kToward ? Pin::kAway : Pin::kToward;
  }
  return turned;
}

namespace {

// The deepest bone of `scope` outside the torso (the first of equal depth), or -1: the bone a factor is anchored to.
int DeepestOutsideTorso(const Skeleton& skeleton, const std::vector<bool>& torso, const std::vector<int>& scope) {
  int anchor = -1;
  for (int b : scope) {
    if (!torso[b] && (anchor < 0 || skeleton.bones[b].depth > skeleton.bones[anchor].depth)) anchor = b;
  }
  return anchor;
}

// The torso: the bones spanning the body frames, plus whatever else a factor reads beyond one bone and its parent.
std::vector<bool> TorsoBones(const Skeleton& skeleton, const std::vector<Factor>& factors) {
  std::vector<bool> torso(skeleton.bone_count(), false);
  for (const BodyFrame& frame : skeleton.frames) {
    for (const auto* v : {&frame.up, &frame.lateral}) {
      for (const auto& step : v->path) torso[step.bone] = true;
    }
  }
  for (bool grew = true; grew;) {
    grew = false;
    for (const Factor& f : factors) {
      const int anchor = DeepestOutsideTorso(skeleton, torso, f.scope);
      if (anchor < 0) continue;
      for (int b : f.scope) {
        if (!torso[b] && b != anchor && b != skeleton.bones[anchor].parent_bone) {
          torso[b] = true;
          grew = true;
        }
      }
    }
  }
  return torso;
}

}  // namespace

Status PoseSearch::PlaceBones(const Skeleton& skeleton, const std::vector<bool>& torso) {
  torso_slot_.assign(n_, -1);
  for (int b = 0; b < n_; ++b) {
    if (torso[b]) {
      torso_slot_[b] = static_cast<int>(torso_.size());
      torso_.push_back(b);
    }
  }
  if (static_cast<int>(torso_.size()) > kMaxTorsoBones) {
    return Error{"template `" + skeleton.name + "`: its limits read " + std::to_string(torso_.size()) +
                 " torso bones together; at most " + std::to_string(kMaxTorsoBones) +
                 " (state limits on a bone relative to its parent bone or to the body frames)"};
  }
  forest_parent_.assign(n_, -1);
  forest_children_.assign(n_, {});
  for (int b = 0; b < n_; ++b) {
    if (torso[b]) continue;
    forest_.push_back(b);
    const int parent = skeleton.bones[b].parent_bone;
    if (parent >= 0 && !torso[parent]) {
      forest_parent_[b] = parent;
      forest_children_[parent].push_back(b);
    }
  }
  return {};
}

const PoseScore* SharedFactorTables::Find(int factor, const std::vector<double>& key) const {
  if (factor >= static_cast<int>(by_factor_.size())) return nullptr;
  for (const Entry& e : by_factor_[factor]) {
    // Bit for bit: −0 and +0 compare equal but may not evaluate alike (atan2 of a bone drawn in the plane).
    if (e.key.size() == key.size() && std::memcmp(e.key.data(), key.data(), key.size() * sizeof(double)) == 0) {
      return e.values.data();
    }
  }
  return nullptr;
}

const PoseScore* SharedFactorTables::Add(int factor, std::vector<double> key, std::vector<PoseScore> values) {
  if (factor >= static_cast<int>(by_factor_.size())) by_factor_.resize(factor + 1);
  std::vector<Entry>& entries = by_factor_[factor];
  entries.push_back({std::move(key), std::move(values)});
  ++count_;
  return entries.back().values.data();
}

// One factor's values over its scope's 2^m states (bit i = state of scope[i]), and where the torso's state, the
// anchor's and its forest parent's are read in the index.
struct PoseSearch::FactorTable {
  const PoseScore* values = nullptr;
  std::array<uint32_t, kMaxTorsoBones> slot_bit{};  // per torso slot: its index bit, 0 when not read
  uint32_t torso_slots = 0;                         // the torso slots read, one bit each
  uint32_t anchor_bit = 0;                          // index bit of the anchor bone, 0 for a torso table
  uint32_t parent_bit = 0;                          // index bit of the anchor's forest parent, 0 when not read
};

Status PoseSearch::AddFactorTables(const PoseModel& model, const std::vector<bool>& torso, SharedFactorTables* shared) {
  const Skeleton& skeleton = model.skeleton();
  const std::vector<Factor>& factors = model.factors();
  const std::vector<Eigen::Vector3d>& toward = model.toward();
  const std::vector<Eigen::Vector3d> away = BoneVectors(model.reconstruction(), skeleton, BoneSigns(n_, false));
  std::vector<Eigen::Vector3d> vectors = toward;
  std::vector<FactorTable> tables(factors.size());
  std::vector<std::vector<PoseScore>> own(shared ? 0 : factors.size());  // values no other search keeps
  std::vector<int> anchors(factors.size());
  std::vector<double> key;
  for (size_t fi = 0; fi < factors.size(); ++fi) {
    const Factor& f = factors[fi];
    const int m = static_cast<int>(f.scope.size());
    if (m > 20) return Error{"template `" + skeleton.name + "`: a limit reads " + std::to_string(m) + " bones"};
    FactorTable& table = tables[fi];
    if (shared) {
      model.FactorKey(static_cast<int>(fi), &key);
      table.values = shared->Find(static_cast<int>(fi), key);
    }
    if (!table.values) {
      std::vector<PoseScore> values(size_t{1} << m);
      for (uint32_t a = 0; a < values.size(); ++a) {
        for (int i = 0; i < m; ++i) vectors[f.scope[i]] = (a >> i & 1) ? toward[f.scope[i]] : away[f.scope[i]];
        values[a] = model.Evaluate(static_cast<int>(fi), vectors);
      }
      table.values =
          shared ? shared->Add(static_cast<int>(fi), key, std::move(values)) : (own[fi] = std::move(values)).data();
    }
    const int anchor = anchors[fi] = DeepestOutsideTorso(skeleton, torso, f.scope);
    for (int i = 0; i < m; ++i) {
      const int b = f.scope[i];
      if (torso[b]) {
        table.slot_bit[torso_slot_[b]] = 1u << i;
        table.torso_slots |= 1u << torso_slot_[b];
      } else if (b == anchor) {
        table.anchor_bit = 1u << i;
      } else {
        table.parent_bit = 1u << i;
      }
    }
  }

  // The factors by the bone they are anchored on, the torso's first, each in factor order.
  std::vector<int> by_anchor(factors.size());
  std::vector<uint32_t> anchor_start(n_ + 2, 0);
  for (int anchor : anchors) ++anchor_start[anchor + 2];
  for (int b = 0; b <= n_; ++b) anchor_start[b + 1] += anchor_start[b];
  {
    std::vector<uint32_t> next(anchor_start.begin(), anchor_start.end() - 1);
    for (size_t fi = 0; fi < factors.size(); ++fi) by_anchor[next[anchors[fi] + 1]++] = static_cast<int>(fi);
  }
  auto anchored = [&](int b) {  // b = −1: the torso's
    return std::span<const int>(by_anchor.data() + anchor_start[b + 1], by_anchor.data() + anchor_start[b + 2]);
  };

  SumTorsoFactors(tables, anchored(-1));
  psi_start_.assign(n_, 0);
  psi_slot_start_.assign(n_ + 1, 0);
  psi_slots_.clear();
  psi_.clear();
  for (int b = 0; b < n_; ++b) {
    psi_slot_start_[b] = static_cast<uint32_t>(psi_slots_.size());
    if (!torso[b]) SumBoneFactors(b, tables, anchored(b));
  }
  psi_slot_start_[n_] = static_cast<uint32_t>(psi_slots_.size());
  return {};
}

// The torso's states in Gray code order, so that from one to the next each table's index changes in one bit.
void PoseSearch::SumTorsoFactors(const std::vector<FactorTable>& tables, std::span<const int> factors) {
  const uint32_t torso_states = uint32_t{1} << torso_.size();
  torso_sum_.assign(torso_states, {});
  std::vector<uint32_t> index(factors.size(), 0);
  for (uint32_t g = 0; g < torso_states; ++g) {
    PoseScore& sum = torso_sum_[g ^ (g >> 1)];
    for (size_t i = 0; i < factors.size(); ++i) {
      const FactorTable& table = tables[factors[i]];
      if (g > 0) index[i] ^= table.slot_bit[std::countr_zero(g)];
      sum += table.values[index[i]];
    }
  }
}

void PoseSearch::SumBoneFactors(int b, const std::vector<FactorTable>& tables, std::span<const int> factors) {
  uint32_t read = 0;  // the torso slots the bone's factors read
  for (int fi : factors) read |= tables[fi].torso_slots;
  for (int slot = 0; slot < static_cast<int>(torso_.size()); ++slot) {
    if (read >> slot & 1) psi_slots_.push_back(slot);
  }
  const std::span<const int> slots(psi_slots_.data() + psi_slot_start_[b], psi_slots_.data() + psi_slots_.size());
  const int k = static_cast<int>(slots.size());
  psi_start_[b] = static_cast<uint32_t>(psi_.size());
  psi_.resize(psi_.size() + (size_t{4} << k));
  PoseScore* psi = &psi_[psi_start_[b]];
  std::vector<uint32_t> index(factors.size(), 0);
  for (uint32_t g = 0; g < (1u << k); ++g) {  // Gray code over the slots read, as for the torso
    PoseScore* sums = psi + 4 * (g ^ (g >> 1));
    for (size_t i = 0; i < factors.size(); ++i) {
      const FactorTable& table = tables[factors[i]];
      if (g > 0) index[i] ^= table.slot_bit[slots[std::countr_zero(g)]];
      for (int xp = 0; xp < 2; ++xp) {
        for (int x = 0; x < 2; ++x) {
          sums[2 * xp + x] += table.values[index[i] | (x ? table.anchor_bit : 0) | (xp ? table.parent_bit : 0)];
        }
      }
    }
  }
  int64_t least = psi[0].penalty;
  double most = psi[0].log_preference;
  for (uint32_t i = 0; i < (4u << k); ++i) {
    least = std::min(least, psi[i].penalty);
    most = std::max(most, psi[i].log_preference);
  }
  forest_least_penalty_ += least;
  forest_most_preference_ += most;
}

Result<PoseSearch> PoseSearch::Create(const PoseModel& model, SharedFactorTables* shared) {
  PoseSearch search;
  search.n_ = model.skeleton().bone_count();
  const std::vector<bool> torso = TorsoBones(model.skeleton(), model.factors());
  if (Status placed = search.PlaceBones(model.skeleton(), torso); !placed) return Error{placed.error()};
  if (Status tabled = search.AddFactorTables(model, torso, shared); !tabled) return Error{tabled.error()};
  return search;
}

PoseScore PoseSearch::TorsoScore(uint32_t t, const BonePins& pins) const {
  PoseScore score = torso_sum_[t];
  for (size_t i = 0; i < torso_.size(); ++i) score += PinScore(pins[torso_[i]], t >> i & 1);
  return score;
}

void PoseSearch::Forward(uint32_t t, const PoseScore& torso_score, const BonePins& pins, Pass* pass) const {
  pass->torso_state = t;
  pass->bone.resize(n_);
  pass->torso_score = torso_score;

  for (int b : forest_) {
    uint32_t s = 0;
    for (uint32_t i = psi_slot_start_[b]; i < psi_slot_start_[b + 1]; ++i) {
      s |= (t >> psi_slots_[i] & 1u) << (i - psi_slot_start_[b]);
    }
    const PoseScore* factors = &psi_[psi_start_[b] + 4 * s];
    // Only the sums over the children start afresh. What else a pass reads is written below; what it leaves (a
    // root's up[1], a torso bone's entry) is never read.
    pass->bone[b].inside = {};
    pass->bone[b].count_inside = {1.0, 1.0};
    auto& psi = pass->bone[b].psi;
    for (int xp = 0; xp < 2; ++xp) {
      for (int x = 0; x < 2; ++x) psi[xp][x] = PinScore(pins[b], x) + factors[2 * xp + x];
    }
  }
  PoseScore total = torso_score;
  double count = torso_score.within_limits() ? 1.0 : 0.0;
  for (auto it = forest_.rbegin(); it != forest_.rend(); ++it) {
    const int b = *it;
    const int parent = forest_parent_[b];
    const int parent_states = parent >= 0 ? 2 : 1;
    std::array<double, 2> count_up{0, 0};
    for (int xp = 0; xp < parent_states; ++xp) {
      const PoseScore s0 = pass->bone[b].psi[xp][0] + pass->bone[b].inside[0];
      const PoseScore s1 = pass->bone[b].psi[xp][1] + pass->bone[b].inside[1];
      pass->bone[b].arg_up[xp] = s1.Beats(s0) ? 1 : 0;
      pass->bone[b].up[xp] = s1.Beats(s0) ? s1 : s0;
      for (int x = 0; x < 2; ++x) {
        if (pass->bone[b].psi[xp][x].within_limits()) count_up[xp] += pass->bone[b].count_inside[x];
      }
    }
    if (parent >= 0) {
      for (int xp = 0; xp < 2; ++xp) {
        pass->bone[parent].inside[xp] += pass->bone[b].up[xp];
        pass->bone[parent].count_inside[xp] *= count_up[xp];
      }
    } else {
      pass->bone[b].root_value = pass->bone[b].up[0];
      total += pass->bone[b].up[0];
      count *= count_up[0];
    }
  }
  pass->total = total;
  pass->count = count;
}

void PoseSearch::Outward(Pass* pass) const {
  for (int b : forest_) {
    const int parent = forest_parent_[b];
    for (int x = 0; x < 2; ++x) {
      if (parent < 0) {
        pass->bone[b].outside[x] = pass->total - pass->bone[b].root_value + pass->bone[b].psi[0][x];
        continue;
      }
      PoseScore best;
      for (int xp = 0; xp < 2; ++xp) {
        const PoseScore s = pass->bone[b].psi[xp][x] + pass->bone[parent].outside[xp] + pass->bone[parent].inside[xp] -
                            pass->bone[b].up[xp];
        if (xp == 0 || s.Beats(best)) best = s;
      }
      pass->bone[b].outside[x] = best;
    }
  }
}

BoneSigns PoseSearch::Decode(const Pass& pass, int fixed_bone, int fixed_state) const {
  std::vector<int8_t> state(n_, -1);
  for (size_t i = 0; i < torso_.size(); ++i) state[torso_[i]] = pass.torso_state >> i & 1;
  std::vector<int> stack;
  auto descend = [&](int from) {  // children of already-decided bones take their best given the parent
    stack.assign(forest_children_[from].begin(), forest_children_[from].end());
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      if (state[c] >= 0) continue;
      state[c] = pass.bone[c].arg_up[state[forest_parent_[c]]];
      for (int child : forest_children_[c]) stack.push_back(child);  // not insert: a range's set-up costs more
    }
  };
  if (fixed_bone >= 0 && torso_slot_[fixed_bone] < 0) {
    state[fixed_bone] = static_cast<int8_t>(fixed_state);
    descend(fixed_bone);
    for (int child = fixed_bone; forest_parent_[child] >= 0; child = forest_parent_[child]) {
      const int p = forest_parent_[child];
      state[p] = BestParentState(pass, child, state[child]);
      descend(p);
    }
  }
  for (int b : forest_) {
    if (forest_parent_[b] < 0 && state[b] < 0) {
      state[b] = pass.bone[b].arg_up[0];
      descend(b);
    }
  }
  BoneSigns signs(n_);
  for (int b = 0; b < n_; ++b) signs[b] = state[b] == 1;
  return signs;
}

int8_t PoseSearch::BestParentState(const Pass& pass, int child, int child_state) const {
  const int p = forest_parent_[child];
  PoseScore best;
  int8_t best_xp = 0;
  for (int8_t xp = 0; xp < 2; ++xp) {
    const PoseScore s = pass.bone[child].psi[xp][child_state] + pass.bone[p].outside[xp] + pass.bone[p].inside[xp] -
                        pass.bone[child].up[xp];
    if (xp == 0 || s.Beats(best)) {
      best = s;
      best_xp = xp;
    }
  }
  return best_xp;
}

PoseSearch::BestPose PoseSearch::DecodeBest(const Pass& pass) const {
  BestPose best{Decode(pass, -1, 0), std::vector<bool>(n_, false)};
  for (int b : forest_) {  // parents first
    const int p = forest_parent_[b];
    best.settled[b] = p < 0 || (best.settled[p] && BestParentState(pass, b, best.signs[b]) == best.signs[p]);
  }
  return best;
}

// Below the fixed bone, and off its path to its tree's root, a bone's state is its arg_up given its parent's
// alone; so a bone that keeps its best state keeps its whole subtree's, and only changed bones are followed. Up
// the path, a bone back in its best state and settled keeps every ancestor's. The torso and the other trees keep
// theirs: the pass (the torso's state) is best's. The result is Decode's, bit for bit (ties included), in time
// for what changes rather than for the whole skeleton.
BoneSigns PoseSearch::DecodeFromBest(const Pass& pass, const BestPose& best, int fixed_bone, int fixed_state,
                                     std::vector<int>* stack) const {
  BoneSigns signs = best.signs;
  auto descend = [&](int from, int decided_child) {
    for (int c : forest_children_[from]) {
      if (c != decided_child) stack->push_back(c);
    }
    while (!stack->empty()) {
      const int c = stack->back();
      stack->pop_back();
      const bool state = pass.bone[c].arg_up[signs[forest_parent_[c]]] == 1;
      if (state == signs[c]) continue;
      signs[c] = state;
      for (int child : forest_children_[c]) stack->push_back(child);  // as in Decode
    }
  };
  signs[fixed_bone] = fixed_state == 1;
  descend(fixed_bone, -1);
  for (int child = fixed_bone; forest_parent_[child] >= 0; child = forest_parent_[child]) {
    if (child != fixed_bone && signs[child] == best.signs[child] && best.settled[child]) break;
    const int p = forest_parent_[child];
    signs[p] = BestParentState(pass, child, signs[child]) == 1;
    descend(p, child);
  }
  return signs;
}

PoseScore PoseSearch::BestScore(const BonePins& pins) const {
  const uint32_t torso_states = uint32_t{1} << torso_.size();
  PoseScore best;
  Pass pass;
  for (uint32_t t = 0; t < torso_states; ++t) {
    const PoseScore torso = TorsoScore(t, pins);
    if (t > 0) {
      // A torso state whose bound cannot beat the best so far is passed over (three in five of them when
      // choosing eval's labelings): the forest adds at least its least penalty and at most its most preference,
      // and the margin is far above the rounding of the sums.
      const int64_t least_penalty = torso.penalty + forest_least_penalty_;
      const double most_preference = torso.log_preference + forest_most_preference_;
      if (least_penalty > best.penalty ||
          (least_penalty == best.penalty &&
           most_preference < best.log_preference - 1e-9 * (1 + std::abs(best.log_preference)))) {
        continue;
      }
    }
    Forward(t, torso, pins, &pass);
    if (t == 0 || pass.total.Beats(best)) best = pass.total;
  }
  return best;
}

SearchResult PoseSearch::Run(const BonePins& pins) const {
  const uint32_t torso_states = uint32_t{1} << torso_.size();
  // Best over torso states of the whole pose, and of the pose with each bone in each state.
  struct Best {
    PoseScore score;
    uint32_t torso_state = 0;
    bool set = false;
  };
  std::vector<std::array<Best, 2>> marginal(n_);
  Best best;
  double count = 0;
  // Every torso state's messages are kept: decoding the best pose and the flips reads them again.
  std::vector<Pass> passes(torso_states);
  auto offer = [](Best* b, const PoseScore& s, uint32_t t) {
    if (!b->set || s.Beats(b->score)) *b = {s, t, true};
  };
  for (uint32_t t = 0; t < torso_states; ++t) {
    Pass& pass = passes[t];
    Forward(t, TorsoScore(t, pins), pins, &pass);
    Outward(&pass);
    count += pass.count;
    offer(&best, pass.total, t);
    for (size_t i = 0; i < torso_.size(); ++i) offer(&marginal[torso_[i]][t >> i & 1], pass.total, t);
    for (int b : forest_) {
      for (int x = 0; x < 2; ++x) offer(&marginal[b][x], pass.bone[b].outside[x] + pass.bone[b].inside[x], t);
    }
  }

  SearchResult result;
  result.valid_count = count;
  auto ranked = [](BoneSigns signs, PoseScore score) {
    return RankedPose{std::move(signs), score, score.within_limits()};
  };
  const BestPose best_pose = DecodeBest(passes[best.torso_state]);
  const BoneSigns& best_signs = best_pose.signs;
  result.best = ranked(best_signs, best.score);
  result.flips.resize(n_);
  std::vector<int> stack;
  stack.reserve(n_);
  for (int b = 0; b < n_; ++b) {
    const int flipped = !best_signs[b];
    const Best& m = marginal[b][flipped];
    PoseScore score = m.score;
    score.penalty -= PinScore(pins[b], flipped).penalty;  // the click overrides this bone's own pin
    const Pass& pass = passes[m.torso_state];
    BoneSigns signs = m.torso_state == best.torso_state && torso_slot_[b] < 0
                          ? DecodeFromBest(pass, best_pose, b, flipped, &stack)
                          : Decode(pass, b, flipped);
    result.flips[b] = {b, ranked(std::move(signs), score)};
  }
  return result;
}

}  // namespace keysketch
