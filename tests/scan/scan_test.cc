// The scan reader on small cases: a clean drawing, coloured ink over a sketch, a sheet of thumbnails, and each
// kind of bad input with its message.
#include "keysketch/scan/scan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <random>

#include "scan_accuracy_common.h"
#include "scan_pages.h"
#include "synthetic.h"
#include "temp_dir.h"

namespace keysketch::testing {
namespace {

using ::testing::HasSubstr;

scan::ScanOptions HumanOptions(const Skeleton& human) {
  scan::ScanOptions options;
  options.joint_count = human.joint_count();
  options.template_name = "human";
  return options;
}

// A standing figure facing the viewer, `height_px` tall, centred at `centre`.
Figure Standing(const Skeleton& human, double height_px, Eigen::Vector2d centre, std::uint32_t seed = 3) {
  std::mt19937 random(seed);
  for (;;) {
    Figure f = PlaceFigure(human, RandomStandingHuman(human, &random, 0.6), 0.2, height_px, centre);
    if (Drawable(f, 20)) return f;
  }
}

TEST(Scan, CleanDrawingGivesTheFigureExactly) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.effects = false;
  style.jpeg = false;
  const auto t0 = std::chrono::steady_clock::now();
  const DrawnPage page = DrawPage({Standing(human, 1500, {1240, 1754})}, style, 1);
  const auto t1 = std::chrono::steady_clock::now();
  auto found = scan::ScanImageBytes(page.encoded, "clean.png", HumanOptions(human));
  const auto t2 = std::chrono::steady_clock::now();
  std::cout << "draw " << std::chrono::duration<double, std::milli>(t1 - t0).count() << " ms, scan "
            << std::chrono::duration<double, std::milli>(t2 - t1).count() << " ms\n";
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Comparison c = Compare(human, (*found)[0], page.truth[0]);
  EXPECT_TRUE(c.topology);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 0.5);
}

}  // namespace
}  // namespace keysketch::testing
