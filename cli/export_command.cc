// keysketch export POSES.json -o anim.glb: a poses file (docs/poses.md) as an animation (docs/export.md).
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "export_options.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/poses_reader.h"
#include "keysketch/io/template_file.h"
#include "keysketch/retarget/bone_map.h"
#include "keysketch/retarget/character.h"

namespace keysketch::cli {
namespace {

struct ExportCommandOptions {
  std::string poses;
  std::string template_name;  // empty: the poses file's
  std::string output;
  ExportOptions animation;
  std::string rig;  // a character to drive instead of the template's own skeleton
  std::string map;  // its bone map; empty: chosen by the bone names
  bool print_map = false;
  bool quiet = false;
  bool force = false;
};

// export --rig: the poses drive the character's own skeleton, written in the character's format.
int RunRetarget(const ExportCommandOptions& o, const Skeleton& skeleton,
                const std::vector<std::vector<Eigen::Vector3d>>& keyframes) {
  Result<retarget::Character> character = retarget::ReadCharacter(o.rig);
  if (!character) return Fail(character.error());
  Result<retarget::BoneMap> map =
      retarget::CharacterBoneMap(*character, skeleton, o.map,
                                 {std::string(KEYSKETCH_SOURCE_DIR) + "/data/rig_maps",
                                  std::string(KEYSKETCH_SOURCE_DIR) + "/data/mocap_maps"});
  if (!map) return Fail(map.error());
  if (o.print_map) std::cout << retarget::DescribeBoneMap(*map, character->rig, skeleton);
  Result<io::AnimationOptions> options = ToAnimationOptions(o.animation);
  if (!options) return Fail(options.error());
  Result<io::Animation> animation = io::MakeAnimation(skeleton, keyframes, *options);
  if (!animation) return Fail(animation.error());
  Result<std::string> bytes = retarget::RetargetedFile(*character, *map, *animation, o.output);
  if (!bytes) return Fail(bytes.error());
  if (Status written = io::WriteFileAtomically(o.output, *bytes); !written) return Fail(written.error());
  if (!o.quiet) {
    std::cout << "wrote " << animation->key_count() << " keyframes, frames 0-" << animation->key_frames.back()
              << " at " << animation->fps << " fps, on " << o.rig << " (bone map " << map->name << "), to "
              << o.output << "\n";
  }
  return 0;
}

int RunExport(const ExportCommandOptions& o) {
  if (!IsAnimation(FormatOf(o.output))) return Fail(o.output + ": not an animation file (.bvh, .glb or .gltf)");
  std::string name = o.template_name;
  if (name.empty()) {
    Result<std::string> from_file = io::ReadPosesTemplateName(o.poses);
    if (!from_file) return Fail(from_file.error());
    name = *from_file;
  }
  std::vector<std::string> inputs = {o.poses, io::TemplateFilePath(name, TemplateDir())};
  if (!o.rig.empty()) inputs.push_back(o.rig);
  if (!o.map.empty()) inputs.push_back(o.map);
  if (Status ok = CheckOutput(o.output, inputs, o.force); !ok) return Fail(ok.error());
  Result<Skeleton> skeleton = io::LoadSkeleton(name, TemplateDir());
  if (!skeleton) return Fail(skeleton.error());
  Result<std::vector<std::vector<Eigen::Vector3d>>> keyframes = io::ReadPosesJoints(o.poses, *skeleton);
  if (!keyframes) return Fail(keyframes.error());
  if (!o.rig.empty()) return RunRetarget(o, *skeleton, *keyframes);
  Result<io::Animation> written = WriteAnimationFile(o.output, *skeleton, *keyframes, o.animation);
  if (!written) return Fail(written.error());
  if (!o.quiet) std::cout << DescribeAnimation(*written, o.output) << "\n";
  return 0;
}

}  // namespace

Action RegisterExport(CLI::App* app) {
  auto options = std::make_shared<ExportCommandOptions>();
  CLI::App* command = app->add_subcommand(
      "export", "A poses file as an animation for Blender, Maya and game engines: BVH, or glTF 2.0 (.glb, .gltf), "
                "with rotations over the template's rest pose, key timing and in-betweens (docs/export.md).");
  command->add_option("poses", options->poses, "Poses file written by `keysketch reconstruct -o poses.json`")
      ->required();
  command->add_option("-o,--output", options->output, "The animation file: .bvh, .glb or .gltf")->required();
  command->add_option("-t,--template", options->template_name,
                      "Template skeleton (default: the one the poses file names)");
  AddExportOptions(command, &options->animation);
  command->add_option("--rig", options->rig,
                      "A character to animate instead of the template's skeleton: a .glb or .gltf (a Mixamo, "
                      "Character Creator, Rigify or Unreal rig exported from Blender) written back as .glb/.gltf "
                      "with its meshes and materials, or a .bvh skeleton written back as .bvh (docs/retargeting.md)")
      ->check(CLI::ExistingFile);
  command->add_option("--map", options->map,
                      "The rig's bone map (template joint: bone name, the format of data/rig_maps); default: chosen "
                      "by the rig's bone names")
      ->check(CLI::ExistingFile);
  command->add_flag("--print-map", options->print_map, "Print which rig bone stands at each template joint");
  command->add_flag("-q,--quiet", options->quiet, "Print nothing but errors");
  AddForceOption(command, &options->force);
  return [options] { return RunExport(*options); };
}

}  // namespace keysketch::cli
