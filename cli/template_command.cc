// keysketch template from-drawing REST.json --name CHARACTER: a character's own template from one drawing of it in
// its rest pose, kept with the artist's templates or written where -o says; keysketch template list: the templates
// a name or --template auto finds (docs/templates.md).
#include <filesystem>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/io/template_folders.h"
#include "keysketch/shot/template_from_drawing.h"

namespace keysketch::cli {
namespace {

namespace fs = std::filesystem;

struct FromDrawingOptions {
  std::string drawing;
  std::string output;  // empty: NAME.json in the artist's template folder
  std::string name;    // empty: the output file's stem
  bool force = false;
};

int RunFromDrawing(FromDrawingOptions o) {
  if (o.output.empty() && o.name.empty()) return Fail("template from-drawing: give the template a --name, or -o FILE");
  if (Status ok = CheckJsonName(o.output, "a template file"); !ok) return Fail(ok.error());
  const std::string name = o.name.empty() ? fs::path(o.output).stem().string() : o.name;
  if (!io::IsTemplateName(name)) {
    if (o.name.empty()) {
      return Fail(o.output + ": the template is named by the file, and '" + name +
                  "' is not a template name (letters, digits, '_' and '-'); give --name");
    }
    return Fail("--name: '" + name + "' is not a template name (letters, digits, '_' and '-')");
  }
  if (o.output.empty()) {
    // Kept with the artist's templates, it is found by its name and by --template auto: a bundled name would hide it.
    if (io::TemplateIsIn(name, TemplateDir())) {
      return Fail("--name: `" + name + "` is a bundled template's name; choose another");
    }
    const std::string folder = io::UserTemplateFolder();
    if (folder.empty()) return Fail("template from-drawing: no home folder to keep templates in; give -o FILE");
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) return Fail(folder + ": cannot make the folder: " + ec.message());
    o.output = folder + "/" + name + ".json";
    // One of the artist's templates is their character: made again only when asked.
    if (fs::exists(o.output) && !o.force) {
      return Fail("--name: `" + name + "` is already one of your templates (" + o.output +
                  "); pass --force to make it again from this drawing");
    }
  }
  std::vector<std::string> inputs = {o.drawing};
  for (const std::string& bundled : io::TemplateNamesIn(TemplateDir())) {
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

int RunList() {
  io::FolderTemplates bundled = io::LoadTemplatesIn(TemplateDir());
  io::FolderTemplates own = io::LoadUserTemplates(TemplateDir());
  const auto print = [](const std::vector<Skeleton>& templates) {
    for (const Skeleton& s : templates) {
      std::cout << "  " << s.name << " (" << s.joint_count() << " joints)\n";
    }
  };
  std::cout << "bundled, in " << TemplateDir() << ":\n";
  print(bundled.templates);
  const std::string folder = io::UserTemplateFolder();
  std::cout << "yours, in " << (folder.empty() ? "(no home folder)" : folder) << ":\n";
  print(own.templates);
  if (own.templates.empty() && own.problems.empty()) std::cout << "  none yet: keysketch template from-drawing\n";
  for (const std::string& problem : bundled.problems) std::cerr << "keysketch: warning: " << problem << "\n";
  for (const std::string& problem : own.problems) std::cerr << "keysketch: warning: " << problem << "\n";
  return bundled.problems.empty() ? 0 : 2;
}

}  // namespace

Action RegisterTemplate(CLI::App* app) {
  auto o = std::make_shared<FromDrawingOptions>();
  CLI::App* command = app->add_subcommand("template", "List and make templates (docs/templates.md)");
  command->require_subcommand(1);
  CLI::App* list = command->add_subcommand("list", "The bundled templates and your own, with their joints");

  CLI::App* from = command->add_subcommand(
      "from-drawing",
      "A character's own template from one drawing of it in its rest pose, limbs apart: its joints "
      "named as the bundled template whose tree it has, its bone lengths as drawn, that template's "
      "limits, rest pose and learned prior. A limb or two beyond that tree (a tail, a third arm) become "
      "bones extra_1, extra_2, ... with no limits");
  from->add_option("drawing", o->drawing, "The rest drawing: a figure file (docs/figures.md)")->required();
  from->add_option("--name", o->name,
                   "The template's name; without -o it is kept with your templates, found by this name and by "
                   "--template auto");
  from->add_option("-o,--output", o->output,
                   "The template file to write instead, e.g. mychar.json (and mychar.prior.json); the name defaults "
                   "to the file's");
  from->add_flag("--force", o->force,
                 "Make again the template of your own of that --name, and replace a read-only output");
  return [o, list] { return list->parsed() ? RunList() : RunFromDrawing(*o); };
}

}  // namespace keysketch::cli
