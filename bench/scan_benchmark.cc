// The scan reader on an A4 page at 300 dpi (2480 × 3508, one generated pen drawing, JPEG): the whole parse, each
// stage, and the joints found by the distance-transform threshold against the paper's repeated erosion.
#include <benchmark/benchmark.h>

#include <iostream>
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
    benchmark::DoNotOptimize(scan::internal::FindBones(full, joints.centres_px, joints.threshold_px));
  }
}

BENCHMARK(BM_ScanPageJpeg)->Unit(benchmark::kMillisecond);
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
