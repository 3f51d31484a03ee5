// The scan reader on generated pen-on-paper pages: topology, labeling and joint error on 200 drawings of real
// motion-capture poses (random standing poses when the shared data is absent) from varied views.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <future>
#include <iostream>

#include "keysketch/scan/scan.h"
#include "mocap_fixture.h"
#include "scan_accuracy_common.h"
#include "scan_pages.h"
#include "synthetic.h"

namespace keysketch::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// How many of a test's `pages` to draw: all of them, or the share KEYSKETCH_SCAN_ACCURACY_PERCENT asks for. The
// sanitizer build (scripts/test-sanitizers.sh) reads a fifth: it looks for memory errors, which the same reader on
// the same kinds of page shows as well on 20 pages as on 100; the accuracy itself is held in the plain build.
int Pages(int pages) {
  const char* percent = std::getenv("KEYSKETCH_SCAN_ACCURACY_PERCENT");
  if (percent == nullptr) return pages;
  return std::clamp(pages * std::atoi(percent) / 100, 1, pages);
}

// Drawable figures of varied poses and views, `height_px` tall, centred at the origin.
std::vector<Figure> VariedFigures(const Skeleton& human, int count, double height_px, double dot_radius_px,
                                  std::uint32_t seed, std::string* source) {
  std::mt19937 random(seed);
  std::vector<std::vector<Eigen::Vector3d>> poses;
  std::string why;
  for (const MocapClipPoses& clip : LoadSharedMocap(human, 12, &why)) {
    for (const auto& frame : clip.frames) poses.push_back(frame);
  }
  *source = poses.empty() ? "random standing poses (" + why + ")" : std::to_string(poses.size()) + " mocap frames";
  std::vector<Figure> out;
  int tries = 0;
  while (static_cast<int>(out.size()) < count && tries < 100 * count) {
    ++tries;
    std::vector<Eigen::Vector3d> pose =
        poses.empty() ? RandomStandingHuman(human, &random, 0.9) : poses[random() % poses.size()];
    const double azimuth = std::uniform_real_distribution<double>(0, 2 * kPi)(random);
    Figure f = PlaceFigure(human, pose, azimuth, height_px, {0, 0});
    if (Drawable(f, dot_radius_px)) out.push_back(std::move(f));
  }
  return out;
}

struct Tally {
  int drawings = 0, topology = 0, labeling = 0, scanned = 0;
  double sum_error_px = 0;
  int joints = 0;
  std::vector<std::string> failures;
  void Add(const Tally& o) {
    drawings += o.drawings, topology += o.topology, labeling += o.labeling, scanned += o.scanned;
    sum_error_px += o.sum_error_px, joints += o.joints;
    failures.insert(failures.end(), o.failures.begin(), o.failures.end());
  }
};

// Two figures per page, one above the other.
Tally RunPages(const Skeleton& human, const std::vector<Figure>& figures, const PageStyle& base, int first_page,
               int pages, int stride) {
  Tally t;
  scan::ScanOptions options;
  options.joint_count = human.joint_count();
  options.template_name = "human";
  for (int p = first_page; p < pages; p += stride) {
    PageStyle style = base;
    style.ink = p % 3 == 0 ? PageInk::kPencil : PageInk::kBallpoint;
    style.jpeg = p % 4 != 1;
    // Lossless pages half PNG, half BMP: an A4 300 dpi PNG costs about half a second to encode and decode, which
    // is a codec's time, not the reader's (Scan.ReadsEachFormatAndItsSizeFromTheHeader reads every format).
    style.lossless = p % 8 == 1 ? ".png" : ".bmp";
    std::vector<Figure> on_page;
    for (int k = 0; k < 2; ++k) {
      Figure f = figures[2 * p + k];
      const Eigen::Vector2d centre(0.5 * style.width_px, (k == 0 ? 0.25 : 0.75) * style.height_px);
      for (auto& q : f.joints_px) q += centre;
      on_page.push_back(std::move(f));
    }
    const DrawnPage page = DrawPage(on_page, style, 1000 + p);
    auto found = scan::ScanImageBytes(page.encoded, "page " + std::to_string(p), options);
    t.drawings += 2;
    if (!found || found->size() != 2) {
      t.failures.push_back(found ? "page " + std::to_string(p) + ": " + std::to_string(found->size()) + " figures"
                                 : found.error());
      continue;
    }
    for (int k = 0; k < 2; ++k) {
      const Comparison c = Compare(human, (*found)[k], page.truth[k]);
      ++t.scanned;
      t.topology += c.topology;
      t.labeling += c.labeling;
      t.sum_error_px += c.sum_error_px;
      t.joints += c.joints;
      if (!c.labeling)
        t.failures.push_back("page " + std::to_string(p) + " figure " + std::to_string(k) + ": wrong " +
                             (c.topology ? "labeling" : "topology"));
    }
  }
  return t;
}

Tally RunParallel(const Skeleton& human, const std::vector<Figure>& figures, const PageStyle& style, int pages) {
  auto a = std::async(std::launch::async, [&] { return RunPages(human, figures, style, 0, pages, 2); });
  Tally t = RunPages(human, figures, style, 1, pages, 2);
  t.Add(a.get());
  return t;
}

void Report(const std::string& what, const Tally& t) {
  std::cout << what << ": " << t.drawings << " drawings, " << t.labeling << " right topology and labeling ("
            << 100.0 * t.labeling / t.drawings << "%), " << t.topology << " right topology; mean joint error "
            << t.sum_error_px / std::max(1, t.joints) << " px\n";
  for (const std::string& f : t.failures) std::cout << "  " << f << "\n";
}

TEST(ScanAccuracy, TwoHundredPenDrawingsAtA4_300dpi) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;  // A4, 300 dpi, all effects
  std::string source;
  const int pages = Pages(100);
  const std::vector<Figure> figures = VariedFigures(human, 2 * pages, 1300, 1.25 * style.dot_radius_px, 7, &source);
  ASSERT_EQ(figures.size(), 2u * pages);
  const Tally t = RunParallel(human, figures, style, pages);
  Report("A4 300 dpi, " + source, t);
  EXPECT_GE(t.labeling, 0.99 * t.drawings);  // 198 of 200
  EXPECT_LE(t.sum_error_px / t.joints, 1.5);
}

// Issue 15, item 2: the same kind of pages on ruled and squared notebook paper, the lines under the figures and
// into every edge, turned with the sheet.
TEST(ScanAccuracy, NotebookPaper) {
  const Skeleton human = LoadBundled("human");
  std::string source;
  const int pages = Pages(10);  // of each paper
  const std::vector<Figure> figures = VariedFigures(human, 4 * pages, 1300, 1.25 * 17, 13, &source);
  ASSERT_EQ(figures.size(), 4u * pages);
  Tally t;
  for (const PagePaper paper : {PagePaper::kRuled, PagePaper::kSquared}) {
    PageStyle style;
    style.paper = paper;
    const auto first = figures.begin() + (paper == PagePaper::kRuled ? 0 : 2 * pages);
    t.Add(RunParallel(human, std::vector<Figure>(first, first + 2 * pages), style, pages));
  }
  Report("A4 300 dpi on ruled and squared paper, " + source, t);
  EXPECT_GE(t.labeling, 0.95 * t.drawings);  // 38 of 40
  EXPECT_LE(t.sum_error_px / std::max(1, t.joints), 1.5);
}

TEST(ScanAccuracy, PhonePhotoSize) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.width_px = 3024;
  style.height_px = 4032;
  style.dot_radius_px = 20;
  style.line_width_px = 6;
  std::string source;
  const int pages = Pages(20);
  const std::vector<Figure> figures = VariedFigures(human, 2 * pages, 1500, 1.25 * style.dot_radius_px, 11, &source);
  ASSERT_EQ(figures.size(), 2u * pages);
  const Tally t = RunParallel(human, figures, style, pages);
  Report("phone 3024x4032, " + source, t);
  EXPECT_GE(t.labeling, 0.975 * t.drawings);  // 39 of 40
}

}  // namespace
}  // namespace keysketch::testing
