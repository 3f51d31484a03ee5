// keysketch template from-drawing REST.json -o CHARACTER.json: a character's own template from one drawing of it
// in its rest pose (docs/templates.md).
#include <filesystem>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/shot/template_from_drawing.h"

namespace keysketch::cli {
namespace {

namespace fs = std::filesystem;

struct FromDrawingOptions {
  std::string drawing;
  std::string output;
  std::string name;  // empty: the output file's stem
  bool force = false;
};

int RunFromDrawing(const FromDrawingOptions& o) {
  const std::string name = o.name.empty() ? fs::path(o.output).stem().string() : o.name;
  if (!io::IsTemplateName(name)) {
    return Fail("--name: '" + name + "' is not a template name (letters, digits, '_' and '-')");
  }
  std::vector<std::string> inputs = {o.drawing};
  for (const std::string& bundled : io::BundledTemplateNames(TemplateDir())) {
    inputs.push_back(io::TemplateFilePath(bundled, TemplateDir()));
    inputs.push_back(io::PriorFilePath(bundled, TemplateDir()));
  }
  const std::string prior_out = io::PriorFilePath(o.output, ".");  // where --prior auto looks for it
  for (const std::string& out : {o.output, prior_out}) {
    if (Status ok = CheckOutput(out, inputs, o.force); !ok) return Fail(ok.error());
  }
  Result<Figure> rest = io::ReadFigure(o.drawing);
  if (!rest) return Fail(rest.error());
  Result<TemplateFromDrawing> made = MakeTemplateFromDrawing(*rest, o.drawing, name, TemplateDir());
  if (!made) return Fail(made.error());
  const Skeleton& base = made->base;
  if (Status written = io::WriteFileAtomically(o.output, made->template_text); !written) return Fail(written.error());
  std::cout << "wrote template `" << name << "` (" << made->made.joint_count() << " joints, from `" << base.name
            << "`) to " << o.output << "\n";
  if (!made->extra.empty()) {
    std::cout << "  " << made->extra.size() << " bones beyond `" << base.name << "`'s tree (" << made->ExtraNames()
              << "): no joint limits, and no learned preference for their directions; rename them in " << o.output
              << "\n";
  }
  if (!made->prior_text.empty()) {
    if (Status written = io::WriteFileAtomically(prior_out, made->prior_text); !written) return Fail(written.error());
    std::cout << "wrote its learned prior, `" << base.name << "`'s, to " << prior_out << "\n";
  }
  for (size_t b = 0; b < base.bones.size(); ++b) {
    std::cout << "  " << base.bones[b].name << " " << made->lengths[b] << " (" << base.name << ": "
              << base.bones[b].rest_length << ")\n";
  }
  for (const io::ExtraBone& bone : made->extra) std::cout << "  " << bone.name << " " << bone.length << "\n";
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
