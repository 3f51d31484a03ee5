// keysketch reconstruct FIGURE.json...: a sequence of keyframes, each labeled and ranked with coherence to the one
// before, honouring the user's choices.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "export_options.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/poses_reader.h"  // export reads the poses back
#include "keysketch/io/choices_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/poses_file.h"
#include "report.h"

namespace keysketch::cli {
namespace {

struct ReconstructOptions {
  CommonOptions common;
  std::vector<std::string> figures;
  std::string choices;
  std::string output;
  ExportOptions animation;  // for -o anim.bvh / .glb / .gltf
  bool flips = false;
  bool quiet = false;
};

int RunReconstruct(const ReconstructOptions& o) {
  auto fail = [](const std::string& message) {
    std::cerr << "keysketch: " << message << "\n";
    return 2;
  };
  Result<Skeleton> skeleton = LoadTemplate(o.common);
  if (!skeleton) return fail(skeleton.error());
  Result<SequenceOptions> options = ToSequenceOptions(o.common);
  if (!options) return fail(options.error());
  std::vector<Figure> figures;
  for (const std::string& path : o.figures) {
    Result<Figure> figure = io::ReadFigure(path);
    if (!figure) return fail(figure.error());
    figures.push_back(std::move(*figure));
  }
  std::vector<KeyframeChoice> choices;
  if (!o.choices.empty()) {
    Result<std::vector<KeyframeChoice>> read = io::ReadChoices(o.choices, *skeleton, static_cast<int>(figures.size()));
    if (!read) return fail(read.error());
    choices = std::move(*read);
  }
  Result<std::vector<Keyframe>> keys = ReconstructSequence(*skeleton, figures, o.figures, choices, *options);
  if (!keys) return fail(keys.error());
  const std::string json = io::PosesToJson(*skeleton, *keys, o.figures).dump(1) + "\n";
  if (o.output == "-") {
    std::cout << json;
    return 0;
  }
  if (!o.quiet) {
    for (size_t k = 0; k < keys->size(); ++k) PrintKeyframe(std::cout, *skeleton, (*keys)[k], o.figures[k], o.flips);
  }
  if (!o.output.empty()) {
    if (IsAnimation(FormatOf(o.output))) {
      // The joints as the poses file has them, so -o anim.glb exports what -o poses.json and then
      // `keysketch export poses.json` would. Any other name gets the poses file, as it always did.
      Result<std::vector<std::vector<Eigen::Vector3d>>> joints = io::ParsePosesJoints(json, o.output, *skeleton);
      if (!joints) return fail(joints.error());
      Result<io::Animation> written = WriteAnimationFile(o.output, *skeleton, *joints, o.animation);
      if (!written) return fail(written.error());
      if (!o.quiet) std::cout << DescribeAnimation(*written, o.output) << "\n";
      return 0;
    }
    if (Status written = io::WriteFileAtomically(o.output, json); !written) return fail(written.error());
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
  command->add_option("figures", options->figures, "Figure files, in keyframe order (docs/figures.md)")->required();
  AddCommonOptions(command, &options->common);
  command->add_option("--choices", options->choices, "Choices file: labelings and pinned bones (docs/choices.md)");
  command->add_option("-o,--output", options->output,
                      "Write the result here: .bvh, .glb or .gltf an animation (docs/export.md); any other name the "
                      "poses file (docs/poses.md), - for stdout");
  AddExportOptions(command, &options->animation);
  command->add_flag("--flips", options->flips, "Also print each keyframe's single-bone flips");
  command->add_flag("-q,--quiet", options->quiet, "Print nothing but errors");
  return [options] { return RunReconstruct(*options); };
}

}  // namespace keysketch::cli
