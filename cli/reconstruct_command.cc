// keysketch reconstruct FIGURE.json...: a sequence of keyframes, each labeled and ranked with coherence to the one
// before, honouring the user's choices. keysketch reconstruct PROJECT.keysketch: a project, posed as the app poses
// it.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "cli_options.h"
#include "commands.h"
#include "export_options.h"
#include "keysketch/core/limits.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/choices_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/file_name.h"
#include "keysketch/io/poses_file.h"
#include "keysketch/io/project_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/scan/scan.h"
#include "keysketch/shot/pose_drawings.h"
#include "keysketch/shot/shot.h"
#include "keysketch/shot/shot_poses.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "optimization_report.h"
#include "report.h"
#include "scan_input.h"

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
  bool no_optimize = false;
  bool verbose = false;
  bool force = false;
  OptimizerOptions optimizer;
  PageOptions page;  // for page images among the inputs
  // The options a project fixes itself, each with whether it was given (set when the command runs).
  std::vector<std::pair<bool, std::string>> given;
};

// Prints the keyframes and the optimization's summary, and writes the poses (or, for -o anim.glb, the animation
// of the poses as the poses file holds them).
int WriteReconstruction(const ReconstructOptions& o, const Skeleton& skeleton, const std::vector<Keyframe>& keys,
                        const std::vector<std::string>& names, const Poses& poses,
                        const OptimizationResult* optimized) {
  // A number that overflowed on the way is refused here, not written as null for `export` to refuse later.
  Result<std::string> text =
      io::PosesToJson(skeleton, poses, o.output.empty() || o.output == "-" ? "the poses" : o.output);
  if (!text) return Fail(text.error());
  const std::string json = *text + "\n";
  if (o.output == "-") {
    if (optimized && (!optimized->converged || o.verbose)) PrintOptimization(std::cerr, *optimized, o.verbose);
    std::cout << json;
    return 0;
  }
  if (!o.quiet) {
    // The joints written: the optimized ones when the solve converged, else the chosen poses'.
    const bool show_optimized = optimized && optimized->converged;
    for (size_t k = 0; k < keys.size(); ++k) {
      PrintKeyframe(std::cout, skeleton, keys[k], names[k], o.flips, show_optimized ? &optimized->joints[k] : nullptr);
    }
  }
  if (optimized && !optimized->converged) {
    PrintOptimization(std::cerr, *optimized, o.verbose);
  } else if (optimized && !o.quiet) {
    PrintOptimization(std::cout, *optimized, o.verbose);
  }
  if (o.output.empty()) return 0;
  if (IsAnimation(FormatOf(o.output))) {
    // The joints as the poses file has them, so -o anim.glb exports what -o poses.json and then
    // `keysketch export poses.json` would. Any other name gets the poses file, as it always did.
    Result<animate::Animation> written =
        WriteAnimationFile(o.output, skeleton, io::PosesFileJoints(poses), o.animation);
    if (!written) return Fail(written.error());
    if (!o.quiet) std::cout << DescribeAnimation(*written, o.output, o.animation) << "\n";
    return 0;
  }
  if (Status written = io::WriteFileAtomically(o.output, json); !written) return Fail(written.error());
  if (!o.quiet)
    std::cout << "wrote " << keys.size() << (keys.size() == 1 ? " keyframe" : " keyframes") << " to " << o.output
              << "\n";
  return 0;
}

Error OverKeyframeLimit(const std::string& path) {
  return Error{path + ": keyframe " + std::to_string(kMaxKeyframes + 1) + " is over the limit of " +
               std::to_string(kMaxKeyframes) + " keyframes per sequence"};
}

// One figure per keyframe: a figure file gives one, a page image with several figures several.
Result<Drawings> ReadDrawings(const ReconstructOptions& o, const Skeleton& skeleton) {
  Drawings drawn;
  for (const std::string& path : o.figures) {
    if (scan::IsImagePath(path)) {
      Result<ScannedPage> page = ScanPage(path, skeleton, o.page);
      if (!page) return Error{page.error()};
      // A figure left out would be a keyframe missing from the sequence, and every later key a step early.
      if (page->refused > 0) {
        return Error{path + ": " + std::to_string(page->refused) + " of " +
                     std::to_string(page->figures.size() + page->refused) +
                     " figures could not be read (the warnings above say why); each is a keyframe"};
      }
      drawn.figures.insert(drawn.figures.end(), page->figures.begin(), page->figures.end());
      drawn.names.insert(drawn.names.end(), page->names.begin(), page->names.end());
      if (drawn.figures.size() > static_cast<size_t>(kMaxKeyframes)) return OverKeyframeLimit(path);
      continue;
    }
    Result<Figure> figure = io::ReadFigure(path);
    if (!figure) return Error{figure.error()};
    drawn.figures.push_back(std::move(*figure));
    drawn.names.push_back(path);
  }
  return drawn;
}

// Every file the command reads, for the check that the output is none of them.
std::vector<std::string> Inputs(const ReconstructOptions& o) {
  std::vector<std::string> inputs = CommonInputs(o.common);
  inputs.insert(inputs.end(), o.figures.begin(), o.figures.end());
  if (!o.choices.empty()) inputs.push_back(o.choices);
  for (const std::string& input : ExportInputs(o.animation)) inputs.push_back(input);
  return inputs;
}

int RunReconstruct(const ReconstructOptions& o) {
  if (!o.animation.rig.empty() && !IsAnimation(FormatOf(o.output))) {
    return Fail(o.output + ": --rig writes an animation; give -o a .glb, .gltf or .bvh file");
  }
  if (Status output = CheckOutput(o.output, Inputs(o), o.force); !output) return Fail(output.error());
  if (!IsAnimation(FormatOf(o.output))) {
    if (Status name = CheckJsonName(o.output, "a poses file", "; an animation is .bvh, .glb or .gltf"); !name) {
      return Fail(name.error());
    }
  }
  // Checked before any file is read, and again as pages add figures.
  if (o.figures.size() > static_cast<size_t>(kMaxKeyframes))
    return Fail(OverKeyframeLimit(o.figures[kMaxKeyframes]).message);
  CommonOptions common = o.common;
  Drawings drawn;
  Result<Skeleton> skeleton = ReadWithTemplate(
      &common, [&](const Skeleton& s) { return ReadDrawings(o, s); }, &drawn);
  if (!skeleton) return Fail(skeleton.error());
  Result<SequenceOptions> options = ToSequenceOptions(common);
  if (!options) return Fail(options.error());
  Result<DirectionPrior> prior = LoadPrior(common, *skeleton);
  if (!prior) return Fail(prior.error());
  options->prior = &*prior;
  std::vector<KeyframeChoice> choices;
  if (!o.choices.empty()) {
    Result<std::vector<KeyframeChoice>> read =
        io::ReadChoices(o.choices, *skeleton, static_cast<int>(drawn.figures.size()));
    if (!read) return Fail(read.error());
    choices = std::move(*read);
  }
  // The chosen poses are optimized together (docs/optimization.md). A solve that fails or does not converge warns
  // and keeps the unoptimized poses: the command still succeeds and writes them.
  std::optional<OptimizerOptions> optimizer;
  if (!o.no_optimize) {
    optimizer = o.optimizer;
    optimizer->library_logs = o.verbose;
  }
  Result<PosedDrawings> posed = PoseDrawings(*skeleton, drawn.figures, drawn.names, choices, *options, optimizer);
  if (!posed) return Fail(posed.error());
  const OptimizationResult* optimized = posed->optimization ? &*posed->optimization : nullptr;
  const Poses poses = ToPoses(*skeleton, posed->keyframes, drawn.names, optimized, o.optimizer);
  return WriteReconstruction(o, *skeleton, posed->keyframes, drawn.names, poses, optimized);
}

// keysketch reconstruct PROJECT.keysketch: the project as the app poses it (the same shot), printed and written as
// a poses file. The project holds its own template, choices and settings.
int RunReconstructProject(const ReconstructOptions& o) {
  const std::string& path = o.figures.front();
  for (const auto& [given, option] : o.given) {
    if (given) return Fail(option + ": " + path + " holds its own; open it in the app to change it");
  }
  if (IsAnimation(FormatOf(o.output))) {
    return Fail(o.output + ": reconstruct writes a project's poses file; `keysketch export " + path + " -o " +
                o.output + "` writes its animation, at its own frames");
  }
  Result<io::Project> project = io::ReadProject(path, TemplateDir());
  if (!project) return Fail(project.error());
  const std::string template_to_load = io::ProjectTemplate(*project, path);
  const std::vector<std::string> inputs = {path, io::TemplateFilePath(template_to_load, TemplateDir())};
  if (Status output = CheckOutput(o.output, inputs, o.force); !output) return Fail(output.error());
  if (Status name = CheckJsonName(o.output, "a poses file"); !name) return Fail(name.error());
  Result<std::unique_ptr<Shot>> shot = Shot::Create(template_to_load, TemplateDir());
  if (!shot) return Fail(shot.error());
  const Skeleton& skeleton = (*shot)->skeleton();
  const ShotResult& result = (*shot)->Update(*project);
  std::vector<Keyframe> keys;
  std::vector<std::string> names;
  for (size_t k = 0; k < result.keyframes.size(); ++k) {
    const std::string name = path + "#" + std::to_string(k + 1);
    if (!result.keyframes[k].posed) return Fail(name + ": " + result.keyframes[k].problem);
    keys.push_back(result.keyframes[k].keyframe);
    names.push_back(name);
  }
  if (keys.empty()) return Fail(path + ": the project has no keyframes");
  OptimizerOptions options;
  options.squashiness = project->squashiness;
  const Poses poses = ToPoses(skeleton, keys, names, result.optimization ? &*result.optimization : nullptr, options);
  return WriteReconstruction(o, skeleton, keys, names, poses, result.optimization ? &*result.optimization : nullptr);
}

int Run(const ReconstructOptions& o) {
  const auto project = std::find_if(o.figures.begin(), o.figures.end(),
                                    [](const std::string& f) { return io::LowerExtension(f) == ".keysketch"; });
  if (project == o.figures.end()) return RunReconstruct(o);
  if (o.figures.size() > 1) return Fail(*project + ": a project is reconstructed on its own, without other drawings");
  return RunReconstructProject(o);
}

}  // namespace

Action RegisterReconstruct(CLI::App* app) {
  auto options = std::make_shared<ReconstructOptions>();
  CLI::App* command =
      app->add_subcommand("reconstruct",
                          "A sequence of drawn keyframes: label each one, reconstruct it and rank its poses with "
                          "coherence to the keyframe before, optimize the chosen poses together (eqs. 4-9); print the "
                          "chosen poses and write them as a poses file.");
  command
      ->add_option("figures", options->figures,
                   "Figure files (docs/figures.md) or page images (.png .jpg .tif .bmp: each figure on the page "
                   "in reading order, docs/scanning.md), in keyframe order; or one project (.keysketch), posed as "
                   "the app poses it, with its own template, choices and settings")
      ->required();
  AddCommonOptions(command, &options->common);
  command->add_option("--choices", options->choices, "Choices file: labelings and pinned bones (docs/choices.md)");
  command->add_option("-o,--output", options->output,
                      "Write the result here: .bvh, .glb or .gltf an animation (docs/export.md); .json the poses "
                      "file (docs/poses.md), - for stdout");
  AddExportOptions(command, &options->animation);
  command->add_option("--ink", options->page.ink, "For page images: read only ink of this colour (see keysketch scan)");
  AddMaxPixelsOption(command, &options->page.max_pixels);
  command->add_flag("--flips", options->flips, "Also print each keyframe's single-bone flips");
  command->add_flag("-q,--quiet", options->quiet, "Print nothing but errors and warnings");
  AddForceOption(command, &options->force);
  command
      ->add_option("--squash", options->optimizer.squashiness,
                   "Squashiness of the bones in the optimization: 0 rigid (template lengths), 1 follow the drawing")
      ->capture_default_str()
      ->check(Between(0.0, 1.0));
  command
      ->add_option("--coincidence", options->optimizer.coincidence_epsilon,
                   "A joint drawn within this fraction of the figure's height of its place in the next keyframe keeps "
                   "its depth (eq. 6, planted feet)")
      ->capture_default_str()
      ->check(Between(0.0, 0.99));
  command
      ->add_option("--touch", options->optimizer.touch_epsilon,
                   "Two joints drawn within this fraction of the figure's height in one keyframe share a depth "
                   "(eq. 6, hands together)")
      ->capture_default_str()
      ->check(Between(0.0, 0.99));
  command->add_flag("--no-optimize", options->no_optimize,
                    "Keep the chosen poses as reconstructed: no optimization over the keyframes");
  command->add_flag("-v,--verbose", options->verbose,
                    "Print each optimization term's cost before and after, the solver's summary line and its own log "
                    "lines");
  return [options, command] {
    options->given.clear();
    for (const char* name : {"--template", "--choices", "--lengths", "--scale", "--squash", "--no-optimize"}) {
      options->given.emplace_back(command->count(name) > 0, name);
    }
    return Run(*options);
  };
}

}  // namespace keysketch::cli
