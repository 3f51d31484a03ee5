// keysketch export POSES.json -o anim.glb: a poses file (docs/poses.md) as an animation (docs/export.md).
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "export_options.h"
#include "keysketch/io/poses_reader.h"
#include "keysketch/io/template_file.h"

namespace keysketch::cli {
namespace {

struct ExportCommandOptions {
  std::string poses;
  std::string template_name;  // empty: the poses file's
  std::string output;
  ExportOptions animation;
  bool quiet = false;
  bool force = false;
};

int RunExport(const ExportCommandOptions& o) {
  if (!IsAnimation(FormatOf(o.output))) return Fail(o.output + ": not an animation file (.bvh, .glb or .gltf)");
  std::string name = o.template_name;
  if (name.empty()) {
    Result<std::string> from_file = io::ReadPosesTemplateName(o.poses);
    if (!from_file) return Fail(from_file.error());
    name = *from_file;
  }
  std::vector<std::string> inputs = {o.poses, io::TemplateFilePath(name, TemplateDir())};
  for (const std::string& input : ExportInputs(o.animation)) inputs.push_back(input);
  if (Status ok = CheckOutput(o.output, inputs, o.force); !ok) return Fail(ok.error());
  Result<Skeleton> skeleton = io::LoadSkeleton(name, TemplateDir());
  if (!skeleton) return Fail(skeleton.error());
  Result<std::vector<std::vector<Eigen::Vector3d>>> keyframes = io::ReadPosesJoints(o.poses, *skeleton);
  if (!keyframes) return Fail(keyframes.error());
  Result<io::Animation> written = WriteAnimationFile(o.output, *skeleton, *keyframes, o.animation);
  if (!written) return Fail(written.error());
  if (!o.quiet) std::cout << DescribeAnimation(*written, o.output, o.animation) << "\n";
  return 0;
}

}  // namespace

Action RegisterExport(CLI::App* app) {
  auto options = std::make_shared<ExportCommandOptions>();
  CLI::App* command = app->add_subcommand(
      "export",
      "A poses file as an animation for Blender, Maya and game engines: BVH, or glTF 2.0 (.glb, .gltf), "
      "with rotations over the template's rest pose, key timing and in-betweens (docs/export.md); "
      "with --rig, on your own character (docs/retargeting.md).");
  command->add_option("poses", options->poses, "Poses file written by `keysketch reconstruct -o poses.json`")
      ->required();
  command->add_option("-o,--output", options->output, "The animation file: .bvh, .glb or .gltf")->required();
  command->add_option("-t,--template", options->template_name,
                      "Template skeleton (default: the one the poses file names)");
  AddExportOptions(command, &options->animation);
  command->add_flag("-q,--quiet", options->quiet, "Print nothing but errors");
  AddForceOption(command, &options->force);
  return [options] { return RunExport(*options); };
}

}  // namespace keysketch::cli
