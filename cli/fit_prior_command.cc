// keysketch fit-prior CLIPS... -o FILE: fit a template's bone-direction prior to motion-capture clips.
#include <filesystem>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/core/direction_prior_fitter.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_file.h"

namespace keysketch::cli {
namespace {

struct FitPriorOptions {
  std::string template_name = "human";
  std::vector<std::string> clips;
  std::string maps;
  std::string output;
  double kernel_deg = 12;
  int stride = 4;
  bool force = false;
};

int RunFitPrior(const FitPriorOptions& o) {
  namespace fs = std::filesystem;
  Result<Skeleton> skeleton = LoadTemplate(o.template_name);
  if (!skeleton) return Fail(skeleton.error());
  Result<std::vector<io::MocapMap>> maps = io::ReadMocapMaps(o.maps);
  if (!maps) return Fail(maps.error());
  std::vector<fs::path> files;
  for (const std::string& c : o.clips) {
    Result<std::vector<std::string>> listed = io::ListBvhClips(c);
    if (!listed) return Fail(listed.error());
    files.insert(files.end(), listed->begin(), listed->end());
  }
  std::vector<std::string> inputs = FilesIn(o.maps, ".json");
  inputs.push_back(io::TemplateFilePath(o.template_name, TemplateDir()));
  for (const fs::path& file : files) inputs.push_back(file.string());
  if (Status ok = CheckOutput(o.output, inputs, o.force); !ok) return Fail(ok.error());
  if (Status ok = CheckJsonName(o.output, "a prior file"); !ok) return Fail(ok.error());
  DirectionPriorFitter fitter(*skeleton, o.kernel_deg);
  std::vector<std::string> names;
  for (size_t i = 0; i < files.size(); ++i) {
    Result<io::BvhClip> clip = io::ReadBvh(files[i].string());
    if (!clip) return Fail(clip.error());
    if (clip->frame_count() == 0) {  // nothing to learn from; a folder's other clips still count
      std::cerr << "keysketch: warning: " << files[i].string() << ": the clip has no frames; it is left out\n";
      continue;
    }
    Result<io::MocapMap> map = io::SelectMocapMap(*maps, *clip, files[i].string());
    if (!map) return Fail(map.error());
    for (int f = 0; f < clip->frame_count(); f += o.stride) {
      Result<std::vector<Eigen::Vector3d>> joints = io::MapFrame(*clip, *map, f, skeleton->joint_names);
      if (!joints) return Fail(files[i].string() + ": " + joints.error());
      fitter.AddPose(*joints, 0);
    }
    names.push_back(files[i].filename().string());
    std::cerr << "[" << i + 1 << "/" << files.size() << "] " << files[i].string() << "\n";
  }
  if (names.empty()) return Fail("fit-prior: none of the clips has a frame; no prior is written");
  if (Status written = io::WriteFileAtomically(o.output, io::PriorToJson(fitter.Fit(), *skeleton, names)); !written) {
    return Fail(written.error());
  }
  std::cout << "fitted the `" << skeleton->name << "` prior to " << names.size()
            << (names.size() == 1 ? " clip: " : " clips: ") << o.output << "\n";
  return 0;
}

}  // namespace

Action RegisterFitPrior(CLI::App* app) {
  auto o = std::make_shared<FitPriorOptions>();
  o->maps = io::DataFolder() + "/data/mocap_maps";
  CLI::App* command = app->add_subcommand(
      "fit-prior", "Fit a template's learned bone-direction prior (docs/evaluation.md) to motion-capture clips.");
  command->add_option("clips", o->clips, "BVH clips or folders of them (read recursively)")->required();
  command->add_option("-o,--output", o->output, "The prior file to write, e.g. templates/human.prior.json")->required();
  command->add_option("-t,--template", o->template_name, "Template skeleton")->capture_default_str();
  command->add_option("--maps", o->maps, "Folder of joint maps (docs/mocap-maps.md)")->capture_default_str();
  command->add_option("--kernel", o->kernel_deg, "Kernel spread, degrees")
      ->capture_default_str()
      ->check(Between(1.0, 90.0));
  command->add_option("--stride", o->stride, "Use every Nth frame")->capture_default_str()->check(CLI::Range(1, 1000));
  AddForceOption(command, &o->force);
  return [o] { return RunFitPrior(*o); };
}

}  // namespace keysketch::cli
