// The artist's decisions for one drawn keyframe, as plain data: which labeling of the figure (figure joint →
// template joint) and which bones are pinned toward or away from the viewer. The files that save them (projects,
// choices files) and the search that honours them both read this header.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace keysketch {

// labeling[i] = the template joint of figure joint i (a permutation of 0..J−1).
using Labeling = std::vector<int>;

// Per bone: kFree, or the direction the user pinned.
enum class Pin : int8_t { kFree = -1, kAway = 0, kToward = 1 };
using BonePins = std::vector<Pin>;

// The user's decisions for one keyframe.
struct KeyframeChoice {
  std::optional<Labeling> labeling;  // figure joint → template joint; must be one of the figure's labelings
  BonePins pins;                     // empty, or one per bone
  // Without `labeling`: the automatic labeling turned around (left and right swapped). The keyframes after it are
  // labeled closest to it, so the turn carries on to them: one action for a figure seen from behind.
  bool turn_around = false;
};

}  // namespace keysketch
