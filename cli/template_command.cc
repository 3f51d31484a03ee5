// keysketch template from-drawing REST.json -o CHARACTER.json: a character's own template from one drawing of it
// in its rest pose (docs/templates.md).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/core/direction_prior.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/label/rest_drawing.h"
#include "keysketch/label/template_choice.h"

namespace keysketch::cli {
namespace {

namespace fs = std::filesystem;

struct FromDrawingOptions {
  std::string drawing;
  std::string output;
  std::string name;  // empty: the output file's stem
  bool force = false;
};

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

std::string ExtraNames(const std::vector<io::ExtraBone>& extra) {
  std::string names;
  for (const io::ExtraBone& bone : extra) names += (names.empty() ? "" : ", ") + bone.name + " from " + bone.parent;
  return names;
}

// The base's learned prior beside the template made from it, for the same bones (directions do not depend on
// lengths) and flat for bones of its own; nothing when the base has none.
Status WriteCarriedPrior(const Skeleton& base, const std::string& template_path, const std::string& prior_out) {
  const std::string base_prior = TemplateDir() + "/" + base.name + ".prior.json";
  if (!fs::exists(base_prior)) return Status::Ok();
  Result<DirectionPrior> prior = io::ReadPrior(base_prior, base);
  if (!prior) return Error{prior.error()};
  Result<Skeleton> made = LoadTemplate(template_path);
  if (!made) return Error{made.error()};
  const std::string text = io::PriorToJson(CarryPrior(*prior, *made), *made, {base_prior});
  if (Status written = io::WriteFileAtomically(prior_out, text); !written) return written;
  std::cout << "wrote its learned prior, `" << base.name << "`'s, to " << prior_out << "\n";
  return Status::Ok();
}

int RunFromDrawing(const FromDrawingOptions& o) {
  const std::string name = o.name.empty() ? fs::path(o.output).stem().string() : o.name;
  if (!io::IsTemplateName(name)) {
    return Fail("--name: '" + name + "' is not a template name (letters, digits, '_' and '-')");
  }
  io::BundledTemplates loaded = io::LoadBundledTemplates(TemplateDir());
  if (!loaded.problems.empty()) return Fail(loaded.problems.front());
  std::vector<Skeleton> bundled = std::move(loaded.templates);
  std::stable_sort(bundled.begin(), bundled.end(), TriedBefore);
  std::vector<std::string> inputs = {o.drawing};
  for (const Skeleton& s : bundled) {
    inputs.push_back(io::TemplateFilePath(s.name, TemplateDir()));
    inputs.push_back(io::PriorFilePath(s.name, TemplateDir()));
  }
  const std::string prior_out = io::PriorFilePath(o.output, ".");  // where --prior auto looks for it
  for (const std::string& out : {o.output, prior_out}) {
    if (Status ok = CheckOutput(out, inputs, o.force); !ok) return Fail(ok.error());
  }
  Result<Figure> rest = io::ReadFigure(o.drawing);
  if (!rest) return Fail(rest.error());
  std::vector<const Skeleton*> candidates;
  for (const Skeleton& s : bundled) candidates.push_back(&s);
  Result<RestDrawingMatch> match = MatchRestDrawing(candidates, *rest, o.drawing);
  if (!match) return Fail(match.error());
  const Skeleton& base = bundled[match->base];
  const std::vector<io::ExtraBone> extra = ExtraBonesOf(base, *rest, *match);
  std::string description =
      "The character drawn in " + fs::path(o.drawing).filename().string() + ": template `" + base.name +
      "`'s joints, limits and rest pose with the drawing's bone lengths (as long in all as `" + base.name + "`'s)";
  if (!extra.empty()) {
    description += ", and " + std::to_string(extra.size()) + " bones of its own (" + ExtraNames(extra) +
                   ") with no limits and a learned prior that prefers no direction for them";
  }
  std::map<std::string, double> lengths;
  for (size_t b = 0; b < base.bones.size(); ++b) lengths[base.bones[b].name] = match->lengths[b];
  Result<std::string> text =
      io::TemplateWithLengths(io::TemplateFilePath(base.name, TemplateDir()), name, description, lengths, extra);
  if (!text) return Fail(text.error());
  if (Status written = io::WriteFileAtomically(o.output, *text); !written) return Fail(written.error());
  std::cout << "wrote template `" << name << "` (" << base.joint_count() + extra.size() << " joints, from `"
            << base.name << "`) to " << o.output << "\n";
  if (!extra.empty()) {
    std::cout << "  " << extra.size() << " bones beyond `" << base.name << "`'s tree (" << ExtraNames(extra)
              << "): no joint limits, and no learned preference for their directions; rename them in " << o.output
              << "\n";
  }
  if (Status written = WriteCarriedPrior(base, o.output, prior_out); !written) return Fail(written.error());
  for (size_t b = 0; b < base.bones.size(); ++b) {
    std::cout << "  " << base.bones[b].name << " " << match->lengths[b] << " (" << base.name << ": "
              << base.bones[b].rest_length << ")\n";
  }
  for (const io::ExtraBone& bone : extra) std::cout << "  " << bone.name << " " << bone.length << "\n";
  return 0;
}

}  // namespace

Action RegisterTemplate(CLI::App* app) {
  auto o = std::make_shared<FromDrawingOptions>();
  CLI::App* command = app->add_subcommand("template", "Make templates (docs/templates.md)");
  command->require_subcommand(1);
  CLI::App* from = command->add_subcommand(
      "from-drawing",
      "A character's own template from one drawing of it in its rest pose, limbs apart: its joints "
      "named as the bundled template whose tree it has, its bone lengths as drawn, that template's "
      "limits, rest pose and learned prior. A limb or two beyond that tree (a tail, a third arm) become "
      "bones extra_1, extra_2, ... with no limits");
  from->add_option("drawing", o->drawing, "The rest drawing: a figure file (docs/figures.md)")->required();
  from->add_option("-o,--output", o->output, "The template file to write, e.g. mychar.json (and mychar.prior.json)")
      ->required();
  from->add_option("--name", o->name, "The template's name (default: the output file's name)");
  AddForceOption(from, &o->force);
  return [o] { return RunFromDrawing(*o); };
}

}  // namespace keysketch::cli
