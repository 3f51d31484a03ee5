// The scan reader on an A4 page at 300 dpi (2480 × 3508, one generated pen drawing, JPEG): the whole parse, each
// stage, and the joints found by the distance-transform threshold against the paper's repeated erosion.
#include <benchmark/benchmark.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "keysketch/scan/scan.h"
#include "scan_internal.h"
#include "scan_pages.h"
#include "synthetic.h"

namespace keysketch {
namespace {

struct Fixture {
  std::string encoded;
  cv::Mat page, ink, darkness;
  scan::internal::InkGroup group;
  int joints = 15;
  Fixture() {
    const Skeleton human = testing::LoadBundled("human");
    std::mt19937 random(5);
    Figure figure;
    do {
      figure = testing::PlaceFigure(human, testing::RandomStandingHuman(human, &random, 0.7), 0.4, 2400, {1240, 1754});
    } while (!testing::Drawable(figure, 21));
    testing::PageStyle style;
    encoded = testing::DrawPage({figure}, style, 9).encoded;
    page = cv::imdecode(cv::Mat(1, static_cast<int>(encoded.size()), CV_8U, encoded.data()), cv::IMREAD_COLOR);
    ink = scan::internal::BinarizeInk(page, std::nullopt, &darkness);
    group = scan::internal::SplitInk(ink).front();
    joints = human.joint_count();
  }
};

Fixture& Get() {
  static Fixture fixture;
  return fixture;
}

void BM_ScanPageJpeg(benchmark::State& state) {
  Fixture& f = Get();
  scan::ScanOptions options;
  options.joint_count = f.joints;
  for (auto _ : state) {
    auto figures = scan::ScanImageBytes(f.encoded, "page.jpg", options);
    if (!figures) state.SkipWithError(figures.error().c_str());
    benchmark::DoNotOptimize(figures);
  }
}
void BM_Decode(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        cv::imdecode(cv::Mat(1, static_cast<int>(f.encoded.size()), CV_8U, f.encoded.data()), cv::IMREAD_COLOR));
  }
}
void BM_FindPage(benchmark::State& state) {  // looking for a photographed page's outline (none on a scan)
  Fixture& f = Get();
  for (auto _ : state) benchmark::DoNotOptimize(scan::internal::FindPage(f.page));
}
void BM_Binarize(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) benchmark::DoNotOptimize(scan::internal::BinarizeInk(f.page, std::nullopt));
}
void BM_RemovePrintedLines(benchmark::State& state) {  // plain paper: the search finds no line to take out
  Fixture& f = Get();
  for (auto _ : state) {
    cv::Mat ink = f.ink.clone();
    benchmark::DoNotOptimize(scan::internal::RemovePrintedLines(&ink, f.darkness));
  }
}
void BM_SplitInk(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) benchmark::DoNotOptimize(scan::internal::SplitInk(f.ink));
}
void BM_JointsByDistanceTransform(benchmark::State& state) {
  Fixture& f = Get();
  const cv::Mat full = f.group.ink == scan::internal::kInk;  // as ReadGroup reads joints: full ink only
  for (auto _ : state) {
    auto r = scan::internal::FindJointsByDistance(full, f.joints);
    if (!r.ok) state.SkipWithError("no threshold gives 15 regions");
    benchmark::DoNotOptimize(r);
  }
}
void BM_JointsByRepeatedErosion(benchmark::State& state) {  // the paper's method, on the same figure
  Fixture& f = Get();
  const cv::Mat full = f.group.ink == scan::internal::kInk;
  for (auto _ : state) {
    auto r = scan::internal::FindJointsByErosion(full, f.joints);
    if (!r.ok) state.SkipWithError("no erosion step gives 15 regions");
    state.counters["erosions"] = r.threshold_px;
    benchmark::DoNotOptimize(r);
  }
}
void BM_Bones(benchmark::State& state) {
  Fixture& f = Get();
  const cv::Mat full = f.group.ink == scan::internal::kInk;
  const auto joints = scan::internal::FindJointsByDistance(full, f.joints);
  for (auto _ : state) {
    benchmark::DoNotOptimize(scan::internal::FindBones(full, joints.centres_px, joints.radii_px, joints.threshold_px));
  }
}

// Pages at other resolutions and a sheet, drawn once each on first use.
const std::string& Page(const std::string& key, const std::function<std::string()>& draw) {
  static std::map<std::string, std::string> pages;
  auto found = pages.find(key);
  if (found == pages.end()) found = pages.emplace(key, draw()).first;
  return found->second;
}

// A random standing human `height_px` tall at `centre`, drawable with dots of `dot_radius_px`.
Figure Standing(const Skeleton& human, std::mt19937* random, double height_px, const Eigen::Vector2d& centre,
                double dot_radius_px) {
  Figure figure;
  do {
    figure = testing::PlaceFigure(human, testing::RandomStandingHuman(human, random, 0.7), 0.4, height_px, centre);
  } while (!testing::Drawable(figure, dot_radius_px));
  return figure;
}

void ScanAndCount(benchmark::State& state, const std::string& encoded, size_t figures_expected) {
  scan::ScanOptions options;
  options.joint_count = 15;
  for (auto _ : state) {
    auto figures = scan::ScanImageBytes(encoded, "page.jpg", options);
    if (!figures || figures->size() != figures_expected) {
      state.SkipWithError(figures ? "wrong number of figures read" : figures.error().c_str());
      break;
    }
    benchmark::DoNotOptimize(figures);
  }
}

// The fixture's page drawn at 150, 300 and 600 dpi (everything scaled): the cost should grow as the pixels do.
void BM_ScanPageAtDpi(benchmark::State& state) {
  const int dpi = static_cast<int>(state.range(0));
  const std::string& page = Page("dpi " + std::to_string(dpi), [dpi] {
    const double s = dpi / 300.0;
    const Skeleton human = testing::LoadBundled("human");
    std::mt19937 random(5);
    const Figure figure = Standing(human, &random, 2400 * s, {1240 * s, 1754 * s}, 21 * s);
    testing::PageStyle style;
    style.width_px = static_cast<int>(std::lround(2480 * s));
    style.height_px = static_cast<int>(std::lround(3508 * s));
    style.dot_radius_px *= s;
    style.line_width_px *= s;
    return testing::DrawPage({figure}, style, 9).encoded;
  });
  ScanAndCount(state, page, 1);
  state.counters["megapixels"] = 2480 * 3508 * (dpi / 300.0) * (dpi / 300.0) / 1e6;
}

// A sheet of six figures, two across and three down, on an A4 page at 300 dpi, each 900 px tall.
void BM_ScanSheetJpeg(benchmark::State& state) {
  const std::string& page = Page("sheet", [] {
    const Skeleton human = testing::LoadBundled("human");
    std::mt19937 random(7);
    std::vector<Figure> figures;
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 2; ++column) {
        figures.push_back(Standing(human, &random, 900, {620.0 + 1240 * column, 585.0 + 1169 * row}, 10));
      }
    }
    testing::PageStyle style;
    style.dot_radius_px = 9;
    style.line_width_px = 3;
    return testing::DrawPage(figures, style, 11).encoded;
  });
  ScanAndCount(state, page, 6);
}

BENCHMARK(BM_ScanPageJpeg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScanPageAtDpi)->Arg(150)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScanSheetJpeg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FindPage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Binarize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemovePrintedLines)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SplitInk)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JointsByDistanceTransform)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JointsByRepeatedErosion)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bones)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace keysketch

BENCHMARK_MAIN();
