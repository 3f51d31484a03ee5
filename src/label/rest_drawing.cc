#include "keysketch/label/rest_drawing.h"

#include <algorithm>
#include <optional>

#include "figure_tree.h"
#include "keysketch/label/template_choice.h"

namespace keysketch {
namespace {

using label::internal::Limb;
using label::internal::Neighbours;

Neighbours NeighboursOf(const Figure& figure) {
  return label::internal::NeighboursOf(static_cast<int>(figure.joints_px.size()), figure.bones);
}

// The figure's limbs that could be left out: from each free end, the joints up to (not including) the first that
// branches into three or more; none when the figure does not branch.
std::vector<std::vector<int>> LeafLimbs(const Figure& figure) {
  std::vector<int> joints(figure.joints_px.size());
  for (size_t j = 0; j < joints.size(); ++j) joints[j] = static_cast<int>(j);
  std::vector<std::vector<int>> limbs;
  for (Limb& limb : label::internal::Limbs(NeighboursOf(figure), joints)) {
    if (limb.branch >= 0) limbs.push_back(std::move(limb.joints));
  }
  return limbs;
}

// The figure without the joints marked in `leave_out`, and each kept joint's index in the figure.
Figure Without(const Figure& figure, const std::vector<bool>& leave_out, std::vector<int>* kept) {
  Figure part;
  std::vector<int> index(figure.joints_px.size(), -1);
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    if (leave_out[j]) continue;
    index[j] = static_cast<int>(part.joints_px.size());
    part.joints_px.push_back(figure.joints_px[j]);
    kept->push_back(static_cast<int>(j));
  }
  for (const auto& [a, b] : figure.bones) {
    if (index[a] >= 0 && index[b] >= 0) part.bones.emplace_back(index[a], index[b]);
  }
  return part;
}

struct Fit {
  int base = -1;
  std::vector<bool> extra;  // per drawn joint: beyond the base's tree
  std::vector<int> kept;    // the drawn joint of each joint of the part that fits
  Labeling labeling;        // the part's labeling
  double agreement = 0;     // RestAgreement of that labeling
};

// How well a labeled drawing shows the template's rest pose, as a rest drawing does: the sum over the template's
// bones of the cosine between the drawn direction and the rest direction in the image plane (x right, y up). It
// tells a drawing from the same drawing upside down, whose tree can fit as well once a limb is left out (a tail
// taken for the head).
double RestAgreement(const Skeleton& base, const Figure& part, const Labeling& labeling) {
  if (!base.has_rest_pose) return 0;
  std::vector<int> drawn(base.joint_count(), -1);
  for (size_t j = 0; j < labeling.size(); ++j) drawn[labeling[j]] = static_cast<int>(j);
  double sum = 0;
  for (size_t b = 0; b < base.bones.size(); ++b) {
    const Eigen::Vector2d d =
        part.joints_px[drawn[base.bones[b].child_joint]] - part.joints_px[drawn[base.bones[b].parent_joint]];
    const Eigen::Vector2d rest = base.rest_pose.direction[b].head<2>();
    if (d.norm() > 0 && rest.norm() > 0) sum += Eigen::Vector2d(d.x(), -d.y()).normalized().dot(rest.normalized());
  }
  return sum;
}

// The template the drawing fits without the joints marked `extra`, and its labeling; none when it fits none.
std::optional<Fit> FitLeaving(const std::vector<const Skeleton*>& templates, const Figure& rest,
                              const std::string& source, std::vector<bool> extra) {
  Fit fit;
  fit.extra = std::move(extra);
  const Figure part = Without(rest, fit.extra, &fit.kept);
  Result<int> chosen = ChooseTemplate(templates, {part}, {source});
  if (!chosen) return std::nullopt;
  fit.base = *chosen;
  const Skeleton& base = *templates[fit.base];
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(base, part, source);
  if (!labelings || labelings->empty()) return std::nullopt;
  fit.labeling = (*labelings)[ChooseLabeling(base, part, *labelings, nullptr)];
  fit.agreement = RestAgreement(base, part, fit.labeling);
  return fit;
}

// The template the drawing fits whole, else without the fewest of its leaf limbs (one, then two), the limbs left
// out those that leave the drawing most like the template's rest pose; none when neither.
std::optional<Fit> FitWithoutLimbs(const std::vector<const Skeleton*>& templates, const Figure& rest,
                                   const std::string& source) {
  if (std::optional<Fit> whole = FitLeaving(templates, rest, source, std::vector<bool>(rest.joints_px.size()))) {
    return whole;
  }
  const std::vector<std::vector<int>> limbs = LeafLimbs(rest);
  std::optional<Fit> best;
  auto try_leaving = [&](std::initializer_list<size_t> out) {
    std::vector<bool> extra(rest.joints_px.size(), false);
    for (size_t l : out) {
      for (int j : limbs[l]) extra[j] = true;
    }
    std::optional<Fit> fit = FitLeaving(templates, rest, source, std::move(extra));
    if (fit && (!best || fit->agreement > best->agreement)) best = std::move(fit);
  };
  for (size_t a = 0; a < limbs.size(); ++a) try_leaving({a});
  for (size_t a = 0; a < limbs.size() && !best; ++a) {
    for (size_t b = a + 1; b < limbs.size(); ++b) try_leaving({a, b});
  }
  return best;
}

// The drawn bones that touch an extra joint, each from the joint nearer the base's tree, parents first.
std::vector<std::pair<int, int>> ExtraBones(const Figure& rest, const std::vector<bool>& extra) {
  const Neighbours next = NeighboursOf(rest);
  std::vector<std::pair<int, int>> bones;
  std::vector<bool> seen(extra.size(), false);
  std::vector<int> frontier;
  for (size_t j = 0; j < extra.size(); ++j) {
    if (!extra[j]) frontier.push_back(static_cast<int>(j)), seen[j] = true;
  }
  for (size_t i = 0; i < frontier.size(); ++i) {
    for (const auto& [k, bone] : next[frontier[i]]) {
      if (seen[k]) continue;
      seen[k] = true;
      bones.emplace_back(frontier[i], k);
      frontier.push_back(k);
    }
  }
  return bones;
}

}  // namespace

Result<RestDrawingMatch> MatchRestDrawing(const std::vector<const Skeleton*>& templates, const Figure& rest,
                                          const std::string& source) {
  if (Status valid = ValidateFigure(rest, source); !valid) return Error{valid.error()};
  std::optional<Fit> fit = FitWithoutLimbs(templates, rest, source);
  if (!fit) {  // where the whole drawing differs from the closest template
    Result<int> whole = ChooseTemplate(templates, {rest}, {source});
    return Error{whole ? source + ": the drawing fits no template's tree" : whole.error()};
  }
  const Skeleton& base = *templates[fit->base];
  RestDrawingMatch match;
  match.base = fit->base;
  match.labeling.assign(rest.joints_px.size(), -1);
  for (size_t j = 0; j < fit->labeling.size(); ++j) match.labeling[fit->kept[j]] = fit->labeling[j];
  // Template joint → drawn joint, to measure each template bone on the drawing.
  std::vector<int> drawn(base.joint_count(), -1);
  for (size_t j = 0; j < match.labeling.size(); ++j) {
    if (match.labeling[j] >= 0) drawn[match.labeling[j]] = static_cast<int>(j);
  }
  auto measure = [&](int a, int b, const std::string& name) -> Result<double> {
    const double length = (rest.joints_px[b] - rest.joints_px[a]).norm();
    if (length >= 1) return length;
    return Error{source + ": bone " + name + " is drawn " + (length == 0 ? "with no length" : "under a pixel long") +
                 "; a rest drawing shows every bone at its length"};
  };
  double drawn_total = 0, base_total = 0;
  for (const Bone& bone : base.bones) {
    Result<double> length = measure(drawn[bone.parent_joint], drawn[bone.child_joint], bone.name);
    if (!length) return Error{length.error()};
    match.lengths.push_back(*length);
    drawn_total += *length;
    base_total += bone.rest_length;
  }
  match.extra_bones = ExtraBones(rest, fit->extra);
  for (const auto& [a, b] : match.extra_bones) {
    Result<double> length = measure(a, b, "from joint " + std::to_string(a) + " to " + std::to_string(b));
    if (!length) return Error{length.error()};
    match.extra_lengths.push_back(*length);
  }
  // As big as the matched template (a drawing's pixels are not metres); without its lengths, in pixels.
  const double scale = base_total > 0 ? base_total / drawn_total : 1.0;
  for (double& l : match.lengths) l *= scale;
  for (double& l : match.extra_lengths) l *= scale;
  return match;
}

}  // namespace keysketch
