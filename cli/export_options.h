// Options shared by the subcommands that write animations (reconstruct -o anim.glb, export), and writing one.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/animate/animation.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/gltf_export.h"

namespace keysketch::cli {

struct ExportOptions {
  double fps = 24;
  std::string timing = "12";              // N: every N frames from 0; or frame numbers "0,12,30,..."
  std::string interpolation = "linear";   // the root's path: linear | spline
  std::string gltf_samples = "adaptive";  // adaptive | keys | frames (io/gltf_export.h GltfSamples)
  std::string rig;         // a character to drive instead of the template's skeleton (docs/retargeting.md)
  std::string map;         // the character's bone map; empty: chosen by its bone names
  bool print_map = false;  // print the bone map used
};

// Adds --fps, --timing, --interpolation, --gltf-samples, --rig, --map and --print-map.
void AddExportOptions(CLI::App* command, ExportOptions* options);

enum class OutputFormat { kPoses, kBvh, kGlb, kGltf, kUnknown };
// By the file's extension, any case: .json poses, .bvh, .glb, .gltf; "-" is poses on stdout.
OutputFormat FormatOf(const std::string& path);
bool IsAnimation(OutputFormat format);

Result<animate::AnimationOptions> ToAnimationOptions(const ExportOptions& options);

// --gltf-samples as the glTF writer's options.
io::GltfOptions GltfOptionsOf(const ExportOptions& options);

// The files the options read (the character and its map), for CheckOutput.
std::vector<std::string> ExportInputs(const ExportOptions& options);

// Turns keyframe joint positions (K × J, template units) into an animation and writes it atomically in the format
// `path` names (.bvh, .glb or .gltf) — on the template's skeleton, or retargeted onto options.rig — so that a
// failure leaves no file. Returns the animation (on the template) that was written.
Result<animate::Animation> WriteAnimationFile(const std::string& path, const Skeleton& skeleton,
                                              const std::vector<std::vector<Eigen::Vector3d>>& keyframes,
                                              const ExportOptions& options);

// "wrote 8 keyframes, frames 0-84 at 24 fps (linear root), to anim.glb", with " on hero.glb" for a character.
std::string DescribeAnimation(const animate::Animation& animation, const std::string& path,
                              const ExportOptions& options);

}  // namespace keysketch::cli
