// keysketch export POSES.json -o anim.glb: a poses file (docs/poses.md) as an animation (docs/export.md). And
// keysketch export PROJECT.keysketch -o anim.glb: a project the app saved, exported as its File › Export
// animation… exports it (the same shot, the same bytes: shot/shot_export.h).
#include <filesystem>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "export_options.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/file_name.h"
#include "keysketch/io/poses_reader.h"
#include "keysketch/io/project_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/shot/shot.h"
#include "keysketch/shot/shot_export.h"

namespace keysketch::cli {
namespace {

struct ExportCommandOptions {
  std::string input;          // a poses file or a project
  std::string template_name;  // empty: the poses file's
  std::string output;
  ExportOptions animation;
  bool quiet = false;
  bool force = false;
  bool fps_given = false;     // --fps on the command line: a project's own rate is kept otherwise
  bool timing_given = false;  // --timing: a project's keyframes have their own frames
};

bool IsProject(const std::string& path) { return io::LowerExtension(path) == ".keysketch"; }

// A path the project holds, relative to the project file's folder, as the app reads it.
std::string BesideProject(const std::string& path, const std::string& project) {
  return io::InFolder(path, std::filesystem::path(project).parent_path());
}

int RunExportProject(const ExportCommandOptions& o) {
  if (o.timing_given) return Fail("--timing: " + o.input + " gives each keyframe its own frame");
  if (!o.template_name.empty()) return Fail("--template: " + o.input + " names its own template");
  Result<io::Project> project = io::ReadProject(o.input, TemplateDir());
  if (!project) return Fail(project.error());
  // --rig puts it on another character; --map maps this one (the project's, or --rig's) by that file.
  const std::string character = o.animation.rig.empty() ? BesideProject(project->character, o.input) : o.animation.rig;
  std::string map = o.animation.map;
  if (map.empty() && o.animation.rig.empty()) map = BesideProject(project->character_map, o.input);
  if (!map.empty() && character.empty()) return Fail("--map: " + o.input + " has no character; give --rig too");
  const std::string template_to_load = io::ProjectTemplate(*project, o.input);
  std::vector<std::string> inputs = {o.input, io::TemplateFilePath(template_to_load, TemplateDir())};
  for (const std::string& path : {character, map}) {
    if (!path.empty()) inputs.push_back(path);
  }
  if (Status ok = CheckOutput(o.output, inputs, o.force); !ok) return Fail(ok.error());
  Result<std::unique_ptr<Shot>> shot = Shot::Create(template_to_load, TemplateDir());
  if (!shot) return Fail(shot.error());
  const ShotResult& result = (*shot)->Update(*project);
  for (size_t k = 0; k < result.keyframes.size(); ++k) {
    if (result.keyframes[k].posed) continue;
    std::cerr << "keysketch: warning: " << o.input << ": keyframe " << k + 1
              << " has no pose and is left out: " << result.keyframes[k].problem << "\n";
  }
  if (!result.optimizer_message.empty()) {
    std::cerr << "keysketch: warning: " << o.input << ": " << result.optimizer_message << "\n";
  }
  std::unique_ptr<retarget::CharacterPoser> poser;
  if (!character.empty()) {
    Result<std::unique_ptr<retarget::CharacterPoser>> read = ReadCharacterPoser(character, map, (*shot)->skeleton());
    if (!read) return Fail(read.error());
    poser = std::move(*read);
    if (o.animation.print_map) {
      std::cout << retarget::DescribeBoneMap(poser->map(), poser->character().rig, (*shot)->skeleton());
    }
  }
  ShotExportOptions options;
  if (o.fps_given) options.fps = o.animation.fps;
  options.root_path = o.animation.interpolation == "spline" ? animate::RootPath::kSpline : animate::RootPath::kLinear;
  Result<ShotAnimation> animated = AnimateShot((*shot)->skeleton(), *project, result, options, o.output);
  if (!animated) return Fail(animated.error());
  Result<std::string> bytes =
      AnimationFileBytes(animated->animation, o.output, poser.get(), GltfOptionsOf(o.animation));
  if (!bytes) return Fail(bytes.error());
  if (Status written = io::WriteFileAtomically(o.output, *bytes); !written) return Fail(written.error());
  if (!o.quiet) {
    ExportOptions described = o.animation;
    described.rig = character;
    std::cout << DescribeAnimation(animated->animation, o.output, described) << "\n";
  }
  return 0;
}

int RunExport(const ExportCommandOptions& o) {
  if (!IsAnimation(FormatOf(o.output))) return Fail(o.output + ": not an animation file (.bvh, .glb or .gltf)");
  if (IsProject(o.input)) return RunExportProject(o);
  std::string name = o.template_name;
  if (name.empty()) {
    Result<std::string> from_file = io::ReadPosesTemplateName(o.input);
    if (!from_file) return Fail(from_file.error());
    name = *from_file;
  }
  std::vector<std::string> inputs = {o.input, io::TemplateFilePath(name, TemplateDir())};
  for (const std::string& input : ExportInputs(o.animation)) inputs.push_back(input);
  if (Status ok = CheckOutput(o.output, inputs, o.force); !ok) return Fail(ok.error());
  Result<Skeleton> skeleton = io::LoadSkeleton(name, TemplateDir());
  if (!skeleton) return Fail(skeleton.error());
  Result<std::vector<std::vector<Eigen::Vector3d>>> keyframes = io::ReadPosesJoints(o.input, *skeleton);
  if (!keyframes) return Fail(keyframes.error());
  Result<animate::Animation> written = WriteAnimationFile(o.output, *skeleton, *keyframes, o.animation);
  if (!written) return Fail(written.error());
  if (!o.quiet) std::cout << DescribeAnimation(*written, o.output, o.animation) << "\n";
  return 0;
}

}  // namespace

Action RegisterExport(CLI::App* app) {
  auto options = std::make_shared<ExportCommandOptions>();
  CLI::App* command = app->add_subcommand(
      "export",
      "A poses file, or a project saved by the app, as an animation for Blender, Maya and game engines: BVH, or "
      "glTF 2.0 (.glb, .gltf), with rotations over the template's rest pose, key timing and in-betweens "
      "(docs/export.md); with --rig, or the project's character, on your own character (docs/retargeting.md).");
  command
      ->add_option("input", options->input,
                   "Poses file written by `keysketch reconstruct -o poses.json`, or a project (.keysketch): its "
                   "keyframes posed and optimized as the app does, at their own frames and the project's fps")
      ->required();
  command->add_option("-o,--output", options->output, "The animation file: .bvh, .glb or .gltf")->required();
  command->add_option("-t,--template", options->template_name,
                      "Template skeleton (default: the one the poses file names)");
  AddExportOptions(command, &options->animation);
  command->add_flag("-q,--quiet", options->quiet, "Print nothing but errors");
  AddForceOption(command, &options->force);
  return [options, command] {
    options->fps_given = command->count("--fps") > 0;
    options->timing_given = command->count("--timing") > 0;
    return RunExport(*options);
  };
}

}  // namespace keysketch::cli
