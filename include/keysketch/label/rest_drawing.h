// A character's own template from one drawing of it in its rest pose, limbs apart (the paper's future work): the
// drawing is matched to the bundled template whose tree it has, its joints take that template's names (by the
// labeling that faces the viewer: the character's left on the drawing's right), and its bone lengths are the
// drawn ones.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/label/labeling.h"

namespace keysketch {

struct RestDrawingMatch {
  int base = -1;                // index of the matched template among those given
  Labeling labeling;            // drawn joint → the base template's joint
  std::vector<double> lengths;  // per base bone: its drawn length, scaled so that they sum to the base's own
};

// Matches `rest` (named `source` in messages) to the first of `templates` whose tree it has. A drawing that fits
// none says where it differs from the closest ("rest.json: ... the limb ending in the ankle has 1 joint; ...").
// Bones are taken as drawn in the image plane, as a rest drawing is; a bone drawn shorter than a pixel is refused.
Result<RestDrawingMatch> MatchRestDrawing(const std::vector<const Skeleton*>& templates, const Figure& rest,
                                          const std::string& source);

}  // namespace keysketch
