// Where a drawn figure and a template differ, said as a person would: pieces not joined to the figure, a figure
// that branches where the template does not, and limbs with too few or too many joints ("the limbs ending in the
// wrists have 2 joints each; template `human`'s have 3: shoulder, elbow and wrist"). Each difference names the
// drawn joints and bones it is about, so the app can mark them on the canvas.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/skeleton.h"

namespace keysketch {

struct FigureDifference {
  std::string message;      // one sentence, no file names, no JSON places
  std::vector<int> joints;  // drawn joints it is about
  std::vector<int> bones;   // drawn bones (indices into figure.bones) it is about
};

// Empty when the figure's tree is the template's (then EnumerateLabelings finds its labelings). Otherwise the
// differences found, the most useful first. Joints need not be valid (ValidateFigure) beyond indices in range.
std::vector<FigureDifference> CompareWithTemplate(const Skeleton& skeleton, const Figure& figure);

}  // namespace keysketch
