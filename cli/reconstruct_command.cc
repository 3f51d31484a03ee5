// keysketch reconstruct FIGURE.json...: a sequence of keyframes, each labeled and ranked with coherence to the one
// before, honouring the user's choices.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/io/choices_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/poses_file.h"
#include "report.h"
#include "keysketch/scan/scan.h"
#include "scan_input.h"

namespace keysketch::cli {
namespace {

struct ReconstructOptions {
  CommonOptions common;
  std::vector<std::string> figures;
  std::string choices;
  std::string output;
  bool flips = false;
  bool quiet = false;
  std::string ink;  // for page images among the inputs
};

// Writes next to the target and renames, so a failed write never leaves a half-written file under its name.
bool WriteAtomically(const std::string& path, const std::string& text, std::string* error) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!(out << text) || !out.flush()) {
      *error = path + ": cannot write the file";
      std::filesystem::remove(temporary);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    *error = path + ": cannot write the file (" + ec.message() + ")";
    std::filesystem::remove(temporary);
    return false;
  }
  return true;
}

int RunReconstruct(const ReconstructOptions& o) {
  auto fail = [](const std::string& message) {
    std::cerr << "keysketch: " << message << "\n";
    return 2;
  };
  Result<Skeleton> skeleton = LoadTemplate(o.common);
  if (!skeleton) return fail(skeleton.error());
  Result<SequenceOptions> options = ToSequenceOptions(o.common);
  if (!options) return fail(options.error());
  Result<DirectionPrior> prior = LoadPrior(o.common, *skeleton);
  if (!prior) return fail(prior.error());
  options->prior = &*prior;
  std::vector<Figure> figures;
  std::vector<std::string> names;  // one per keyframe: a page image with several figures gives several
  for (const std::string& path : o.figures) {
    if (scan::IsImagePath(path)) {
      Result<ScannedPage> page = ScanPage(path, *skeleton, o.ink, "");
      if (!page) return fail(page.error());
      figures.insert(figures.end(), page->figures.begin(), page->figures.end());
      names.insert(names.end(), page->names.begin(), page->names.end());
      continue;
    }
    Result<Figure> figure = io::ReadFigure(path);
    if (!figure) return fail(figure.error());
    figures.push_back(std::move(*figure));
    names.push_back(path);
  }
  std::vector<KeyframeChoice> choices;
  if (!o.choices.empty()) {
    Result<std::vector<KeyframeChoice>> read = io::ReadChoices(o.choices, *skeleton, static_cast<int>(figures.size()));
    if (!read) return fail(read.error());
    choices = std::move(*read);
  }
  Result<std::vector<Keyframe>> keys = ReconstructSequence(*skeleton, figures, names, choices, *options);
  if (!keys) return fail(keys.error());
  const std::string json = io::PosesToJson(*skeleton, *keys, names).dump(1) + "\n";
  if (o.output == "-") {
    std::cout << json;
    return 0;
  }
  if (!o.quiet) {
    for (size_t k = 0; k < keys->size(); ++k) PrintKeyframe(std::cout, *skeleton, (*keys)[k], names[k], o.flips);
  }
  if (!o.output.empty()) {
    std::string error;
    if (!WriteAtomically(o.output, json, &error)) return fail(error);
    if (!o.quiet) std::cout << "wrote " << keys->size() << " keyframes to " << o.output << "\n";
  }
  return 0;
}

}  // namespace

Action RegisterReconstruct(CLI::App* app) {
  auto options = std::make_shared<ReconstructOptions>();
  CLI::App* command = app->add_subcommand(
      "reconstruct", "A sequence of drawn keyframes: label each one, reconstruct it and rank its poses with "
                     "coherence to the keyframe before; print the chosen poses and write them as a poses file.");
  command->add_option("figures", options->figures,
                      "Figure files (docs/figures.md) or page images (.png .jpg .tif .bmp: each figure on the page "
                      "in reading order, docs/scanning.md), in keyframe order")
      ->required();
  AddCommonOptions(command, &options->common);
  command->add_option("--choices", options->choices, "Choices file: labelings and pinned bones (docs/choices.md)");
  command->add_option("-o,--output", options->output, "Write the poses file here (docs/poses.md); - for stdout");
  command->add_option("--ink", options->ink, "For page images: read only ink of this colour (see keysketch scan)");
  command->add_flag("--flips", options->flips, "Also print each keyframe's single-bone flips");
  command->add_flag("-q,--quiet", options->quiet, "Print nothing but errors");
  return [options] { return RunReconstruct(*options); };
}

}  // namespace keysketch::cli
