#include "keysketch/solve/brute_force.h"
#include "keysketch/core/check.h"

namespace keysketch {

SearchResult BruteForceSearch(const PoseModel& model, const BonePins& pins) {
  const int n = model.bone_count();
  KS_CHECK(n <= kMaxBruteForceBones, "too many bones to enumerate");
  const uint32_t count = uint32_t{1} << n;
  std::vector<PoseScore> scores(count);
  BoneSigns signs(n);
  SearchResult result;
  uint32_t best = 0;
  for (uint32_t p = 0; p < count; ++p) {
    PoseScore s;
    for (int b = 0; b < n; ++b) {
      signs[b] = p >> b & 1;
      if (pins[b] != Pin::kFree && static_cast<int>(pins[b]) != static_cast<int>(signs[b])) s.penalty += kPinPenalty;
    }
    s += model.Score(signs);
    scores[p] = s;
    if (s.within_limits()) result.valid_count += 1;
    if (p == 0 || s.Beats(scores[best])) best = p;
  }
  auto pose = [n](uint32_t p, PoseScore s) {
    RankedPose r;
    r.signs.resize(n);
    for (int b = 0; b < n; ++b) r.signs[b] = p >> b & 1;
    r.score = s;
    r.within_limits = s.within_limits();
    return r;
  };
  result.best = pose(best, scores[best]);
  for (int b = 0; b < n; ++b) {
    const uint32_t flipped_bit = (~best >> b & 1) << b;
    bool set = false;
    uint32_t arg = 0;
    PoseScore arg_score;
    for (uint32_t p = 0; p < count; ++p) {
      if ((p & (uint32_t{1} << b)) != flipped_bit) continue;
      PoseScore s = scores[p];
      if (pins[b] != Pin::kFree && static_cast<uint32_t>(pins[b]) != (p >> b & 1))
        s.penalty -= kPinPenalty;  // this bone's own pin is overridden by the flip
      if (!set || s.Beats(arg_score)) {
        set = true;
        arg = p;
        arg_score = s;
      }
    }
    result.flips.push_back({b, pose(arg, arg_score)});
  }
  return result;
}

}  // namespace keysketch
