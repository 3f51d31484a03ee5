// keysketch template from-drawing REST.json -o CHARACTER.json: a character's own template from one drawing of it
// in its rest pose (docs/templates.md).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include "cli_options.h"
#include "commands.h"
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

// CHARACTER.json → CHARACTER.prior.json, where --prior auto looks for a template file's prior.
std::string PriorPathFor(const std::string& template_path) {
  fs::path p(template_path);
  return (p.parent_path() / (p.stem().string() + ".prior.json")).string();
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
    inputs.push_back(TemplateDir() + "/" + s.name + ".prior.json");
  }
  const std::string prior_out = PriorPathFor(o.output);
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
  const std::string description = "The character drawn in " + fs::path(o.drawing).filename().string() + ": template `" +
                                  base.name +
                                  "`'s joints, limits and rest pose with the drawing's "
                                  "bone lengths (as long in all as `" +
                                  base.name + "`'s)";
  std::map<std::string, double> lengths;
  for (size_t b = 0; b < base.bones.size(); ++b) lengths[base.bones[b].name] = match->lengths[b];
  Result<std::string> text =
      io::TemplateWithLengths(io::TemplateFilePath(base.name, TemplateDir()), name, description, lengths);
  if (!text) return Fail(text.error());
  if (Status written = io::WriteFileAtomically(o.output, *text); !written) return Fail(written.error());
  std::cout << "wrote template `" << name << "` (" << base.joint_count() << " joints, from `" << base.name << "`) to "
            << o.output << "\n";
  // The base's learned prior, for the same bones: directions do not depend on lengths.
  const std::string base_prior = TemplateDir() + "/" + base.name + ".prior.json";
  if (fs::exists(base_prior)) {
    Result<DirectionPrior> prior = io::ReadPrior(base_prior, base);
    if (!prior) return Fail(prior.error());
    Result<Skeleton> made = LoadTemplate(o.output);
    if (!made) return Fail(made.error());
    if (Status written = io::WriteFileAtomically(prior_out, io::PriorToJson(*prior, *made, {base_prior})); !written) {
      return Fail(written.error());
    }
    std::cout << "wrote its learned prior, `" << base.name << "`'s, to " << prior_out << "\n";
  }
  for (size_t b = 0; b < base.bones.size(); ++b) {
    std::cout << "  " << base.bones[b].name << " " << match->lengths[b] << " (" << base.name << ": "
              << base.bones[b].rest_length << ")\n";
  }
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
      "limits, rest pose and learned prior");
  from->add_option("drawing", o->drawing, "The rest drawing: a figure file (docs/figures.md)")->required();
  from->add_option("-o,--output", o->output, "The template file to write, e.g. mychar.json (and mychar.prior.json)")
      ->required();
  from->add_option("--name", o->name, "The template's name (default: the output file's name)");
  AddForceOption(from, &o->force);
  return [o] { return RunFromDrawing(*o); };
}

}  // namespace keysketch::cli
