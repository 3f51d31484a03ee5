// draw_pages: generated pen-on-paper pages of stick figures, for trying the scan reader and for examples/scans/.
//   draw_pages OUT_DIR [--count N] [--seed S] [--kind a4|phone|sheet|red|tilted] [--png]
// Writes OUT_DIR/page-NN.jpg (or .png) and OUT_DIR/page-NN.truth-K.json: the true figure, template order (for
// tilted photos, as photographed, and page-NN.flat-K.json: on the flat page).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "keysketch/io/figure_file.h"
#include "mocap_fixture.h"
#include "scan_pages.h"
#include "synthetic.h"

int main(int argc, char** argv) {
  using namespace keysketch;
  CLI::App app{
      "Draw stick figures of motion-capture poses (random standing poses without the shared data) as a "
      "pen on paper does, with their true joint positions."};
  std::string out_dir, kind = "a4";
  int count = 3;
  unsigned seed = 1;
  bool png = false;
  app.add_option("out", out_dir, "Folder to write the pages in")->required();
  app.add_option("--count", count, "Pages")->capture_default_str();
  app.add_option("--seed", seed, "Random seed")->capture_default_str();
  app.add_option("--kind", kind,
                 "a4 (one figure, 300 dpi), phone (3024x4032), sheet (six thumbnails), red (red ink "
                 "over a pencil sketch), tilted (an A4 page photographed at an angle on a table)")
      ->check(CLI::IsMember({"a4", "phone", "sheet", "red", "tilted"}))
      ->capture_default_str();
  app.add_flag("--png", png, "PNG instead of JPEG");
  CLI11_PARSE(app, argc, argv);

  const Skeleton human = testing::LoadBundled("human");
  std::string why;
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (const auto& clip : testing::LoadSharedMocap(human, 12, &why))
    poses.insert(poses.end(), clip.frames.begin(), clip.frames.end());
  std::mt19937 random(seed);
  testing::PageStyle style;
  style.jpeg = !png;
  if (kind == "phone") {
    style.width_px = 3024, style.height_px = 4032, style.dot_radius_px = 20, style.line_width_px = 6;
  } else if (kind == "sheet") {
    style.dot_radius_px = 8, style.line_width_px = 3;
  } else if (kind == "tilted") {
    style.tilt = 0.06;
  } else if (kind == "red") {
    style.ink = testing::PageInk::kRed, style.sketch_underneath = true;
  }
  std::filesystem::create_directories(out_dir);
  for (int p = 0; p < count; ++p) {
    const int figures = kind == "sheet" ? 6 : 1;
    const double height = kind == "sheet" ? 620 : kind == "phone" ? 2200 : 2000;
    std::vector<Figure> on_page;
    while (static_cast<int>(on_page.size()) < figures) {
      const int k = static_cast<int>(on_page.size());
      const auto pose =
          poses.empty() ? testing::RandomStandingHuman(human, &random, 0.9) : poses[random() % poses.size()];
      const Eigen::Vector2d centre = kind == "sheet" ? Eigen::Vector2d(450 + 790 * (k % 3), 800 + 1500 * (k / 3))
                                                     : Eigen::Vector2d(0.5 * style.width_px, 0.5 * style.height_px);
      Figure f =
          testing::PlaceFigure(human, pose, std::uniform_real_distribution<double>(0, 6.283)(random), height, centre);
      if (testing::Drawable(f, 1.25 * style.dot_radius_px)) on_page.push_back(std::move(f));
    }
    const testing::DrawnPage page = testing::DrawPage(on_page, style, seed * 1000 + p);
    char name[32];
    std::snprintf(name, sizeof name, "page-%02d", p + 1);
    const std::string base = (std::filesystem::path(out_dir) / name).string();
    std::ofstream(base + (png ? ".png" : ".jpg"), std::ios::binary) << page.encoded;
    for (size_t k = 0; k < page.truth.size(); ++k) {
      std::ofstream(base + ".truth-" + std::to_string(k + 1) + ".json") << io::FigureToJson(page.truth[k]);
      if (!page.truth_flat.empty()) {
        std::ofstream(base + ".flat-" + std::to_string(k + 1) + ".json") << io::FigureToJson(page.truth_flat[k]);
      }
    }
    std::cout << base << (png ? ".png" : ".jpg") << ": " << page.truth.size() << " figures\n";
  }
  return 0;
}
