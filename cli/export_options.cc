#include "export_options.h"

#include <charconv>
#include <iostream>
#include <sstream>

#include "cli_options.h"

#include "keysketch/io/atomic_file.h"
#include "keysketch/io/file_name.h"
#include "keysketch/io/gltf_export.h"
#include "keysketch/retarget/bone_map.h"
#include "keysketch/shot/shot_export.h"

namespace keysketch::cli {
namespace {

bool ParseInt(const std::string& s, int* out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
}

}  // namespace

void AddExportOptions(CLI::App* command, ExportOptions* options) {
  command->add_option("--fps", options->fps, "Frames per second of the animation (.bvh, .glb, .gltf)")
      ->capture_default_str()
      ->check(Between(1.0, 1000.0));
  command
      ->add_option("--timing", options->timing,
                   "Each keyframe's frame number: N for every N frames from frame 0, or one number per keyframe, "
                   "comma-separated and increasing (0,12,30,...)")
      ->capture_default_str();
  command
      ->add_option("--interpolation", options->interpolation,
                   "The root's path between keys: linear, or spline (Catmull-Rom through the keys); joint "
                   "rotations are always slerped")
      ->capture_default_str()
      ->check(CLI::IsMember({"linear", "spline"}));
  command
      ->add_option("--gltf-samples", options->gltf_samples,
                   "glTF sample times: keys (the keyframes only), adaptive (also whole frames wherever a joint "
                   "would turn over 10 degrees between samples, so Blender's importer shows our in-betweens), or "
                   "frames (every frame)")
      ->capture_default_str()
      ->check(CLI::IsMember({"adaptive", "keys", "frames"}));
  command
      ->add_option("--rig", options->rig,
                   "Your own character to animate instead of the template's skeleton: a .glb or .gltf (e.g. a "
                   "Mixamo, Character Creator, Rigify or Unreal rig exported from Blender), written back as .glb "
                   "or .gltf with its meshes and materials, or a .bvh skeleton, written back as .bvh "
                   "(docs/retargeting.md)")
      ->check(CLI::ExistingFile);
  command
      ->add_option("--map", options->map,
                   "The character's bone map (template joint: bone name, as in data/rig_maps); default: the map "
                   "that fits its bone names")
      ->check(CLI::ExistingFile);
  command->add_flag("--print-map", options->print_map, "Print which of the character's bones stands at each joint");
}

std::vector<std::string> ExportInputs(const ExportOptions& options) {
  std::vector<std::string> inputs;
  if (!options.rig.empty()) inputs.push_back(options.rig);
  if (!options.map.empty()) inputs.push_back(options.map);
  return inputs;
}

OutputFormat FormatOf(const std::string& path) {
  if (path == "-") return OutputFormat::kPoses;
  const std::string ext = io::LowerExtension(path);
  if (ext == ".json") return OutputFormat::kPoses;
  if (ext == ".bvh") return OutputFormat::kBvh;
  if (ext == ".glb") return OutputFormat::kGlb;
  if (ext == ".gltf") return OutputFormat::kGltf;
  return OutputFormat::kUnknown;
}

bool IsAnimation(OutputFormat format) {
  return format == OutputFormat::kBvh || format == OutputFormat::kGlb || format == OutputFormat::kGltf;
}

Result<animate::AnimationOptions> ToAnimationOptions(const ExportOptions& options) {
  animate::AnimationOptions out;
  out.fps = options.fps;
  out.root_path = options.interpolation == "spline" ? animate::RootPath::kSpline : animate::RootPath::kLinear;
  if (options.timing.find(',') == std::string::npos) {
    if (!ParseInt(options.timing, &out.frame_step) || out.frame_step < 1) {
      return Error{"--timing: '" + options.timing + "' is neither a whole number of frames ≥ 1 nor a list of frames"};
    }
    return out;
  }
  std::stringstream list(options.timing);
  std::string item;
  while (std::getline(list, item, ',')) {
    int frame = 0;
    if (!ParseInt(item, &frame)) return Error{"--timing: '" + item + "' is not a whole frame number"};
    out.key_frames.push_back(frame);
  }
  return out;
}

io::GltfOptions GltfOptionsOf(const ExportOptions& options) {
  io::GltfOptions gltf;
  if (options.gltf_samples == "keys") gltf.samples = io::GltfSamples::kKeys;
  if (options.gltf_samples == "frames") gltf.samples = io::GltfSamples::kEveryFrame;
  return gltf;
}

Result<animate::Animation> WriteAnimationFile(const std::string& path, const Skeleton& skeleton,
                                              const std::vector<std::vector<Eigen::Vector3d>>& keyframes,
                                              const ExportOptions& options) {
  const OutputFormat format = FormatOf(path);
  if (!IsAnimation(format)) return Error{path + ": not an animation file (.bvh, .glb or .gltf)"};
  Result<animate::AnimationOptions> animation_options = ToAnimationOptions(options);
  if (!animation_options) return Error{animation_options.error()};
  Result<animate::Animation> animation = animate::MakeAnimation(skeleton, keyframes, *animation_options);
  if (!animation) return Error{(options.timing.find(',') != std::string::npos ? "--timing: " : "") + animation.error()};
  std::unique_ptr<retarget::CharacterPoser> character;
  if (!options.rig.empty()) {
    Result<std::unique_ptr<retarget::CharacterPoser>> read = ReadCharacterPoser(options.rig, options.map, skeleton);
    if (!read) return Error{read.error()};
    character = std::move(*read);
    if (options.print_map)
      std::cout << retarget::DescribeBoneMap(character->map(), character->character().rig, skeleton);
  }
  Result<std::string> bytes = AnimationFileBytes(*animation, path, character.get(), GltfOptionsOf(options));
  if (!bytes) return Error{bytes.error()};
  if (Status written = io::WriteFileAtomically(path, *bytes); !written) return Error{written.error()};
  return animation;
}

std::string DescribeAnimation(const animate::Animation& a, const std::string& path, const ExportOptions& options) {
  std::ostringstream s;
  s << "wrote " << a.key_count() << " keyframes, frames " << a.key_frames.front() << "-" << a.key_frames.back()
    << " at " << a.fps << " fps (" << (a.root_path == animate::RootPath::kSpline ? "spline" : "linear") << " root), "
    << (options.rig.empty() ? "" : "on " + options.rig + ", ") << "to " << path;
  return s.str();
}

}  // namespace keysketch::cli
