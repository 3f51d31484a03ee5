#include "keysketch/shot/template_from_drawing.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/skeleton_builder.h"
#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_folders.h"
#include "keysketch/label/rest_drawing.h"
#include "keysketch/label/template_choice.h"

namespace keysketch {
namespace {

// The drawing's bones beyond the base's tree, named extra_1, extra_2, … in the order they hang from it; each
// one's rest direction as drawn (the drawing faces the viewer: its right is the character's left, +X).
std::vector<io::ExtraBone> ExtraBonesOf(const Skeleton& base, const Figure& rest, const RestDrawingMatch& match) {
  std::vector<std::string> joint_name(rest.joints_px.size());
  for (size_t j = 0; j < rest.joints_px.size(); ++j) {
    if (match.labeling[j] >= 0) joint_name[j] = base.joint_names[match.labeling[j]];
  }
  std::vector<io::ExtraBone> extra;
  for (size_t e = 0; e < match.extra_bones.size(); ++e) {
    const auto [parent, child] = match.extra_bones[e];
    io::ExtraBone& bone = extra.emplace_back();
    bone.name = joint_name[child] = "extra_" + std::to_string(e + 1);
    bone.parent = joint_name[parent];
    bone.length = match.extra_lengths[e];
    const Eigen::Vector2d d = rest.joints_px[child] - rest.joints_px[parent];
    bone.rest_direction = Eigen::Vector3d(d.x(), -d.y(), 0).normalized();
  }
  return extra;
}

}  // namespace

std::string TemplateFromDrawing::ExtraNames() const {
  std::string names;
  for (const io::ExtraBone& bone : extra) names += (names.empty() ? "" : ", ") + bone.name + " from " + bone.parent;
  return names;
}

Result<TemplateFromDrawing> MakeTemplateFromDrawing(const Figure& rest, const std::string& source,
                                                    const std::string& name, const std::string& template_dir) {
  if (!io::IsTemplateName(name)) {
    return Error{"'" + name + "' is not a template name (letters, digits, '_' and '-')"};
  }
  io::FolderTemplates loaded = io::LoadTemplatesIn(template_dir);
  if (!loaded.problems.empty()) return Error{loaded.problems.front()};
  std::vector<Skeleton> bundled = std::move(loaded.templates);
  std::stable_sort(bundled.begin(), bundled.end(), TriedBefore);
  std::vector<const Skeleton*> candidates;
  for (const Skeleton& s : bundled) candidates.push_back(&s);
  Result<RestDrawingMatch> match = MatchRestDrawing(candidates, rest, source);
  if (!match) return Error{match.error()};

  TemplateFromDrawing out;
  out.base = bundled[match->base];
  const Skeleton& base = out.base;
  out.lengths = match->lengths;
  out.extra = ExtraBonesOf(base, rest, *match);
  std::string description =
      "The character drawn in " + std::filesystem::path(source).filename().string() + ": template `" + base.name +
      "`'s joints, limits and rest pose with the drawing's bone lengths (as long in all as `" + base.name + "`'s)";
  if (!out.extra.empty()) {
    description += ", and " + std::to_string(out.extra.size()) + " bones of its own (" + out.ExtraNames() +
                   ") with no limits and a learned prior that prefers no direction for them";
  }
  std::map<std::string, double> lengths;
  for (size_t b = 0; b < base.bones.size(); ++b) lengths[base.bones[b].name] = match->lengths[b];
  Result<std::string> text =
      io::TemplateWithLengths(io::TemplateFilePath(base.name, template_dir), name, description, lengths, out.extra);
  if (!text) return Error{text.error()};
  out.template_text = std::move(*text);
  Result<RawTemplate> raw = io::ParseTemplate(out.template_text, name + ".json");
  if (!raw) return Error{raw.error()};
  Result<Skeleton> made = BuildSkeleton(*raw, name + ".json");
  if (!made) return Error{made.error()};
  out.made = std::move(*made);

  // The base's learned prior for the same bones (directions do not depend on lengths), flat for bones of its own.
  const std::string base_prior = io::PriorFilePath(base.name, template_dir);
  if (std::filesystem::exists(base_prior)) {
    Result<DirectionPrior> prior = io::ReadPrior(base_prior, base);
    if (!prior) return Error{prior.error()};
    out.prior_text = io::PriorToJson(CarryPrior(*prior, out.made), out.made, {base_prior});
  }
  return out;
}

}  // namespace keysketch
