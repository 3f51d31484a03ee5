// Writes the animations the real clients check (Blender, the Khronos glTF validator) into a folder, and
// manifest.json: for every file, where each template joint is in our own in-betweens at every frame from the first
// key to the last, and which Blender bone's head or tail shows it.
//
//   export_fixtures OUT_DIR
//   export_fixtures --expect POSES.json FPS TIMING INTERPOLATION OUT_DIR FILE...
//
// The second form writes only the manifest, for files the command line wrote from POSES.json with
// --fps FPS --timing TIMING --interpolation INTERPOLATION (an end-to-end check of `keysketch`).
//
// The animations: the bundled jumping jack reconstructed with drawn lengths (linear and spline root, .bvh .glb
// .gltf) and with template lengths (stretched bones, so varying lengths); shared motion-capture keyframes (when
// ../shared/data/mocap is there); a quadruped.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/bvh_export.h"
#include "keysketch/io/export_rig.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/gltf_export.h"
#include "keysketch/io/poses_reader.h"
#include "keysketch/io/template_file.h"
#include "keysketch/solve/sequence.h"
#include "mocap_fixture.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using nlohmann::json;

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "export_fixtures: %s\n", message.c_str());
  std::exit(1);
}

std::vector<std::vector<Eigen::Vector3d>> JumpingJack(const Skeleton& human, LengthSource lengths) {
  std::vector<Figure> figures;
  std::vector<std::string> sources;
  for (int k = 1; k <= 8; ++k) {
    const std::string path =
        std::string(KEYSKETCH_SOURCE_DIR) + "/examples/jumping-jacks/0" + std::to_string(k) + ".json";
    Result<Figure> f = io::ReadFigure(path);
    if (!f) Die(f.error());
    figures.push_back(*f);
    sources.push_back(path);
  }
  SequenceOptions options;
  options.lengths = lengths;
  Result<std::vector<Keyframe>> keys = ReconstructSequence(human, figures, sources, {}, options);
  if (!keys) Die(keys.error());
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const Keyframe& key : *keys) out.push_back(key.JointPositions(human));
  return out;
}

// Each bone turned from its rest direction by up to `angle` radians at random.
std::vector<Eigen::Vector3d> NearRest(const Skeleton& s, std::mt19937* random, double angle) {
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> p(s.joint_count(), Eigen::Vector3d(0, 0.55, 0));
  for (int b = 0; b < s.bone_count(); ++b) {
    const Eigen::Vector3d axis = Eigen::Vector3d(normal(*random), normal(*random), normal(*random)).normalized();
    std::uniform_real_distribution<double> amount(0, angle);
    const Eigen::Vector3d d = Eigen::AngleAxisd(amount(*random), axis) * s.rest_pose.direction[b];
    p[s.bones[b].child_joint] = p[s.bones[b].parent_joint] + s.bones[b].rest_length * d;
  }
  return p;
}

json Point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

class Writer {
 public:
  explicit Writer(std::filesystem::path dir) : dir_(std::move(dir)) {}

  void Add(const std::string& name, const animate::Animation& a) {
    Write(name + ".bvh", a, "bvh", io::AnimationToBvh(a));
    for (auto [ext, container] : {std::pair{".glb", io::GltfContainer::kBinary}, {".gltf", io::GltfContainer::kText}}) {
      Result<std::string> bytes = io::AnimationToGltf(a, container);
      if (!bytes) Die(bytes.error());
      Write(name + ext, a, "gltf", *bytes);
    }
  }

  // A glTF file with the keys alone: Blender's in-betweens are measured and reported, not held to the tolerance.
  void AddKeysOnly(const std::string& name, const animate::Animation& a) {
    Result<std::string> bytes =
        io::AnimationToGltf(a, io::GltfContainer::kBinary, io::GltfOptions{io::GltfSamples::kKeys});
    if (!bytes) Die(bytes.error());
    Write(name + ".glb", a, "gltf", *bytes);
    files_.back()["check_inbetweens"] = false;
  }

  // Only the manifest entry, for a file written elsewhere.
  void Expect(const std::string& file, const animate::Animation& a) {
    const std::string ext = std::filesystem::path(file).extension().string();
    Entry(file, a, ext == ".bvh" ? "bvh" : "gltf");
  }

  void Finish() {
    json manifest;
    manifest["files"] = files_;
    if (Status s = io::WriteFileAtomically((dir_ / "manifest.json").string(), manifest.dump(1)); !s) Die(s.error());
    std::printf("export_fixtures: %zu files in %s\n", files_.size(), dir_.string().c_str());
  }

 private:
  void Write(const std::string& file, const animate::Animation& a, const std::string& format,
             const std::string& bytes) {
    if (Status s = io::WriteFileAtomically((dir_ / file).string(), bytes); !s) Die(s.error());
    Entry(file, a, format);
  }

  void Entry(const std::string& file, const animate::Animation& a, const std::string& format) {
    const io::ExportRig rig = io::MakeExportRig(a.skeleton);
    json entry;
    entry["file"] = file;
    entry["format"] = format;
    entry["fps"] = a.fps;
    entry["height"] = a.FigureHeight();
    entry["root_path"] = a.root_path == animate::RootPath::kSpline ? "spline" : "linear";
    entry["joints"] = json::array();
    for (int j = 0; j < a.skeleton.joint_count(); ++j) {
      const int n = rig.joint_node[j];
      const io::RigNode& node = rig.nodes[n];
      json joint;
      joint["name"] = a.skeleton.joint_names[j];
      // A BVH End Site is no Blender bone: the bone it ends shows it with its tail.
      const bool tail = format == "bvh" && node.end && !io::OffsetVaries(rig, a, n);
      joint["bone"] = tail ? rig.nodes[node.parent].name : node.name;
      joint["end"] = tail ? "tail" : "head";
      entry["joints"].push_back(joint);
    }
    entry["frames"] = json::array();
    const int first = a.key_frames.front();
    for (int f = first; f <= a.key_frames.back(); ++f) {
      json frame;
      frame["frame"] = f;
      // The BVH importer puts file frame 0 at Blender frame 1; the glTF importer puts time t at frame t·fps.
      frame["blender_frame"] = format == "bvh" ? f - first + 1 : f;
      frame["key"] = std::find(a.key_frames.begin(), a.key_frames.end(), f) != a.key_frames.end();
      frame["joints"] = json::array();
      for (const Eigen::Vector3d& p : animate::JointPositions(a.skeleton, animate::SampleAnimation(a, f))) {
        frame["joints"].push_back(Point(p));
      }
      entry["frames"].push_back(frame);
    }
    files_.push_back(entry);
  }

  std::filesystem::path dir_;
  json files_ = json::array();
};

animate::Animation Make(const Skeleton& s, const std::vector<std::vector<Eigen::Vector3d>>& keys,
                        animate::RootPath path, const animate::AnimationOptions& base = {}) {
  animate::AnimationOptions options = base;
  options.root_path = path;
  Result<animate::Animation> a = animate::MakeAnimation(s, keys, options);
  if (!a) Die(a.error());
  return *a;
}

}  // namespace
}  // namespace keysketch

int ExpectFromPoses(int argc, char** argv) {
  using namespace keysketch;
  if (argc < 8) Die("usage: export_fixtures --expect POSES.json FPS TIMING INTERPOLATION OUT_DIR FILE...");
  const std::string poses = argv[2];
  Result<std::string> name = io::ReadPosesTemplateName(poses);
  if (!name) Die(name.error());
  Result<Skeleton> skeleton = io::LoadSkeleton(*name, KEYSKETCH_TEMPLATE_DIR);
  if (!skeleton) Die(skeleton.error());
  Result<std::vector<std::vector<Eigen::Vector3d>>> keys = io::ReadPosesJoints(poses, *skeleton);
  if (!keys) Die(keys.error());
  animate::AnimationOptions options;
  options.fps = std::stod(argv[3]);
  const std::string timing = argv[4];
  if (timing.find(',') == std::string::npos) {
    options.frame_step = std::stoi(timing);
  } else {
    for (size_t at = 0; at < timing.size();) {
      const size_t comma = std::min(timing.find(',', at), timing.size());
      options.key_frames.push_back(std::stoi(timing.substr(at, comma - at)));
      at = comma + 1;
    }
  }
  options.root_path = std::string(argv[5]) == "spline" ? animate::RootPath::kSpline : animate::RootPath::kLinear;
  Result<animate::Animation> a = animate::MakeAnimation(*skeleton, *keys, options);
  if (!a) Die(a.error());
  Writer out(argv[6]);
  for (int i = 7; i < argc; ++i) out.Expect(argv[i], *a);
  out.Finish();
  return 0;
}

int main(int argc, char** argv) {
  using namespace keysketch;
  if (argc > 1 && std::string(argv[1]) == "--expect") return ExpectFromPoses(argc, argv);
  if (argc != 2) Die("usage: export_fixtures OUT_DIR");
  std::filesystem::create_directories(argv[1]);
  Writer out(argv[1]);
  const Skeleton human = testing::LoadBundled("human");

  const auto drawn = JumpingJack(human, LengthSource::kLongestDrawn);
  out.Add("jumping-jacks-linear", Make(human, drawn, animate::RootPath::kLinear));
  out.Add("jumping-jacks-spline", Make(human, drawn, animate::RootPath::kSpline));
  out.AddKeysOnly("jumping-jacks-keys-only", Make(human, drawn, animate::RootPath::kLinear));
  out.AddKeysOnly("jumping-jacks-spline-keys-only", Make(human, drawn, animate::RootPath::kSpline));
  animate::AnimationOptions timed;
  timed.fps = 30;
  timed.key_frames = {0, 8, 20, 26, 40, 48, 60, 75};
  out.Add("jumping-jacks-timed", Make(human, drawn, animate::RootPath::kSpline, timed));
  // Template lengths at the robust scale leave some bones stretched in some keyframes: lengths vary.
  out.Add("jumping-jacks-stretched",
          Make(human, JumpingJack(human, LengthSource::kTemplate), animate::RootPath::kLinear));

  std::string why;
  const auto clips = testing::LoadSharedMocap(human, 24, &why);
  if (clips.empty()) std::printf("export_fixtures: no motion-capture files (%s)\n", why.c_str());
  for (const auto& clip : clips) {
    for (const char* wanted : {"cmu135_frontkick", "dataset-1_run_normal_001", "dab"}) {
      if (clip.name.find(wanted) == std::string::npos) continue;
      std::vector<std::vector<Eigen::Vector3d>> keys(clip.frames.begin(), clip.frames.begin() + 8);
      out.Add(std::string("mocap-") + wanted, Make(human, keys, animate::RootPath::kSpline));
    }
  }

  const Skeleton quadruped = testing::LoadBundled("quadruped");
  std::mt19937 random(7);
  std::vector<std::vector<Eigen::Vector3d>> dog;
  for (int k = 0; k < 5; ++k) dog.push_back(NearRest(quadruped, &random, 0.5));
  out.Add("quadruped", Make(quadruped, dog, animate::RootPath::kSpline));
  out.Finish();
  return 0;
}
