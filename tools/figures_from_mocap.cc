// figures_from_mocap: draws keyframes of a motion-capture clip as figure files, the way the bundled examples were
// made. Each keyframe is the clip's pose mapped onto a template, seen orthographically from an azimuth about the
// vertical axis, with optional hand-drawing jitter, its joints listed in a shuffled order (figures are unlabeled).
//
//   figures_from_mocap CLIP.bvh OUT_DIR [--keyframes 6] [--azimuth 30] [--jitter 0.005] [--seed 1]
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>

#include "keysketch/io/bvh.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/io/template_file.h"

int main(int argc, char** argv) {
  using namespace keysketch;
  CLI::App app{"Draw keyframes of a motion-capture clip as figure files (docs/figures.md)."};
  std::string clip_path, out_dir, template_name = "human";
  int keyframes = 6, first = 0, last = -1;
  double azimuth_deg = 30, jitter = 0.005, px_per_m = 300;
  unsigned seed = 1;
  app.add_option("clip", clip_path, "BVH clip")->required();
  app.add_option("out", out_dir, "Folder for the figure files (01.json, 02.json, ...)")->required();
  app.add_option("--keyframes", keyframes, "How many keyframes, evenly spaced")->capture_default_str();
  app.add_option("--first", first, "First frame")->capture_default_str();
  app.add_option("--last", last, "Last frame (-1: the clip's last)")->capture_default_str();
  app.add_option("--azimuth", azimuth_deg, "View direction about the vertical axis, degrees")->capture_default_str();
  app.add_option("--jitter", jitter, "Joint jitter, σ as a fraction of the figure's height")->capture_default_str();
  app.add_option("--scale", px_per_m, "Pixels per metre")->capture_default_str();
  app.add_option("--seed", seed, "Random seed")->capture_default_str();
  app.add_option("--template", template_name, "Template")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto fail = [](const std::string& m) {
    std::cerr << "figures_from_mocap: " << m << "\n";
    return 2;
  };
  Result<Skeleton> skeleton = io::LoadSkeleton(template_name, KEYSKETCH_TEMPLATE_DIR);
  if (!skeleton) return fail(skeleton.error());
  Result<io::BvhClip> clip = io::ReadBvh(clip_path);
  if (!clip) return fail(clip.error());
  Result<std::vector<io::MocapMap>> maps = io::ReadMocapMaps(KEYSKETCH_MOCAP_MAP_DIR);
  if (!maps) return fail(maps.error());
  Result<io::MocapMap> map = io::SelectMocapMap(*maps, *clip, clip_path);
  if (!map) return fail(map.error());
  if (last < 0) last = clip->frame_count() - 1;
  if (first < 0 || last >= clip->frame_count() || first > last || keyframes < 1) return fail("bad frame range");
  std::filesystem::create_directories(out_dir);
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  const Eigen::Matrix3d view = Eigen::AngleAxisd(azimuth_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int k = 0; k < keyframes; ++k) {
    const int frame = keyframes == 1 ? first : first + (last - first) * k / (keyframes - 1);
    Result<std::vector<Eigen::Vector3d>> joints = io::MapFrame(*clip, *map, frame, skeleton->joint_names);
    if (!joints) return fail(joints.error());
    std::vector<Eigen::Vector2d> px;
    for (const auto& p : *joints) {
      const Eigen::Vector3d q = view * p;
      px.emplace_back(500 + px_per_m * q.x(), 800 - px_per_m * q.y());
    }
    double top = px[0].y(), bottom = top;
    for (const auto& p : px) top = std::min(top, p.y()), bottom = std::max(bottom, p.y());
    for (auto& p : px) p += jitter * (bottom - top) * Eigen::Vector2d(normal(random), normal(random));
    std::vector<int> order(px.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), random);
    std::vector<int> slot(px.size());
    Figure figure;
    for (size_t i = 0; i < order.size(); ++i) {
      figure.joints_px.push_back((px[order[i]] * 10).array().round() / 10);
      slot[order[i]] = static_cast<int>(i);
    }
    for (const Bone& b : skeleton->bones) figure.bones.emplace_back(slot[b.parent_joint], slot[b.child_joint]);
    char name[32];
    std::snprintf(name, sizeof name, "%02d.json", k + 1);
    std::ofstream(std::filesystem::path(out_dir) / name) << io::FigureToJson(figure) << "\n";
  }
  std::cout << "wrote " << keyframes << " figures to " << out_dir << "\n";
  return 0;
}
