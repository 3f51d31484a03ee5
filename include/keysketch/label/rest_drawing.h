// A character's own template from one drawing of it in its rest pose, limbs apart (the paper's future work): the
// drawing is matched to the bundled template whose tree it has, its joints take that template's names (by the
// labeling that faces the viewer: the character's left on the drawing's right), and its bone lengths are the
// drawn ones. A drawing with a limb or two beyond every template's tree (a tail, a third arm) is matched to the
// template it has without them; those bones are the character's own.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/label/labeling.h"

namespace keysketch {

struct RestDrawingMatch {
  int base = -1;                // index of the matched template among those given
  Labeling labeling;            // per drawn joint: the base template's joint, or -1 for a joint beyond its tree
  std::vector<double> lengths;  // per base bone: its drawn length, scaled so that they sum to the base's own
  // The bones beyond the base's tree, parents first: (parent, child) drawn joints, the parent on the base's tree
  // or an earlier extra bone's child; and each one's drawn length, in the scale of `lengths`.
  std::vector<std::pair<int, int>> extra_bones;
  std::vector<double> extra_lengths;
};

// Matches `rest` (named `source` in messages) to the first of `templates` whose tree it has, else to the first
// whose tree it has without one or two of its limbs (each from a leaf to the joint where it branches off). A
// drawing that fits none either way says where it differs from the closest ("rest.json: ... the limb ending in the
// ankle has 1 joint; ..."). Bones are taken as drawn in the image plane, as a rest drawing is; a bone drawn
// shorter than a pixel is refused.
Result<RestDrawingMatch> MatchRestDrawing(const std::vector<const Skeleton*>& templates, const Figure& rest,
                                          const std::string& source);

}  // namespace keysketch
