// Choosing the template from the drawing (`--template auto`): among candidate templates in order of preference,
// the first whose tree every drawn figure is isomorphic to. Half-drawn figures are the caller's to leave out.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch {

// The order templates are tried in: `human` first, the template most drawings are of (a page image is read once
// per template tried), then the most joints first. A strict weak order for std::stable_sort.
bool TriedBefore(const Skeleton& a, const Skeleton& b);

// Why `figures` do not all fit `skeleton`: the first that does not, named by `names`, and where it differs
// ("key 2: the 2 limbs ending in the wrists have 3 joints each; ..."); empty when they all fit.
std::string TemplateMisfit(const Skeleton& skeleton, const std::vector<Figure>& figures,
                           const std::vector<std::string>& names);

// The index of the first template in `templates` that every one of `figures` fits (EnumerateLabelings finds a
// labeling). `names` names each figure in messages (a file, "keyframe 3"). With no figure, the first template.
// When none fits all, one line saying so: for each template, the first figure that does not fit and where it
// differs, in a person's words ("walk_03.json fits no template: human: the drawing has 11 joints ...").
Result<int> ChooseTemplate(const std::vector<const Skeleton*>& templates, const std::vector<Figure>& figures,
                           const std::vector<std::string>& names);

}  // namespace keysketch
