#include "keysketch/label/rest_drawing.h"

#include "keysketch/label/template_choice.h"

namespace keysketch {

Result<RestDrawingMatch> MatchRestDrawing(const std::vector<const Skeleton*>& templates, const Figure& rest,
                                          const std::string& source) {
  if (Status valid = ValidateFigure(rest, source); !valid) return Error{valid.error()};
  Result<int> chosen = ChooseTemplate(templates, {rest}, {source});
  if (!chosen) return Error{chosen.error()};
  const Skeleton& base = *templates[*chosen];
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(base, rest, source);
  if (!labelings) return Error{labelings.error()};
  RestDrawingMatch match;
  match.base = *chosen;
  match.labeling = (*labelings)[ChooseLabeling(base, rest, *labelings, nullptr)];
  // Template joint → drawn joint, to measure each template bone on the drawing.
  std::vector<int> drawn(base.joint_count(), -1);
  for (size_t j = 0; j < match.labeling.size(); ++j) drawn[match.labeling[j]] = static_cast<int>(j);
  double drawn_total = 0, base_total = 0;
  for (const Bone& bone : base.bones) {
    const double length = (rest.joints_px[drawn[bone.child_joint]] - rest.joints_px[drawn[bone.parent_joint]]).norm();
    if (length < 1) {
      return Error{source + ": bone " + bone.name + " is drawn " +
                   (length == 0 ? "with no length" : "under a pixel long") +
                   "; a rest drawing shows every bone at its length"};
    }
    match.lengths.push_back(length);
    drawn_total += length;
    base_total += bone.rest_length;
  }
  // As big as the matched template (a drawing's pixels are not metres); without its lengths, in pixels.
  const double scale = base_total > 0 ? base_total / drawn_total : 1.0;
  for (double& l : match.lengths) l *= scale;
  return match;
}

}  // namespace keysketch
