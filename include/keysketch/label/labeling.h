// Labeling a drawn figure against a template: every graph isomorphism from the figure's joints and bones to the
// template's, the choice among them (closest to the previous keyframe, else facing the viewer), and cycling to
// the next labeling that differs near a joint (the app's right-click).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch {

// More labelings than this are not enumerated (a figure with eight identical legs has 40320).
inline constexpr int kMaxLabelings = 4096;

// All labelings of a valid figure (ValidateFigure) against the skeleton, in a fixed order. Fails with a message
// naming `source` when the joint counts differ or no isomorphism exists ("... template `human` has 15 joints").
Result<std::vector<Labeling>> EnumerateLabelings(const Skeleton& skeleton, const Figure& figure,
                                                 const std::string& source);

// The figure's joints in template order: J points, pixels.
std::vector<Eigen::Vector2d> LabeledJoints(const Figure& figure, const Labeling& labeling);

// Index of the labeling to use. With `previous` (the previous keyframe's joints in template order, pixels), the
// one whose joints lie closest to it after both are centred; without, the one that faces the viewer: each
// left joint drawn right of its right partner, as far as possible.
int ChooseLabeling(const Skeleton& skeleton, const Figure& figure, const std::vector<Labeling>& labelings,
                   const std::vector<Eigen::Vector2d>* previous);

// The figure turned around: every joint given its left/right partner (left and right swapped, as the same lines
// drawn by a figure seen from behind). The template's mirror is an automorphism of its tree, so this is a labeling
// too. TurnedAroundIndex: its index in `labelings`, or -1 when it was not enumerated.
Labeling TurnedAround(const Skeleton& skeleton, const Labeling& labeling);
int TurnedAroundIndex(const Skeleton& skeleton, const std::vector<Labeling>& labelings, int current);

// The labeling to cycle to from `current` when the user asks near figure joint `figure_joint`: among the
// labelings giving that joint a different template joint, the one changing the fewest joints (ties: next in
// order after `current`). Returns `current` when no labeling differs there.
int NextLabelingNear(const std::vector<Labeling>& labelings, int current, int figure_joint);

}  // namespace keysketch
