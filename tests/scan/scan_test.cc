// The scan reader on small cases: a clean drawing, coloured ink over a sketch, a sheet of thumbnails, and each
// kind of bad input with its message.
#include "keysketch/scan/scan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <zlib.h>
#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "scan_accuracy_common.h"
#include "scan_internal.h"
#include "scan_pages.h"
#include "synthetic.h"
#include "temp_dir.h"

namespace keysketch::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

scan::ScanOptions HumanOptions(const Skeleton& human) {
  scan::ScanOptions options;
  options.joint_count = human.joint_count();
  options.template_name = "human";
  return options;
}

// A standing figure facing the viewer, `height_px` tall, centred at `centre`.
Figure Standing(const Skeleton& human, double height_px, Eigen::Vector2d centre, std::uint32_t seed = 3) {
  std::mt19937 random(seed);
  return DrawableStanding(human, height_px, centre, &random);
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

// Six thumbnails, two rows of three, as in the paper's figure 6: one figure each, in reading order.
TEST(Scan, SheetOfThumbnailsInReadingOrder) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.dot_radius_px = 8;
  style.line_width_px = 3;
  std::vector<Figure> figures;
  std::mt19937 random(21);
  while (figures.size() < 6) {
    const int k = static_cast<int>(figures.size());
    // The second row sits a little higher on the right, as a hand-drawn row does.
    const Eigen::Vector2d centre(450 + 790 * (k % 3), 800 + 1500 * (k / 3) - 40 * (k % 3));
    Figure f = PlaceFigure(human, RandomStandingHuman(human, &random, 0.8), 0.3 * (k % 3) - 0.3, 620, centre);
    if (Drawable(f, 10)) figures.push_back(std::move(f));
  }
  const DrawnPage page = DrawPage(figures, style, 4);
  auto found = scan::ScanImageBytes(page.encoded, "sheet.jpg", HumanOptions(human));
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const Comparison c = Compare(human, (*found)[k], page.truth[k]);
    EXPECT_TRUE(c.labeling) << "figure " << k;
    EXPECT_LT(c.sum_error_px / c.joints, 1.5) << "figure " << k;
  }
}

// Red ink over a pencil sketch: with --ink red only the red figure is read; with another hue, nothing.
TEST(Scan, ColouredInkOverASketch) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.ink = PageInk::kRed;
  style.sketch_underneath = true;
  const DrawnPage page = DrawPage({Standing(human, 1500, {1240, 1754}, 8)}, style, 5);
  scan::ScanOptions options = HumanOptions(human);
  options.ink_hue_deg = *scan::ParseInkHue("red");
  auto found = scan::ScanImageBytes(page.encoded, "red.jpg", options);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Comparison c = Compare(human, (*found)[0], page.truth[0]);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 1.5);
  options.ink_hue_deg = *scan::ParseInkHue("green");  // no green on the page
  EXPECT_THAT(scan::ScanImageBytes(page.encoded, "red.jpg", options).error(), HasSubstr("the page is empty"));
}

// A figure of `skeleton` in its rest pose, seen at a slight angle, `height_px` tall, centred at `centre`.
Figure AtRest(const Skeleton& skeleton, double height_px, Eigen::Vector2d centre) {
  std::vector<Eigen::Vector3d> at(static_cast<size_t>(skeleton.joint_count()), Eigen::Vector3d::Zero());
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    at[bone.child_joint] = at[bone.parent_joint] + bone.rest_length * skeleton.rest_pose.direction[b];
  }
  return PlaceFigure(skeleton, at, 0.3, height_px, centre);
}

// `--template auto` reads one page for several templates: a Page opened once reads for each as a page read afresh
// does (its figures, warnings and refused figures), and reads afresh when the page options change.
TEST(Scan, APageOpenedOnceReadsForEachTemplateAsAFreshReading) {
  const Skeleton human = LoadBundled("human"), stick = LoadBundled("stick");
  const Figure drawn_human = Standing(human, 1300, {650, 1754}), drawn_stick = AtRest(stick, 1300, {1850, 1754});
  ASSERT_TRUE(Drawable(drawn_stick, 20));
  const DrawnPage page = DrawPage({drawn_human, drawn_stick}, PageStyle{}, 6);
  scan::Page opened = scan::Page::FromBytes(page.encoded, "two.jpg");
  struct Reading {
    Result<std::vector<Figure>> figures = Error{"not read"};
    std::vector<std::string> warnings;
    scan::ScanPageInfo info;
  };
  const auto read = [&](const Skeleton& skeleton, bool afresh, std::optional<double> hue = std::nullopt) {
    Reading r;
    scan::ScanOptions options;
    options.joint_count = skeleton.joint_count();
    options.template_name = skeleton.name;
    options.label_with = &skeleton;
    options.ink_hue_deg = hue;
    options.warnings = &r.warnings;
    options.page_info = &r.info;
    r.figures = afresh ? scan::ScanImageBytes(page.encoded, "two.jpg", options) : opened.Read(options);
    return r;
  };
  const auto expect_same = [](const Reading& a, const Reading& b) {
    ASSERT_EQ(a.figures.ok(), b.figures.ok());
    if (!a.figures) {
      EXPECT_EQ(a.figures.error(), b.figures.error());
    } else {
      ASSERT_EQ(a.figures->size(), b.figures->size());
      for (size_t k = 0; k < a.figures->size(); ++k) {
        EXPECT_EQ((*a.figures)[k].joints_px, (*b.figures)[k].joints_px);
        EXPECT_EQ((*a.figures)[k].bones, (*b.figures)[k].bones);
      }
    }
    EXPECT_EQ(a.warnings, b.warnings);
    EXPECT_EQ(a.info.refused.size(), b.info.refused.size());
    EXPECT_EQ(a.info.width_px, b.info.width_px);
  };
  // Each template reads its own figure and refuses the other's, with its box.
  for (const Skeleton* skeleton : {&human, &stick, &human}) {
    const Reading kept = read(*skeleton, false), fresh = read(*skeleton, true);
    expect_same(kept, fresh);
    ASSERT_TRUE(kept.figures) << kept.figures.error();
    ASSERT_EQ(kept.figures->size(), 1u);
    const bool is_human = skeleton == &human;
    const Comparison c = Compare(*skeleton, (*kept.figures)[0], page.truth[is_human ? 0 : 1]);
    EXPECT_TRUE(c.labeling) << skeleton->name;
    EXPECT_LT(c.sum_error_px / c.joints, 1.5) << skeleton->name;
    ASSERT_EQ(kept.info.refused.size(), 1u);
    EXPECT_EQ(kept.info.refused[0].position, is_human ? 1 : 0);
  }
  // Other page options are another preparation: no red ink on the page, then the dark ink again.
  const Reading red = read(human, false, 0.0);
  ASSERT_FALSE(red.figures);
  EXPECT_THAT(red.figures.error(), HasSubstr("the page is empty"));
  expect_same(read(human, false), read(human, true));
}

TEST(Scan, RoundHalfAwayIsStdLround) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> wide(-1e6, 1e6), unit(-3, 3);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.5,
                                -0.5,
                                1.5,
                                -1.5,
                                2.5,
                                -2.5,
                                0.49999999999999994,
                                -0.49999999999999994,
                                std::nextafter(0.5, 1.0),
                                std::nextafter(-0.5, -1.0),
                                1e9 + 0.5,
                                -1e9 - 0.5};
  for (int i = 0; i < 100000; ++i) values.push_back(i % 2 ? wide(random) : unit(random));
  for (int i = -2000; i <= 2000; ++i) values.push_back(i * 0.25);  // every quarter: halves and near them
  for (const double x : values) EXPECT_EQ(scan::internal::RoundHalfAway(x), std::lround(x)) << x;
}

// The threshold read from the histogram must be the one OpenCV's Otsu gives on the image itself.
TEST(Scan, OtsuLevelFromTheHistogramIsOpenCvs) {
  std::mt19937 random(7);
  const auto check = [](const cv::Mat& image, const std::string& what) {
    std::array<std::int64_t, 256> histogram{};
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) ++histogram[image.at<unsigned char>(y, x)];
    cv::Mat unused;
    EXPECT_EQ(scan::internal::OtsuLevel(histogram),
              cv::threshold(image, unused, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU))
        << what;
  };
  for (int trial = 0; trial < 40; ++trial) {
    // Paper and ink of random levels, spreads and shares, as flattened pages give.
    cv::Mat image(97 + trial, 131, CV_8U);
    std::normal_distribution<double> paper(std::uniform_real_distribution<double>(0, 60)(random),
                                           std::uniform_real_distribution<double>(1, 20)(random));
    std::normal_distribution<double> ink(std::uniform_real_distribution<double>(80, 255)(random),
                                         std::uniform_real_distribution<double>(1, 40)(random));
    const double share = std::uniform_real_distribution<double>(0.001, 0.5)(random);
    std::uniform_real_distribution<double> unit;
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x)
        image.at<unsigned char>(y, x) =
            cv::saturate_cast<unsigned char>(unit(random) < share ? ink(random) : paper(random));
    check(image, "trial " + std::to_string(trial));
  }
  check(cv::Mat(20, 20, CV_8U, cv::Scalar(37)), "one level");
  cv::Mat two(20, 20, CV_8U, cv::Scalar(0));
  two(cv::Rect(0, 0, 3, 1)).setTo(200);
  check(two, "two levels, three pixels of one");
  EXPECT_EQ(scan::internal::OtsuLevel({}), 0);
}

TEST(Scan, ParsesInkHues) {
  EXPECT_EQ(*scan::ParseInkHue("red"), 0);
  EXPECT_EQ(*scan::ParseInkHue("Blue"), 225);
  EXPECT_EQ(*scan::ParseInkHue("140"), 140);
  EXPECT_THAT(scan::ParseInkHue("mauve").error(), HasSubstr("--ink 'mauve'"));
  EXPECT_FALSE(scan::ParseInkHue("400"));
}

// What every failure of the reader is: one line, naming the page, without OpenCV's own text (its source file and
// assertion, two lines).
void ExpectCleanError(const Result<std::vector<Figure>>& found, const std::string& name) {
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), ::testing::StartsWith(name + ": "));
  EXPECT_EQ(found.error().find('\n'), std::string::npos) << found.error();
  EXPECT_THAT(found.error(), Not(HasSubstr("OpenCV(")));
  EXPECT_THAT(found.error(), Not(HasSubstr("Assertion failed")));
}

// A line 5200 px long and 12 px wide with 14 filled dots along it, on a 6000 × 800 page (a valid PNG of a few KB).
cv::Mat WideInkPage(int width = 6000, int height = 800) {
  cv::Mat page(height, width, CV_8U, cv::Scalar(255));
  cv::line(page, {400, height / 2}, {5600, height / 2}, cv::Scalar(0), 12);
  for (int k = 0; k < 14; ++k) cv::circle(page, {400 + 400 * k, height / 2}, 14, cv::Scalar(0), cv::FILLED);
  return page;
}

// Past column 4096 OpenCV 4.6's precise distance transform gives paper a distance of 1 or √2
// (opencv/opencv#22732), which the joint search once took for ink: it read and wrote outside the image (a heap
// overflow under ASan, an abort or a crash without). Read against `human` it is a clean error; read with 14 joints
// it is a figure, each dot where it was drawn.
TEST(Scan, InkWiderThan4096PixelsIsReadAsDrawn) {
  testing::TempDir dir;
  const std::string path = dir / "wide.png";
  ASSERT_TRUE(cv::imwrite(path, WideInkPage()));
  ASSERT_LT(std::filesystem::file_size(path), 20'000u);
  const Skeleton human = LoadBundled("human");
  const auto as_human = scan::ScanImageFile(path, HumanOptions(human));
  ExpectCleanError(as_human, path);
  EXPECT_THAT(as_human.error(), HasSubstr("found 14 joint regions, template `human` has 15"));

  scan::ScanOptions chain;
  chain.joint_count = 14;
  const auto found = scan::ScanImageFile(path, chain);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Figure& f = (*found)[0];
  ASSERT_EQ(f.joints_px.size(), 14u);
  EXPECT_EQ(f.bones.size(), 13u);
  std::vector<double> xs;
  for (const auto& p : f.joints_px) {
    xs.push_back(p.x());
    EXPECT_NEAR(p.y(), 400, 0.5);
  }
  std::sort(xs.begin(), xs.end());
  for (int k = 0; k < 14; ++k) EXPECT_NEAR(xs[k], 400 + 400 * k, 1.0) << "dot " << k;
}

// The same page as a JPEG whose frame header says 7745 × 7745 (just under the default limit): once a crash at the
// same place; now the page is read.
TEST(Scan, LargeJpegWithWideInk) {
  cv::Mat page(7745, 7745, CV_8U, cv::Scalar(255));
  WideInkPage(7745, 800).copyTo(page(cv::Rect(0, 3500, 7745, 800)));
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", page, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90}));
  const std::string bytes(jpeg.begin(), jpeg.end());
  scan::ScanOptions chain;
  chain.joint_count = 14;
  const auto found = scan::ScanImageBytes(bytes, "large.jpg", chain);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  EXPECT_EQ((*found)[0].joints_px.size(), 14u);
  EXPECT_EQ((*found)[0].bones.size(), 13u);
}

// TIFF, little-endian, from directories of (tag, value) LONG entries, each directory followed by the next's offset.
std::string Tiff(const std::vector<std::vector<std::pair<int, std::uint32_t>>>& pages) {
  auto le = [](std::uint32_t v, int n) {
    std::string s;
    for (int k = 0; k < n; ++k) s += static_cast<char>((v >> (8 * k)) & 255);
    return s;
  };
  std::string t = "II*" + std::string(1, '\0') + le(8, 4);
  for (size_t p = 0; p < pages.size(); ++p) {
    t += le(static_cast<std::uint32_t>(pages[p].size()), 2);
    for (const auto& [tag, value] : pages[p]) t += le(tag, 2) + le(4, 2) + le(1, 4) + le(value, 4);
    t += le(p + 1 < pages.size() ? static_cast<std::uint32_t>(t.size() + 4) : 0, 4);
  }
  return t;
}

// A TIFF of several pages is read from its first, and says so: a warning when it reads, and the error's note when
// the first page is not a figure (the pages after it are not tried).
TEST(Scan, OnlyATiffsFirstPageIsReadAndThatIsSaid) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.effects = false;
  style.jpeg = false;
  const std::string page_png = DrawPage({Standing(human, 1500, {1240, 1754})}, style, 1).encoded;
  const cv::Mat drawn = cv::imdecode(std::vector<unsigned char>(page_png.begin(), page_png.end()), cv::IMREAD_COLOR);
  const cv::Mat blank(1000, 800, CV_8UC3, cv::Scalar(255, 255, 255));
  testing::TempDir dir;
  const auto tiff = [&](const std::vector<cv::Mat>& pages) {
    const std::string path = dir / "pages.tif";
    EXPECT_TRUE(cv::imwritemulti(path, pages));
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::vector<std::string> warnings;
  scan::ScanOptions options = HumanOptions(human);
  options.warnings = &warnings;
  const auto read = scan::ScanImageBytes(tiff({drawn, blank}), "two.tif", options);
  ASSERT_TRUE(read) << read.error();
  EXPECT_EQ(read->size(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "two.tif: the TIFF file holds 2 pages; only the first is read (save each page as an image "
            "of its own)");
  const auto blank_first = scan::ScanImageBytes(tiff({blank, drawn}), "two.tif", HumanOptions(human));
  ExpectCleanError(blank_first, "two.tif");
  EXPECT_THAT(blank_first.error(),
              HasSubstr("the page is empty (the TIFF file holds 2 pages; only the first is read)"));
  warnings.clear();
  ASSERT_TRUE(scan::ScanImageBytes(tiff({drawn}), "one.tif", options));
  EXPECT_TRUE(warnings.empty());
}

// A TIFF's pages are its sized directories that are neither a reduced copy (a scanner's thumbnail) nor a mask.
TEST(Scan, ATiffsThumbnailIsNoPage) {
  using scan::internal::ReadImageHeader;
  EXPECT_EQ(ReadImageHeader(Tiff({{{256, 100}, {257, 100}}})).pages, 1);
  EXPECT_EQ(ReadImageHeader(Tiff({{{256, 100}, {257, 100}}, {{256, 100}, {257, 100}}})).pages, 2);
  EXPECT_EQ(ReadImageHeader(Tiff({{{256, 100}, {257, 100}}, {{256, 30}, {257, 30}, {254, 1}}})).pages, 1);
  EXPECT_EQ(ReadImageHeader(Tiff({{{256, 100}, {257, 100}}, {{256, 100}, {257, 100}, {254, 4}}})).pages, 1);
  EXPECT_EQ(ReadImageHeader(Tiff({{{256, 100}, {257, 100}}, {{254, 0}}})).pages, 1);
}

// A decompression bomb: the directory lists ImageWidth and ImageLength twice, 30000 then 100. libtiff decodes with
// the first while a check of the last passed it (issue 13: 11 s and 2.7 GB for a 270 KB file before it was
// refused). Refused from the header, as is a small first page hiding a huge later one, and directories in a loop.
TEST(Scan, TiffSizeListedTwiceOrOnALaterPageIsRefused) {
  const Skeleton human = LoadBundled("human");
  const scan::ScanOptions options = HumanOptions(human);
  const std::string bomb = Tiff({{{256, 30000}, {257, 30000}, {256, 100}, {257, 100}, {259, 1}, {262, 1}}});
  const auto start = std::chrono::steady_clock::now();
  const auto twice = scan::ScanImageBytes(bomb, "bomb.tif", options);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
  ExpectCleanError(twice, "bomb.tif");
  EXPECT_EQ(twice.error(), "bomb.tif: the TIFF directory of page 1 lists tag 256 (ImageWidth) twice");
  const std::string any_tag = Tiff({{{256, 100}, {257, 100}, {262, 1}, {262, 1}}});
  EXPECT_THAT(scan::ScanImageBytes(any_tag, "tag.tif", options).error(), HasSubstr("lists tag 262 twice"));

  const std::string hidden = Tiff({{{256, 100}, {257, 100}}, {{256, 30000}, {257, 30000}}});
  const auto second = scan::ScanImageBytes(hidden, "pages.tif", options);
  ExpectCleanError(second, "pages.tif");
  EXPECT_THAT(second.error(), HasSubstr("pages.tif: the image is 30000 × 30000 = 900000000 pixels, over the limit"));
  const std::string third =
      Tiff({{{256, 100}, {257, 100}}, {{256, 200}, {257, 200}}, {{256, 100}, {257, 120}, {256, 9}}});
  EXPECT_THAT(scan::ScanImageBytes(third, "3.tif", options).error(),
              HasSubstr("3.tif: the TIFF directory of page 3 lists tag 256 (ImageWidth) twice"));

  std::string loop = Tiff({{{256, 100}, {257, 100}}});
  loop.replace(loop.size() - 4, 4, std::string("\x08\0\0\0", 4));  // the next directory is the first again
  EXPECT_THAT(scan::ScanImageBytes(loop, "loop.tif", options).error(),
              HasSubstr("loop.tif: the TIFF file's directories form a loop (page 2)"));
}

// Our transform past 4096 columns against OpenCV's on the transposed mask (OpenCV errs on columns, not rows): the
// same to float rounding, paper exactly 0. Up to 4096 columns it is OpenCV's own.
TEST(Scan, DistanceToPaperIsExactOnWideMasks) {
  cv::Mat ink(300, 6000, CV_8U, cv::Scalar(0));
  cv::RNG random(7);
  for (int k = 0; k < 400; ++k) {
    cv::circle(ink, {random.uniform(0, 6000), random.uniform(0, 300)}, random.uniform(2, 40), 255, cv::FILLED);
  }
  cv::line(ink, {0, 150}, {5999, 150}, 255, 9);
  cv::copyMakeBorder(ink, ink, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  const cv::Mat ours = scan::internal::DistanceToPaper(ink);
  cv::Mat reference;
  cv::distanceTransform(ink.t(), reference, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  reference = reference.t();
  EXPECT_LT(cv::norm(ours, reference, cv::NORM_INF), 1e-3);
  cv::Mat paper_distance;
  ours.copyTo(paper_distance, ink == 0);
  EXPECT_EQ(cv::countNonZero(paper_distance), 0);  // paper is paper
  cv::Mat narrow = ink(cv::Rect(0, 0, 4096, ink.rows)).clone(), opencv;
  cv::distanceTransform(narrow, opencv, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  EXPECT_EQ(cv::norm(scan::internal::DistanceToPaper(narrow), opencv, cv::NORM_INF), 0);
}

// FindJointsByDistance against a brute-force reference: every level's regions labelled afresh, each counted when
// its deepest pixel stands `prominence` line half-widths above where it runs into deeper ink (the region holding it
// a little lower down holds nothing deeper), the runs of counts formed and chosen by the rule in scan_internal.h.
TEST(Scan, JointRegionsAreTheBruteForceReadingOfEveryLevel) {
  struct RunOf {
    int count;
    double low, high;
  };
  cv::RNG random(11);
  int compared = 0, filtered = 0;
  for (int trial = 0; trial < 12; ++trial) {
    cv::Mat ink(90, 110, CV_8U, cv::Scalar(0));
    for (int k = 0; k < 7; ++k) {
      const cv::Point a(random.uniform(5, 105), random.uniform(5, 85)),
          b(random.uniform(5, 105), random.uniform(5, 85));
      cv::line(ink, a, b, 255, random.uniform(3, 6));
      cv::circle(ink, a, random.uniform(3, 9), 255, cv::FILLED);
    }
    cv::Mat padded;
    cv::copyMakeBorder(ink, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    const cv::Mat dist = scan::internal::DistanceToPaper(padded);
    std::vector<float> levels;
    for (int i = 0; i < static_cast<int>(padded.total()); ++i) {
      if (padded.data[i]) levels.push_back(dist.ptr<float>(0)[i]);
    }
    std::sort(levels.begin(), levels.end(), std::greater<>());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    for (const double prominence : {0.0, 0.5, 1.0}) {
      const double width = scan::internal::FindJointsByDistance(ink, 2).stroke_width_px;
      const double prominence_px = prominence * width / 2;
      // Regions of {dist > t} whose deepest pixel (the first of equals) stands out.
      auto count_at = [&](double t) {
        cv::Mat labels;
        const int n = cv::connectedComponents((dist > t) & padded, labels, 8, CV_32S);
        int counted = 0;
        for (int region = 1; region < n; ++region) {
          int peak = -1;
          for (int i = 0; i < static_cast<int>(padded.total()); ++i) {
            if (labels.ptr<int>(0)[i] == region && (peak < 0 || dist.ptr<float>(0)[i] > dist.ptr<float>(0)[peak]))
              peak = i;
          }
          const float top = dist.ptr<float>(0)[peak];
          bool stands = true;
          if (prominence_px > 0) {
            cv::Mat lower;
            cv::connectedComponents((dist > top - prominence_px) & padded, lower, 8, CV_32S);
            for (int i = 0; i < static_cast<int>(padded.total()) && stands; ++i) {
              const float d = dist.ptr<float>(0)[i];
              stands = !(lower.ptr<int>(0)[i] == lower.ptr<int>(0)[peak] && (d > top || (d == top && i < peak)));
            }
          }
          counted += stands;
        }
        return counted;
      };
      std::vector<RunOf> runs;
      for (size_t k = 0; k < levels.size(); ++k) {
        const double high = levels[k], low = k + 1 < levels.size() ? levels[k + 1] : 0.0;
        const int count = count_at(low);
        if (!runs.empty() && runs.back().count == count) {
          runs.back().low = low;
        } else {
          runs.push_back({count, low, high});
        }
      }
      for (int joints = 2; joints <= 9; ++joints) {
        const RunOf* best = nullptr;
        const RunOf* longest = nullptr;
        for (const RunOf& run : runs) {
          if (run.count == joints && (!best || run.high - run.low > best->high - best->low)) best = &run;
          if (run.count >= 2 && (!longest || run.high - run.low > longest->high - longest->low)) longest = &run;
        }
        const RunOf* chosen = best && 4 * (best->high - best->low) >= longest->high - longest->low ? best : longest;
        const scan::internal::JointRegions found = scan::internal::FindJointsByDistance(ink, joints, prominence);
        if (!chosen) {
          EXPECT_TRUE(found.centres_px.empty());
          continue;
        }
        ++compared;
        const double threshold = 0.5 * (chosen->low + chosen->high);
        EXPECT_DOUBLE_EQ(found.threshold_px, threshold)
            << "trial " << trial << ", " << joints << " joints, prominence " << prominence;
        EXPECT_EQ(found.count, chosen->count)
            << "trial " << trial << ", " << joints << " joints, prominence " << prominence;
        EXPECT_EQ(found.count, static_cast<int>(found.centres_px.size()));
        EXPECT_EQ(found.ok, found.count == joints);
        if (prominence > 0) {
          cv::Mat labels;
          filtered += cv::connectedComponents((dist > threshold) & padded, labels, 8, CV_32S) - 1 > found.count;
        }
      }
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(filtered, 20);  // regions left out for standing too little above their saddles
}

// A page a pixel high or wide once reached cv::resize with an empty size, and OpenCV's assertion (its source
// path, two lines) was the message. Now it is refused with the smallest side a page may have; at that side the
// page is read.
TEST(Scan, ThinPagesAreRefusedInOneLine) {
  const Skeleton human = LoadBundled("human");
  auto png = [](int width, int height) {
    std::vector<unsigned char> bytes;
    cv::imencode(".png", cv::Mat(height, width, CV_8U, cv::Scalar(255)), bytes);
    return std::string(bytes.begin(), bytes.end());
  };
  const auto tall = scan::ScanImageBytes(png(1, 30000), "PAGE.png", HumanOptions(human));
  ExpectCleanError(tall, "PAGE.png");
  EXPECT_EQ(tall.error(), "PAGE.png: the image is 1 × 30000 pixels; a page must be at least " +
                              std::to_string(scan::kMinPageSide) + " pixels on each side");
  const auto wide = scan::ScanImageBytes(png(30000, 1), "wide.png", HumanOptions(human));
  ExpectCleanError(wide, "wide.png");
  EXPECT_THAT(wide.error(), HasSubstr("the image is 30000 × 1 pixels"));
  const auto at_least = scan::ScanImageBytes(png(scan::kMinPageSide, 30000), "strip.png", HumanOptions(human));
  ExpectCleanError(at_least, "strip.png");
  EXPECT_EQ(at_least.error(), "strip.png: no ink found: the page is empty");
  cv::Mat strip(30000, scan::kMinPageSide, CV_8U, cv::Scalar(255));
  strip(cv::Rect(0, 100, scan::kMinPageSide, 5000)).setTo(0);  // ink down the strip, any answer but a clean line
  std::vector<unsigned char> inked;
  cv::imencode(".png", strip, inked);
  const auto read = scan::ScanImageBytes(std::string(inked.begin(), inked.end()), "inked.png", HumanOptions(human));
  if (!read) ExpectCleanError(read, "inked.png");
}

// A figure with a joint missing: the count found and the template's, and the debug picture still written.
TEST(Scan, WrongJointCountSaysHowManyWereFound) {
  const Skeleton human = LoadBundled("human");
  Figure f = Standing(human, 1500, {1240, 1754});
  // Drop the left wrist (template joint 5) and its bone.
  f.joints_px.erase(f.joints_px.begin() + 5);
  std::vector<std::pair<int, int>> bones;
  for (auto [a, b] : f.bones) {
    if (a == 5 || b == 5) continue;
    bones.emplace_back(a > 5 ? a - 1 : a, b > 5 ? b - 1 : b);
  }
  f.bones = bones;
  const DrawnPage page = DrawPage({f}, PageStyle{}, 6);
  TempDir dir;
  scan::ScanOptions options = HumanOptions(human);
  options.debug_path = dir / "found.png";
  options.label_with = &human;
  auto found = scan::ScanImageBytes(page.encoded, "walk/03.jpg", options);
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("walk/03.jpg: "));
  EXPECT_THAT(found.error(), HasSubstr("found 14 joint regions, template `human` has 15"));
  EXPECT_TRUE(std::filesystem::exists(options.debug_path));
}

TEST(Scan, FigureInTwoPieces) {
  const Skeleton human = LoadBundled("human");
  Figure f = Standing(human, 1500, {1240, 1754});
  f.bones.erase(f.bones.begin() + 4);  // the left forearm is not drawn: the wrist's dot floats apart
  auto found = scan::ScanImageBytes(DrawPage({f}, PageStyle{}, 7).encoded, "broken.jpg", HumanOptions(human));
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("in 2 pieces of ink"));
}

// `page` (PNG) with paper painted over the middle of bones `bones` of `truth` by a disc `gap_px` across: strokes
// that fade or skip there.
cv::Mat Decoded(const std::string& encoded) {
  return cv::imdecode(std::vector<unsigned char>(encoded.begin(), encoded.end()), cv::IMREAD_COLOR);
}

std::string AsPng(const cv::Mat& image) {
  std::vector<unsigned char> png;
  cv::imencode(".png", image, png);
  return std::string(png.begin(), png.end());
}

// A JPEG whose data is damaged in the middle decodes with grey there: the reader says so, read or not, and an
// undamaged one says nothing.
TEST(Scan, AJpegDamagedInTheMiddleSaysSo) {
  const Skeleton human = LoadBundled("human");
  const DrawnPage page = DrawPage({Standing(human, 1500, {1240, 1754})}, PageStyle{}, 1);  // a JPEG
  std::vector<std::string> warnings;
  scan::ScanOptions options = HumanOptions(human);
  options.warnings = &warnings;
  ASSERT_TRUE(scan::ScanImageBytes(page.encoded, "whole.jpg", options));
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  std::string damaged = page.encoded;
  std::fill(damaged.begin() + static_cast<std::ptrdiff_t>(damaged.size() / 2),
            damaged.begin() + static_cast<std::ptrdiff_t>(damaged.size() / 2 + 2000), '\0');
  const auto read = scan::ScanImageBytes(damaged, "damaged.jpg", options);
  const std::string said = read ? (warnings.empty() ? std::string() : warnings[0]) : read.error();
  EXPECT_THAT(said, HasSubstr("damaged.jpg: "));
  EXPECT_THAT(said, HasSubstr("the image's data is damaged in places (Corrupt JPEG data"));
}

// A page with no ink on it is empty; an image dark all over holds no paper to find ink on, and says so.
TEST(Scan, AnImageDarkAllOverIsNoEmptyPage) {
  const Skeleton human = LoadBundled("human");
  const auto read = [&](int grey) {
    return scan::ScanImageBytes(AsPng(cv::Mat(600, 400, CV_8UC3, cv::Scalar(grey, grey, grey))), "page.png",
                                HumanOptions(human));
  };
  const auto white = read(255), black = read(10);
  ExpectCleanError(white, "page.png");
  EXPECT_THAT(white.error(), HasSubstr("no ink found: the page is empty"));
  ExpectCleanError(black, "page.png");
  EXPECT_THAT(black.error(), HasSubstr("no paper found: the image is dark all over (brightness 10 of 255)"));
}

std::string WithGaps(const std::string& page, const Figure& truth, const std::vector<int>& bones, double gap_px) {
  cv::Mat image = Decoded(page);
  for (int b : bones) {
    const auto [i, j] = truth.bones[b];
    const Eigen::Vector2d mid = 0.5 * (truth.joints_px[i] + truth.joints_px[j]);
    cv::circle(image, cv::Point(static_cast<int>(mid.x()), static_cast<int>(mid.y())), static_cast<int>(gap_px / 2),
               cv::Scalar(250, 250, 250), cv::FILLED);
  }
  return AsPng(image);
}

// `page` with the middle of bones `bones` of `truth`, `gap_px` long, redrawn as a soft pencil lifting: a third as
// dark as the ink, with a grain of dark specks every 7 px, each far too small to count as a piece.
std::string WithLightenedStrokes(const std::string& page, const Figure& truth, const std::vector<int>& bones,
                                 double gap_px) {
  cv::Mat image = Decoded(WithGaps(page, truth, bones, gap_px));
  for (int b : bones) {
    const auto [i, j] = truth.bones[b];
    const Eigen::Vector2d mid = 0.5 * (truth.joints_px[i] + truth.joints_px[j]);
    const Eigen::Vector2d along = (truth.joints_px[j] - truth.joints_px[i]).normalized();
    const Eigen::Vector2d a = mid - 0.5 * gap_px * along, z = mid + 0.5 * gap_px * along;
    cv::line(image, cv::Point2d(a.x(), a.y()), cv::Point2d(z.x(), z.y()), cv::Scalar(175, 175, 175), 5);
    for (double t = 0; t <= gap_px; t += 7) {
      const Eigen::Vector2d p = a + t * along;
      cv::rectangle(image, cv::Rect(static_cast<int>(p.x()), static_cast<int>(p.y()), 2, 2), cv::Scalar(40, 40, 40),
                    cv::FILLED);
    }
  }
  return AsPng(image);
}

// Issue 15, item 1: gaps where a stroke fades (here 1.5% of the figure's height, in three bones) are bridged and
// the figure reads as drawn; a gap of 6% of paper is a figure in pieces, not a faded stroke, and is refused.
// One standing figure 1500 px tall on a clean A4 page at 300 dpi, PNG: for the tests that break its strokes.
DrawnPage CleanStandingPage(const Skeleton& human) {
  PageStyle style;
  style.effects = false;
  style.jpeg = false;
  return DrawPage({Standing(human, 1500, {1240, 1754})}, style, 3);
}

TEST(Scan, ShortGapsInStrokesAreBridgedLongOnesAreNot) {
  const Skeleton human = LoadBundled("human");
  const DrawnPage page = CleanStandingPage(human);
  const std::vector<int> bones = {0, 9, 12};  // the spine, a thigh, a shin: long bones, where strokes fade
  scan::ScanOptions options = HumanOptions(human);
  auto bridged = scan::ScanImageBytes(WithGaps(page.encoded, page.truth[0], bones, 22), "faded.png", options);
  ASSERT_TRUE(bridged) << bridged.error();
  ASSERT_EQ(bridged->size(), 1u);
  const Comparison c = Compare(human, (*bridged)[0], page.truth[0]);
  EXPECT_TRUE(c.topology);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 1.0);
  auto apart = scan::ScanImageBytes(WithGaps(page.encoded, page.truth[0], bones, 90), "apart.png", options);
  ASSERT_FALSE(apart);
  EXPECT_THAT(apart.error(), HasSubstr("pieces of ink"));
  // The same 6% drawn over in faint, grainy graphite is a stroke that lightened: closed along the faint ink.
  auto lightened =
      scan::ScanImageBytes(WithLightenedStrokes(page.encoded, page.truth[0], bones, 90), "lifted.png", options);
  ASSERT_TRUE(lightened) << lightened.error();
  const Comparison l = Compare(human, (*lightened)[0], page.truth[0]);
  EXPECT_TRUE(l.topology);
  EXPECT_TRUE(l.labeling);
  EXPECT_LT(l.sum_error_px / l.joints, 1.0);
}

// A stroke that lightened and then lifted: a gap of 50 px on a shin (45 bridged), faint ink along 26 px of it
// from the stroke's ends and 24 px of paper between. Too little faint ink for a faded bridge (nine tenths) and too
// long a gap for a plain one, the figure stays in two pieces; yet its bone runs from dot to dot through the faint
// ink, leaving less paper than a plain bridge closes, so it reads. The same faint ink 8 px beside the line is no stroke's: refused as in
// pieces. Drawn as the reader's ink mask (full and faint ink), so that which ink is faint is exact.
TEST(Scan, AFigureInPiecesReadsWhenItsBonesJoinThemThroughFaintInkOnTheLine) {
  const Skeleton human = LoadBundled("human");
  const Figure truth = Standing(human, 1500, {1240, 1754});
  const int shin = 12;
  const auto [knee, ankle] = truth.bones[shin];
  const Eigen::Vector2d along = (truth.joints_px[ankle] - truth.joints_px[knee]).normalized();
  const Eigen::Vector2d mid = 0.5 * (truth.joints_px[knee] + truth.joints_px[ankle]);
  auto at = [](const Eigen::Vector2d& p) { return cv::Point2d(p.x(), p.y()); };
  const auto read_with_faint_ink = [&](double beside_px) {
    cv::Mat ink(3508, 2480, CV_8U, cv::Scalar(0));
    for (const auto& [i, j] : truth.bones)
      cv::line(ink, at(truth.joints_px[i]), at(truth.joints_px[j]), scan::internal::kInk, 6);
    for (const Eigen::Vector2d& j : truth.joints_px) cv::circle(ink, at(j), 16, scan::internal::kInk, cv::FILLED);
    cv::circle(ink, at(mid), 25, 0, cv::FILLED);  // 50 px of the shin's 233 gone
    const Eigen::Vector2d off = mid + beside_px * Eigen::Vector2d(-along.y(), along.x());
    for (const double side : {-1.0, 1.0}) {
      cv::line(ink, at(off + side * 12 * along), at(off + side * 27 * along), scan::internal::kFaintInk, 5);
    }
    std::vector<scan::internal::PreparedGroup> groups = scan::internal::PrepareGroups(scan::internal::SplitInk(ink));
    scan::ScanOptions options = HumanOptions(human);
    options.label_with = &human;
    return scan::internal::ReadGroups(&groups, ink.size(), options);
  };
  const std::vector<scan::internal::GroupReading> read = read_with_faint_ink(0);
  ASSERT_EQ(read.size(), 1u);
  ASSERT_EQ(read[0].why, "");
  const Comparison c = Compare(human, read[0].figure, truth);
  EXPECT_TRUE(c.topology);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 1.0);
  const std::vector<scan::internal::GroupReading> beside = read_with_faint_ink(8);
  ASSERT_EQ(beside.size(), 1u);
  EXPECT_THAT(beside[0].why, HasSubstr("in 2 pieces of ink"));
}

// A hand drawn down by the hip, in line with its forearm and a little over a dot's width from the hip's dot, in a
// figure whose strokes break (so gaps along a bone are closed): the band from the elbow to the hip runs over the
// forearm, the wrist's dot and the short paper between the dots. Taken for a bone it closed a cycle through the
// spine, the longest bone on it, which was dropped and then refused as a line joining no two joints. A band that
// runs through another joint's dot is no bone of its own.
TEST(Scan, AHandDrawnByTheHipInLineWithItsForearmIsNotJoinedToIt) {
  const Skeleton human = LoadBundled("human");
  Figure figure = Standing(human, 1500, {1240, 1754});
  const int elbow = human.FindJoint("l_elbow"), wrist = human.FindJoint("l_wrist"), hip = human.FindJoint("l_hip");
  const Eigen::Vector2d along = (figure.joints_px[hip] - figure.joints_px[elbow]).normalized();
  PageStyle style;
  style.effects = false;
  style.jpeg = false;
  figure.joints_px[wrist] = figure.joints_px[hip] - 3.5 * style.dot_radius_px * along;
  const DrawnPage page = DrawPage({figure}, style, 3);
  const std::vector<int> bones = {0, 9, 12};  // the spine, a thigh, a shin, broken as a pencil lifting
  auto found = scan::ScanImageBytes(WithGaps(page.encoded, page.truth[0], bones, 22), "hand.png", HumanOptions(human));
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Comparison c = Compare(human, (*found)[0], page.truth[0]);
  EXPECT_TRUE(c.topology);
  EXPECT_TRUE(c.labeling);
}

// A ballpoint that skips twice close together leaves a dash between the skips, too small to be told from a speck by
// its size: two 30 px skips 30 px apart on three long bones. Without the dash the gap is 90 px, which is refused
// above; with it, two short gaps, bridged through the dash.
TEST(Scan, AStrokeThatSkipsTwiceIsBridgedThroughTheDashBetween) {
  const Skeleton human = LoadBundled("human");
  const DrawnPage page = CleanStandingPage(human);
  cv::Mat image = Decoded(page.encoded);
  for (int b : {0, 9, 12}) {  // the spine, a thigh, a shin
    const auto [i, j] = page.truth[0].bones[b];
    const Eigen::Vector2d mid = 0.5 * (page.truth[0].joints_px[i] + page.truth[0].joints_px[j]);
    const Eigen::Vector2d along = (page.truth[0].joints_px[j] - page.truth[0].joints_px[i]).normalized();
    for (const double at : {-30.0, 30.0}) {
      const Eigen::Vector2d skip = mid + at * along;
      cv::circle(image, cv::Point(static_cast<int>(skip.x()), static_cast<int>(skip.y())), 15,
                 cv::Scalar(250, 250, 250), cv::FILLED);
    }
  }
  auto read = scan::ScanImageBytes(AsPng(image), "skips.png", HumanOptions(human));
  ASSERT_TRUE(read) << read.error();
  ASSERT_EQ(read->size(), 1u);
  const Comparison c = Compare(human, (*read)[0], page.truth[0]);
  EXPECT_TRUE(c.topology);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 1.0);
}

// A bone whose stroke skipped where the figure's ink is one piece anyway (a forearm crossing the body joins the
// elbow to the rest, so no bridge is made): the gap along the bone, 90 px against 30 allowed, is closed where a dash
// or faint ink lies on the line from dot to dot, and only there: the same dash drawn 6 px beside the line, as a
// neighbouring stroke's faint edge lies, closes nothing.
TEST(Scan, AGapAlongABoneIsClosedThroughTheTracesOnItsLine) {
  cv::Mat ink(200, 600, CV_8U, cv::Scalar(0));
  const std::vector<cv::Point2d> dots = {{50, 100}, {550, 100}};
  for (const cv::Point2d& d : dots) cv::circle(ink, d, 12, 255, cv::FILLED);
  cv::line(ink, {50, 100}, {300, 100}, 255, 4);
  cv::line(ink, {390, 100}, {550, 100}, 255, 4);
  const auto bones_with = [&](int dash_offset) {
    scan::internal::BoneGaps gaps;
    gaps.plain = 30;
    gaps.traced = 120;
    gaps.traces = cv::Mat(ink.size(), CV_8U, cv::Scalar(0));
    cv::line(gaps.traces, {320, 100 + dash_offset}, {370, 100 + dash_offset}, 255, 3);  // two 20 px skips
    gaps.trace_half_width = 2;
    return scan::internal::FindBones(ink, dots, {12, 12}, 6, gaps).size();
  };
  EXPECT_EQ(bones_with(0), 1u);
  EXPECT_EQ(bones_with(6), 0u);
  scan::internal::BoneGaps plain;
  plain.plain = 30;
  EXPECT_EQ(scan::internal::FindBones(ink, dots, {12, 12}, 6, plain).size(), 0u);
  plain.plain = 95;
  EXPECT_EQ(scan::internal::FindBones(ink, dots, {12, 12}, 6, plain).size(), 1u);
}

// A bridge joins the pieces without making ink deeper than the stroke: two pieces of an 8 px line whose ends sit
// 3 px apart sideways (a hand that lifted and came down beside the line). A bridge as wide as the stroke made ink
// 5 px deep there, as deep as a small dot, and the reader took it for a joint.
TEST(Scan, ABridgeIsNoDeeperThanTheStrokeItCloses) {
  cv::Mat ink(120, 240, CV_8U, cv::Scalar(0));
  ink(cv::Rect(10, 50, 100, 8)).setTo(255);
  ink(cv::Rect(122, 53, 100, 8)).setTo(255);
  const auto deepest = [](const cv::Mat& mask) {
    double most = 0;
    cv::minMaxLoc(scan::internal::DistanceToPaper(mask), nullptr, &most);
    return most;
  };
  const double stroke = deepest(ink);
  const std::vector<scan::internal::Bridge> bridges = scan::internal::BridgeGaps(&ink, 20);
  ASSERT_EQ(bridges.size(), 1u);
  cv::Mat labels;
  EXPECT_EQ(cv::connectedComponents(ink, labels, 8, CV_32S), 2);  // paper and one piece
  EXPECT_LE(deepest(ink), stroke);
}

// `image` multiplied by 1 − `darkness` × `mark` (`mark` 0..1, float, the image's size): a light mark laid on the page
// under and over the ink, as graphite smeared by a hand or left by an eraser is.
void LayOn(cv::Mat* image, const cv::Mat& mark, double darkness) {
  cv::Mat page, shade;
  image->convertTo(page, CV_32FC3);
  cv::Mat keep = 1.0 - darkness * mark;
  cv::merge(std::vector<cv::Mat>{keep, keep, keep}, shade);
  cv::multiply(page, shade, page);
  page.convertTo(*image, CV_8UC3);
}

// Issue 15, item 3: a hand's smudge over a bone (a soft blob three dots across, a quarter as dark as paper is
// light) and an eraser's ghost crossing a limb (a faint line with a dot-sized blob at its end, touching the
// stroke) are marks a quarter as dark as the ink or less: faint ink at most, which joins strokes but never makes a
// joint. The figure reads to its truth as if they were not there.
TEST(Scan, SmudgesAndEraserGhostsOnStrokesAreNotJoints) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.jpeg = false;
  const Figure figure = Standing(human, 1500, {1240, 1754});
  const DrawnPage page = DrawPage({figure}, style, 4);
  const Figure& truth = page.truth[0];
  cv::Mat image = Decoded(page.encoded);
  cv::Mat smudges(image.size(), CV_32F, cv::Scalar(0)), ghosts(image.size(), CV_32F, cv::Scalar(0));
  for (int b : {0, 9, 12}) {  // the spine, a thigh, a shin
    const auto [i, j] = truth.bones[b];
    const Eigen::Vector2d mid = 0.5 * (truth.joints_px[i] + truth.joints_px[j]);
    cv::circle(smudges, cv::Point2d(mid.x(), mid.y()), 30, 1.0, cv::FILLED);
  }
  cv::GaussianBlur(smudges, smudges, {0, 0}, 12);
  for (int b : {3, 6}) {  // across the upper arms, from a blob beside the bone
    const auto [i, j] = truth.bones[b];
    const Eigen::Vector2d mid = 0.5 * (truth.joints_px[i] + truth.joints_px[j]);
    const Eigen::Vector2d along = (truth.joints_px[j] - truth.joints_px[i]).normalized();
    const Eigen::Vector2d across(-along.y(), along.x());
    const Eigen::Vector2d blob = mid + 14 * across, end = mid - 120 * across;
    cv::line(ghosts, cv::Point2d(blob.x(), blob.y()), cv::Point2d(end.x(), end.y()), 1.0, 5, cv::LINE_AA);
    cv::circle(ghosts, cv::Point2d(blob.x(), blob.y()), 13, 1.0, cv::FILLED, cv::LINE_AA);
  }
  LayOn(&image, smudges, 0.25);
  LayOn(&image, ghosts, 0.2);
  auto found = scan::ScanImageBytes(AsPng(image), "smudged.png", HumanOptions(human));
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Comparison c = Compare(human, (*found)[0], truth);
  EXPECT_TRUE(c.topology);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 1.0);
}

// Printed paper under the ink, tilted by `tilt_deg`: light-blue lines every `spacing_px` across the page (and down
// it too when `squared`), and a red margin line, multiplied into the page as print under ink is.
std::string OnPrintedPaper(const std::string& page, double spacing_px, bool squared, double tilt_deg) {
  cv::Mat image = Decoded(page);
  cv::Mat blue(image.size(), CV_8U, cv::Scalar(0)), red(image.size(), CV_8U, cv::Scalar(0));
  const double t = std::tan(tilt_deg * M_PI / 180);
  const int w = image.cols, h = image.rows;
  for (double y = spacing_px; y < h; y += spacing_px) {
    cv::line(blue, cv::Point2d(0, y), cv::Point2d(w, y + w * t), 255, 3);
  }
  for (double x = spacing_px; squared && x < w; x += spacing_px) {
    cv::line(blue, cv::Point2d(x, 0), cv::Point2d(x - h * t, h), 255, 3);
  }
  cv::line(red, cv::Point2d(290, 0), cv::Point2d(290 - h * t, h), 255, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      const cv::Vec3d tint = blue.at<unsigned char>(y, x)  ? cv::Vec3d(0.93, 0.80, 0.66)
                             : red.at<unsigned char>(y, x) ? cv::Vec3d(0.62, 0.62, 0.95)
                                                           : cv::Vec3d(1, 1, 1);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<unsigned char>(p[c] * tint[c]);
    }
  }
  return AsPng(image);
}

// Issue 15, item 2: ruled and squared notebook paper, the lines running through the figure and into the page's
// edges, are taken out before figures are found, and the figure reads as it does on plain paper. Plain paper has
// no line to take out.
TEST(Scan, RuledAndSquaredPaperIsTakenOut) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.jpeg = false;
  const DrawnPage page = DrawPage({Standing(human, 1500, {1240, 1754}, 7)}, style, 21);
  scan::ScanOptions options = HumanOptions(human);
  auto plain = scan::ScanImageBytes(page.encoded, "plain.png", options);
  ASSERT_TRUE(plain) << plain.error();
  const double plain_error = Compare(human, (*plain)[0], page.truth[0]).sum_error_px / human.joint_count();
  const cv::Mat plain_page =
      cv::imdecode(std::vector<unsigned char>(page.encoded.begin(), page.encoded.end()), cv::IMREAD_COLOR);
  cv::Mat plain_darkness;
  cv::Mat plain_ink = scan::internal::BinarizeInk(plain_page, std::nullopt, &plain_darkness);
  EXPECT_EQ(scan::internal::RemovePrintedLines(&plain_ink, plain_darkness), 0);
  for (const bool squared : {false, true}) {
    SCOPED_TRACE(squared ? "squared" : "ruled");
    const std::string printed = OnPrintedPaper(page.encoded, squared ? 60 : 90, squared, 1.2);
    const cv::Mat decoded = Decoded(printed);
    cv::Mat darkness;
    cv::Mat ink = scan::internal::BinarizeInk(decoded, std::nullopt, &darkness);
    // Every line: 38 across an A4 page at 90 px, or 58 across and 41 down at 60 px; and the margin.
    EXPECT_GE(scan::internal::RemovePrintedLines(&ink, darkness), squared ? 58 + 41 + 1 - 2 : 38 + 1 - 1);
    auto found = scan::ScanImageBytes(printed, "notebook.png", options);
    ASSERT_TRUE(found) << found.error();
    ASSERT_EQ(found->size(), 1u);
    const Comparison c = Compare(human, (*found)[0], page.truth[0]);
    EXPECT_TRUE(c.topology);
    EXPECT_TRUE(c.labeling);
    EXPECT_LT(c.sum_error_px / c.joints, plain_error + 0.3);
  }
}

// Only a printed line's own runs are removed: a stroke crossing it, a stroke as thin as it drawn along it in darker
// ink, and a dot on it stay.
TEST(Scan, TakingOutPrintedLinesKeepsTheStrokesOnThem) {
  cv::Mat ink(1200, 900, CV_8U, cv::Scalar(0));
  for (int y = 100; y < 1200; y += 100) cv::line(ink, {0, y}, {899, y + 10}, 255, 2);
  const int printed = cv::countNonZero(ink);
  cv::Mat darkness = ink / 4;  // print light (64), ink dark (255)
  cv::Mat strokes(ink.size(), CV_8U, cv::Scalar(0));
  cv::line(strokes, {300, 150}, {380, 660}, 255, 6);     // across four lines
  cv::line(strokes, {500, 505}, {700, 507}, 255, 3);     // along one, as thin as it
  cv::circle(strokes, {600, 805}, 18, 255, cv::FILLED);  // a dot on one
  ink |= strokes;
  darkness |= strokes;
  EXPECT_EQ(scan::internal::RemovePrintedLines(&ink, darkness), 11);
  cv::Mat lost, left;
  cv::subtract(strokes, ink, lost);
  EXPECT_EQ(cv::countNonZero(lost), 0) << "stroke pixels were taken with the lines";
  cv::subtract(ink, strokes, left);
  // What is left of the lines is the stubs beside the strokes: 2% of them.
  EXPECT_LT(cv::countNonZero(left), 0.02 * printed) << "pixels of the lines were left";
}

// Issue 15, item 4: on a sheet each figure is read or refused on its own. One figure drawn in two pieces is a
// warning naming it; the other two are read.
TEST(Scan, ASheetKeepsItsGoodFiguresWhenOneIsRefused) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;  // A4 landscape, three figures across
  style.width_px = 3508;
  style.height_px = 2480;
  std::vector<Figure> figures = {Standing(human, 1300, {600, 1240}, 3), Standing(human, 1300, {1754, 1240}, 4),
                                 Standing(human, 1300, {2900, 1240}, 5)};
  figures[1].bones.erase(figures[1].bones.begin() + 4);  // its left forearm is not drawn
  const DrawnPage page = DrawPage(figures, style, 9);
  std::vector<std::string> warnings;
  scan::ScanOptions options = HumanOptions(human);
  options.warnings = &warnings;
  scan::ScanPageInfo info;
  options.page_info = &info;
  auto found = scan::ScanImageBytes(page.encoded, "sheet.jpg", options);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 2u);
  EXPECT_TRUE(Compare(human, (*found)[0], page.truth[0]).labeling);
  EXPECT_TRUE(Compare(human, (*found)[1], page.truth[2]).labeling);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], ::testing::StartsWith("sheet.jpg: figure 2 of 3 (x "));
  EXPECT_THAT(warnings[0], HasSubstr("in 2 pieces of ink"));
  ASSERT_EQ(info.refused.size(), 1u);
  EXPECT_EQ(info.refused[0].position, 1);
  EXPECT_EQ("sheet.jpg: " + info.refused[0].reason + "; it is not read", warnings[0]);
  EXPECT_THAT(warnings[0], ::testing::EndsWith("; it is not read"));
}

// A line drawn where the reader finds no bone means the bones it found are not the ones drawn: a figure whose left
// wrist is also joined to its left knee has a loop, and dropping one of its bones would give a wrong figure. It
// is refused at the line left over; the same figure without that line reads.
TEST(Scan, ALineThatJoinsNoTwoJointsIsRefused) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.effects = false;
  Figure figure = Standing(human, 1500, {1240, 1754});
  ASSERT_TRUE(scan::ScanImageBytes(DrawPage({figure}, style, 4).encoded, "page.jpg", HumanOptions(human)));
  figure.bones.emplace_back(human.FindJoint("l_wrist"), human.FindJoint("l_knee"));
  auto found = scan::ScanImageBytes(DrawPage({figure}, style, 4).encoded, "page.jpg", HumanOptions(human));
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("joins no two joints found; every bone must run from dot to dot"));
}

// A figure with the template's number of dots but not its tree (here the left shin drawn from the right ankle, so
// the legs have 2 and 4 joints) cannot be posed: with a template to label against, it is refused, saying where it
// differs, as reconstruct would. Without one the reader cannot tell and writes it.
TEST(Scan, AFigureWhoseTreeIsNotTheTemplatesIsRefused) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.effects = false;
  Figure figure = Standing(human, 1500, {1240, 1754});
  const int l_ankle = human.FindJoint("l_ankle"), l_knee = human.FindJoint("l_knee");
  auto shin = std::find(figure.bones.begin(), figure.bones.end(), std::pair{l_knee, l_ankle});
  if (shin == figure.bones.end())
    shin = std::find(figure.bones.begin(), figure.bones.end(), std::pair{l_ankle, l_knee});
  ASSERT_NE(shin, figure.bones.end());
  *shin = {human.FindJoint("r_ankle"), l_ankle};
  const std::string page = DrawPage({figure}, style, 4).encoded;
  ASSERT_TRUE(scan::ScanImageBytes(page, "page.jpg", HumanOptions(human)));
  scan::ScanOptions labeled = HumanOptions(human);
  labeled.label_with = &human;
  auto found = scan::ScanImageBytes(page, "page.jpg", labeled);
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("page.jpg: (x "));
  EXPECT_THAT(found.error(), HasSubstr("template `human`'s"));
  EXPECT_TRUE(
      scan::ScanImageBytes(DrawPage({Standing(human, 1500, {1240, 1754})}, style, 4).encoded, "page.jpg", labeled));
}

// Every figure of `page` found, in its order, labeled right and under 1.5 px from its dots on average.
void ExpectEachReadsToItsTruth(const Skeleton& human, const std::vector<Figure>& found, const DrawnPage& page) {
  ASSERT_EQ(found.size(), page.truth.size());
  for (size_t k = 0; k < found.size(); ++k) {
    const Comparison c = Compare(human, found[k], page.truth[k]);
    EXPECT_TRUE(c.labeling) << "figure " << k + 1;
    EXPECT_LT(c.sum_error_px / c.joints, 1.5) << "figure " << k + 1;
  }
}

// A forearm whose stroke faded for longer than the pieces' boxes grow (43 px from the elbow's dot) is a piece of
// its figure, not a figure of its own that a sheet would report and refuse; a remnant of ruling as near, a line
// with no dot on it, is not joined to the figure.
TEST(Scan, AForearmCutFromItsElbowJoinsItsFigureARemnantOfRulingDoesNot) {
  cv::Mat ink(1200, 1000, CV_8U, cv::Scalar(0));
  auto stroke = [&](cv::Point a, cv::Point b, int width) { cv::line(ink, a, b, scan::internal::kInk, width); };
  auto dot = [&](cv::Point c) { cv::circle(ink, c, 14, scan::internal::kInk, cv::FILLED); };
  stroke({400, 300}, {400, 1100}, 6);  // the spine and a leg, one piece
  for (const cv::Point c : {cv::Point(400, 300), cv::Point(400, 700), cv::Point(400, 1100)}) dot(c);
  stroke({424, 700}, {600, 700}, 6);  // the upper arm, its own piece: a 10 px skip beside the spine's dot
  dot({600, 700});
  stroke({600, 643}, {600, 510}, 6);  // the forearm, 43 px of paper above the elbow's dot
  dot({600, 510});
  stroke({700, 650}, {850, 650}, 3);  // ruling's remnant, 86 px beside the forearm, 92 px from the upper arm
  const std::vector<scan::internal::InkGroup> groups = scan::internal::SplitInk(ink);
  auto holding = [&](cv::Point p) {  // the group whose ink is at p
    for (size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].box.contains(p) && groups[g].ink.at<unsigned char>(p - groups[g].box.tl()) != 0) {
        return static_cast<int>(g);
      }
    }
    return -1;
  };
  ASSERT_GE(holding({400, 300}), 0);
  EXPECT_EQ(holding({600, 510}), holding({400, 300})) << "the forearm is not in its figure's group";
  EXPECT_GE(holding({850, 650}), 0) << "the remnant was dropped, not kept apart";
  EXPECT_NE(holding({850, 650}), holding({400, 300})) << "the remnant joined the figure";
}

// Issue 15, item 4: figures drawn close together on a sheet, their boxes (grown by a tenth, as pieces of one figure
// are grouped) touching, are still told apart by their ink, and each reads to its truth.
TEST(Scan, FiguresDrawnCloseTogetherAreToldApart) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;  // A4 landscape
  style.width_px = 3508;
  style.height_px = 2480;
  std::vector<Figure> figures;
  std::vector<cv::Rect> grown;  // each figure's joints' box, grown by a tenth of its height
  double right_before = 0;
  for (int k = 0; k < 3; ++k) {
    figures.push_back(Standing(human, 1300, {0, 1240}, 30 + k));
    double left = 1e9, right = -1e9;
    for (const auto& q : figures.back().joints_px) left = std::min(left, q.x()), right = std::max(right, q.x());
    // 160 px between the joints of one and the next: about 115 px (9% of a figure's height) between their inks,
    // the dots being 13-21 px in radius.
    const double shift = (k == 0 ? 500 : right_before + 160) - left;
    for (auto& q : figures.back().joints_px) q.x() += shift;
    right_before = right + shift;
    grown.emplace_back(static_cast<int>(left + shift) - 130, 0, static_cast<int>(right - left) + 260, 2480);
  }
  ASSERT_GT((grown[0] & grown[1]).area(), 0) << "the figures' grown boxes do not touch: nothing to tell apart";
  ASSERT_GT((grown[1] & grown[2]).area(), 0) << "the figures' grown boxes do not touch: nothing to tell apart";
  const DrawnPage page = DrawPage(figures, style, 17);
  auto found = scan::ScanImageBytes(page.encoded, "close.jpg", HumanOptions(human));
  ASSERT_TRUE(found) << found.error();
  ExpectEachReadsToItsTruth(human, *found, page);
}

// Figures stacked in a column, as on a sheet of thumbnails: their boxes overlap across and, grown by a tenth,
// touch. No geometric rule tells them from the pieces of one figure broken across; that each piece reads as a
// whole figure does.
TEST(Scan, FiguresStackedInAColumnAreToldApart) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;  // a tall strip at 300 dpi
  style.height_px = 4700;
  std::vector<Figure> figures;
  double bottom_before = 0;
  for (int k = 0; k < 3; ++k) {
    figures.push_back(Standing(human, 1300, {1240, 0}, 40 + k));
    double top = 1e9, bottom = -1e9;
    for (const auto& q : figures.back().joints_px) top = std::min(top, q.y()), bottom = std::max(bottom, q.y());
    // 150 px between the joints of one and the next: about 110 px of paper between their inks, under the tenth of
    // a figure's height (about 130 px) that each box grows by on either side.
    const double shift = (k == 0 ? 200 : bottom_before + 150) - top;
    for (auto& q : figures.back().joints_px) q.y() += shift;
    bottom_before = bottom + shift;
  }
  ASSERT_LT(bottom_before, style.height_px - 100.0);
  const DrawnPage page = DrawPage(figures, style, 19);
  std::vector<std::string> warnings;
  scan::ScanOptions options = HumanOptions(human);
  options.warnings = &warnings;
  auto found = scan::ScanImageBytes(page.encoded, "column.jpg", options);
  ASSERT_TRUE(found) << found.error();
  EXPECT_THAT(warnings, ::testing::IsEmpty());
  ExpectEachReadsToItsTruth(human, *found, page);
}

// `figure` moved right so that its rightmost joint is at x = `right_px`.
Figure ShiftedRight(Figure figure, double right_px) {
  double right = -1e9;
  for (const auto& q : figure.joints_px) right = std::max(right, q.x());
  for (auto& q : figure.joints_px) q.x() += right_px - right;
  return figure;
}

// A figure whose rightmost dot runs off the page (its centre 10 px from the edge, radius 13–21 px) is read like
// any other, and gives no warning.
TEST(Scan, FigureTouchingThePageEdgeIsRead) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.effects = false;  // no rotation: the dot is cut by the edge by a known amount
  const Figure figure = ShiftedRight(Standing(human, 1300, {1240, 1754}, 4), style.width_px - 10);
  const DrawnPage page = DrawPage({figure}, style, 12);
  std::vector<std::string> warnings;
  scan::ScanOptions options = HumanOptions(human);
  options.warnings = &warnings;
  auto found = scan::ScanImageBytes(page.encoded, "edge.jpg", options);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Comparison c = Compare(human, (*found)[0], page.truth[0]);
  EXPECT_TRUE(c.labeling);
  EXPECT_LT(c.sum_error_px / c.joints, 1.5);
  EXPECT_THAT(warnings, ::testing::IsEmpty());
}

// A figure cut off by the page's edge (a wrist beyond it) cannot be read: it is a warning naming the page and the
// place, the page's other figure is still read; alone on its page, it is the error.
TEST(Scan, FigureCutOffByThePageEdgeIsReported) {
  const Skeleton human = LoadBundled("human");
  const Figure inside = Standing(human, 1300, {700, 1754}, 5);
  const Figure cut = ShiftedRight(Standing(human, 1300, {1240, 1754}, 6), 2480 + 60);
  const DrawnPage page = DrawPage({inside, cut}, PageStyle{}, 13);
  std::vector<std::string> warnings;
  scan::ScanOptions options = HumanOptions(human);
  options.warnings = &warnings;
  scan::ScanPageInfo info;
  options.page_info = &info;
  auto found = scan::ScanImageBytes(page.encoded, "cut.jpg", options);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  ASSERT_EQ(info.refused.size(), 1u) << "a figure cut off by the edge is a figure lost";
  EXPECT_EQ(info.refused[0].position, 1);
  EXPECT_EQ(info.refused[0].x + info.refused[0].width, 2480);
  EXPECT_EQ("cut.jpg: " + info.refused[0].reason + "; it touches the page's edge and is not read", warnings[0]);
  EXPECT_TRUE(Compare(human, (*found)[0], page.truth[0]).labeling);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], ::testing::StartsWith("cut.jpg: figure 2 of 2 (x "));
  EXPECT_THAT(warnings[0], HasSubstr("–2480, y "));
  EXPECT_THAT(warnings[0], ::testing::EndsWith("; it touches the page's edge and is not read"));
  auto alone = scan::ScanImageBytes(DrawPage({cut}, PageStyle{}, 14).encoded, "alone.jpg", options);
  ASSERT_FALSE(alone);
  EXPECT_THAT(alone.error(), ::testing::StartsWith("alone.jpg: no figure found; (x "));
  EXPECT_THAT(alone.error(), HasSubstr("; it touches the page's edge and is not read"));
}

// A figure drawn without dots (dots no wider than the lines) is refused for what it is, not for a consequence.
TEST(Scan, FigureWithoutDotsSaysSo) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.dot_radius_px = 2.5;
  style.line_width_px = 6;
  auto found = scan::ScanImageBytes(DrawPage({Standing(human, 1500, {1240, 1754})}, style, 15).encoded, "lines.jpg",
                                    HumanOptions(human));
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("lines.jpg: (x "));
  EXPECT_THAT(found.error(), HasSubstr("no joint dots found"));
}

// The shared data's real phone photo of a pencil stick figure (AnimatedDrawings char4, MIT), cropped to the figure
// as its annotation is: drawn without dots, so it cannot be read, and the message says why.
TEST(Scan, RealPencilFigureWithoutDots) {
  const std::string path = std::string(KEYSKETCH_SHARED_DATA_DIR) + "/drawings/characters/char4/texture.png";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared drawings at " << path;
  const Skeleton human = LoadBundled("human");
  auto found = scan::ScanImageFile(path, HumanOptions(human));
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("texture.png: no figure found; (x "));
  EXPECT_THAT(found.error(), HasSubstr("no joint dots found"));
}

TEST(Scan, EmptyPage) {
  const Skeleton human = LoadBundled("human");
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    auto found = scan::ScanImageBytes(DrawPage({}, PageStyle{}, seed).encoded, "blank.jpg", HumanOptions(human));
    ASSERT_FALSE(found);
    // Ink at the edge (the generator's shadow) is read and reported too.
    EXPECT_THAT(found.error(), ::testing::AnyOf(HasSubstr("blank.jpg: no ink found: the page is empty"),
                                                ::testing::StartsWith("blank.jpg: no figure found; ")));
  }
}

TEST(Scan, UnreadableTruncatedAndOversizedFiles) {
  const Skeleton human = LoadBundled("human");
  const scan::ScanOptions options = HumanOptions(human);
  EXPECT_THAT(scan::ScanImageBytes("not an image at all", "notes.png", options).error(),
              HasSubstr("notes.png: not a readable PNG, JPEG, TIFF or BMP image"));
  EXPECT_THAT(scan::ScanImageBytes("", "empty.png", options).error(), HasSubstr("empty.png: the file is empty"));
  EXPECT_THAT(scan::ScanImageFile("/nonexistent/page.png", options).error(), HasSubstr("cannot open the file"));
  PageStyle small;
  small.width_px = 600;
  small.height_px = 800;
  const std::string jpeg = DrawPage({}, small, 1).encoded;
  EXPECT_THAT(scan::ScanImageBytes(jpeg.substr(0, jpeg.size() / 2), "cut.jpg", options).error(),
              HasSubstr("cut.jpg: the image file is truncated"));
  small.jpeg = false;
  const std::string png = DrawPage({}, small, 1).encoded;
  EXPECT_THAT(scan::ScanImageBytes(png.substr(0, png.size() / 2), "cut.png", options).error(),
              HasSubstr("cut.png: the image file is truncated"));
  scan::ScanOptions limited = options;
  limited.max_pixels = 100'000;
  EXPECT_THAT(scan::ScanImageBytes(png, "big.png", limited).error(),
              HasSubstr("big.png: the image is 600 × 800 = 480000 pixels, over the limit of 100000"));
  EXPECT_THAT(scan::ScanImageBytes(jpeg, "big.jpg", limited).error(), HasSubstr("over the limit of 100000"));
}

// Page files as the four formats store them, with the drawn size as the truth: the size is read from each header
// (a limit of exactly width × height passes, one pixel less refuses it), and TIFF and BMP pages read like PNG.
TEST(Scan, ReadsEachFormatAndItsSizeFromTheHeader) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.width_px = 1300;
  style.height_px = 1700;
  const Figure figure = Standing(human, 1300, {650, 850});
  for (const char* format : {".jpg", ".png", ".tif", ".bmp"}) {
    style.jpeg = std::string(format) == ".jpg";
    style.lossless = format;
    const DrawnPage page = DrawPage({figure}, style, 11);
    scan::ScanOptions options = HumanOptions(human);
    options.max_pixels = 1300 * 1700;
    auto found = scan::ScanImageBytes(page.encoded, std::string("page") + format, options);
    ASSERT_TRUE(found) << format << ": " << found.error();
    ASSERT_EQ(found->size(), 1u) << format;
    const Comparison c = Compare(human, (*found)[0], page.truth[0]);
    EXPECT_TRUE(c.labeling) << format;
    EXPECT_LT(c.sum_error_px / c.joints, 1.5) << format;
    options.max_pixels = 1300 * 1700 - 1;
    EXPECT_THAT(scan::ScanImageBytes(page.encoded, "page", options).error(),
                HasSubstr("page: the image is 1300 × 1700 = 2210000 pixels, over the limit of 2209999"))
        << format;
  }
}

// Tiny files whose headers claim 60000 × 60000 pixels (3.6 gigapixels) are refused from the header with our
// message, which decoding could not give: the decoder is never reached. Headers of a small image with no pixel
// data after them are refused as truncated or unreadable.
TEST(Scan, RefusesHugeAndTruncatedHeadersBeforeDecoding) {
  const Skeleton human = LoadBundled("human");
  const scan::ScanOptions options = HumanOptions(human);
  auto be16 = [](int v) { return std::string{static_cast<char>(v >> 8), static_cast<char>(v & 255)}; };
  auto le32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v & 255), static_cast<char>((v >> 8) & 255),
                       static_cast<char>((v >> 16) & 255), static_cast<char>(v >> 24)};
  };
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>((v >> 16) & 255),
                       static_cast<char>((v >> 8) & 255), static_cast<char>(v & 255)};
  };
  // JPEG: SOI, an APP0 segment, SOF0 (8 bits, height, width, 3 components), then EOI.
  auto jpeg = [&](int w, int h) {
    return std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00", 20) +
           std::string("\xFF\xC0\x00\x11\x08", 5) + be16(h) + be16(w) +
           std::string("\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01\xFF\xD9", 12);
  };
  // PNG: signature and IHDR (8-bit RGB), then IEND.
  auto png = [&](std::uint32_t w, std::uint32_t h) {
    return std::string("\x89PNG\r\n\x1A\n\x00\x00\x00\x0DIHDR", 16) + be32(w) + be32(h) +
           std::string("\x08\x02\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00IEND\xAE\x42\x60\x82", 21);
  };
  // TIFF, little-endian: one directory with ImageWidth and ImageLength as LONG, no strips.
  auto tiff = [&](std::uint32_t w, std::uint32_t h) {
    return std::string("II*\x00", 4) + le32(8) + std::string("\x02\x00", 2) +
           std::string("\x00\x01\x04\x00\x01\x00\x00\x00", 8) + le32(w) +
           std::string("\x01\x01\x04\x00\x01\x00\x00\x00", 8) + le32(h) + le32(0);
  };
  // BMP: file header and BITMAPINFOHEADER (24 bits, uncompressed), no rows.
  auto bmp = [&](std::uint32_t w, std::uint32_t h) {
    return std::string("BM", 2) + le32(54) + le32(0) + le32(54) + le32(40) + le32(w) + le32(h) +
           std::string("\x01\x00\x18\x00", 4) + std::string(24, '\0');
  };
  const std::vector<std::pair<std::string, std::string>> huge = {{"huge.jpg", jpeg(60000, 60000)},
                                                                 {"huge.png", png(60000, 60000)},
                                                                 {"huge.tif", tiff(60000, 60000)},
                                                                 {"huge.bmp", bmp(60000, 60000)}};
  for (const auto& [name, bytes] : huge) {
    ASSERT_LT(bytes.size(), 100u);
    EXPECT_THAT(scan::ScanImageBytes(bytes, name, options).error(),
                HasSubstr(name + ": the image is 60000 × 60000 = 3600000000 pixels, over the limit of 100000000"));
  }
  // A TIFF side is 32 bits: 2^32 − 1 squared must not overflow into a small count.
  EXPECT_THAT(scan::ScanImageBytes(tiff(0xFFFFFFFF, 0xFFFFFFFF), "wrap.tif", options).error(),
              HasSubstr("over the limit"));
  EXPECT_THAT(scan::ScanImageBytes(bmp(100, 100), "rows.bmp", options).error(),
              HasSubstr("rows.bmp: the image file is truncated"));
  EXPECT_THAT(scan::ScanImageBytes(jpeg(100, 100), "noscan.jpg", options).error(),
              HasSubstr("noscan.jpg: the image file is truncated"));
  EXPECT_THAT(scan::ScanImageBytes(tiff(100, 100), "nostrips.tif", options).error(),
              HasSubstr("nostrips.tif: not a readable PNG, JPEG, TIFF or BMP image"));
  EXPECT_THAT(scan::ScanImageBytes(tiff(0, 100), "zero.tif", options).error(),
              HasSubstr("zero.tif: the image header gives no width and height"));
  EXPECT_THAT(scan::ScanImageBytes(std::string("II*\x00\xFF\xFF\xFF\x7F", 8), "far.tif", options).error(),
              HasSubstr("far.tif: the image file is truncated"));

  // Real TIFF and BMP pages cut in half.
  PageStyle small;
  small.width_px = 600;
  small.height_px = 800;
  small.jpeg = false;
  for (const char* format : {".tif", ".bmp"}) {
    small.lossless = format;
    const std::string whole = DrawPage({}, small, 1).encoded;
    const std::string name = std::string("cut") + format;
    const Result<std::vector<Figure>> cut = scan::ScanImageBytes(whole.substr(0, whole.size() / 2), name, options);
    ASSERT_FALSE(cut) << format;
    EXPECT_THAT(cut.error(), ::testing::StartsWith(name + ": "));
    EXPECT_THAT(cut.error(), ::testing::AnyOf(HasSubstr("truncated"), HasSubstr("not a readable"))) << cut.error();
  }
}

// Mean distance from `a` to `b` (joint k to joint k) after the best similarity of a onto b (Umeyama's least
// squares: rotation, scale, shift): what is left is the figure's shape error.
double ShapeError(const Figure& a, const Figure& b) {
  Eigen::Matrix2Xd from(2, a.joints_px.size()), to(2, a.joints_px.size());
  for (size_t i = 0; i < a.joints_px.size(); ++i) from.col(i) = a.joints_px[i], to.col(i) = b.joints_px[i];
  const Eigen::Matrix3d t = Eigen::umeyama(from, to, true);
  const Eigen::Matrix2Xd moved = (t.topLeftCorner<2, 2>() * from).colwise() + t.topRightCorner<2, 1>();
  return (moved - to).colwise().norm().mean();
}

// `found` in the order of `truth`'s joints, each the found joint nearest to it.
Figure InTruthOrder(const Figure& found, const Figure& truth) {
  Figure ordered = truth;
  for (size_t j = 0; j < truth.joints_px.size(); ++j) {
    double best = 1e18;
    for (const auto& q : found.joints_px) {
      if ((q - truth.joints_px[j]).norm() < best) best = (q - truth.joints_px[j]).norm(), ordered.joints_px[j] = q;
    }
  }
  return ordered;
}

// Photos of an A4 page taken at an angle (each corner moved by up to 6% of the page): the page is found and
// rectified, and the figure read has the drawn figure's shape (error after a similarity, against the joints on the
// flat page), where the dots as photographed keep the camera's foreshortening.
TEST(Scan, TiltedPhotoIsRectified) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;  // an A4 page at 300 dpi, photographed into a frame as large
  style.tilt = 0.06;
  double rectified_sum = 0, plain_sum = 0;
  const int photos = 8;
  int read = 0;
  for (int k = 0; k < photos; ++k) {
    const DrawnPage page = DrawPage({Standing(human, 2200, {1240, 1754}, 30 + k)}, style, 40 + k);
    scan::ScanOptions options = HumanOptions(human);
    scan::ScanPageInfo info;
    options.page_info = &info;
    auto found = scan::ScanImageBytes(page.encoded, "tilted.jpg", options);
    if (!found || !info.rectified) {  // counted and said, so the others' numbers still print
      std::cout << "photo " << k << ": " << (info.rectified ? "" : "page not found; ") << (found ? "" : found.error())
                << "\n";
      continue;
    }
    ASSERT_EQ(found->size(), 1u);
    ++read;
    EXPECT_NEAR(static_cast<double>(info.height_px) / info.width_px, std::sqrt(2.0), 1e-2) << k;  // A4's shape
    Figure scaled = (*found)[0];  // the rectified page scaled to the flat one
    for (auto& q : scaled.joints_px)
      q = q.cwiseProduct(Eigen::Vector2d(2480.0 / info.width_px, 3508.0 / info.height_px));
    EXPECT_TRUE(Compare(human, scaled, page.truth_flat[0]).labeling) << k;
    // Matched on the page scaled back, measured as rectified: a wrong aspect ratio counts.
    Figure as_read = InTruthOrder(scaled, page.truth_flat[0]);
    for (auto& q : as_read.joints_px)
      q = q.cwiseQuotient(Eigen::Vector2d(2480.0 / info.width_px, 3508.0 / info.height_px));
    const double rectified = ShapeError(as_read, page.truth_flat[0]);
    // Without rectifying, even a perfect reader would give the dots as photographed: the camera's foreshortening.
    const double unrectified = ShapeError(page.truth[0], page.truth_flat[0]);
    std::cout << "photo " << k << ": shape error " << rectified << " px rectified, " << unrectified
              << " px as photographed\n";
    rectified_sum += rectified;
    plain_sum += unrectified;
  }
  std::cout << "tilted photos: " << read << " of " << photos << " rectified and read; mean shape error "
            << rectified_sum / read << " px rectified, " << plain_sum / read << " px as photographed\n";
  EXPECT_EQ(read, photos);
  EXPECT_LT(rectified_sum / read, 2.0);
  EXPECT_GT(plain_sum / read, 5 * rectified_sum / read);
}

// A palette PNG, as optimisers (optipng, pngquant) and paint programs write one: a 4-entry palette, one index
// byte a pixel, with `alpha` per entry when given (a tRNS chunk). Made with zlib, as OpenCV writes no palette.
std::string PalettePng(const cv::Mat& indices, const std::vector<cv::Vec3b>& rgb, const std::vector<uint8_t>& alpha) {
  const auto chunk = [](const std::string& type, const std::string& data) {
    std::string out;
    for (int k = 3; k >= 0; --k) out += static_cast<char>((data.size() >> (8 * k)) & 0xFF);
    const std::string body = type + data;
    out += body;
    const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()));
    for (int k = 3; k >= 0; --k) out += static_cast<char>((crc >> (8 * k)) & 0xFF);
    return out;
  };
  const auto be32 = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  std::string ihdr = be32(indices.cols) + be32(indices.rows) + std::string("\x08\x03\x00\x00\x00", 5);
  std::string plte;
  for (const cv::Vec3b& c : rgb)
    plte += std::string{static_cast<char>(c[0]), static_cast<char>(c[1]), static_cast<char>(c[2])};
  std::string raw;
  for (int y = 0; y < indices.rows; ++y) {
    raw += '\0';  // filter: none
    raw.append(indices.ptr<char>(y), indices.cols);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size, reinterpret_cast<const Bytef*>(raw.data()),
                     static_cast<uLong>(raw.size())),
            Z_OK);
  packed.resize(packed_size);
  std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("PLTE", plte);
  if (!alpha.empty()) png += chunk("tRNS", std::string(alpha.begin(), alpha.end()));
  return png + chunk("IDAT", packed) + chunk("IEND", "");
}

TEST(Scan, PalettePngPagesDecodeAsOpenCvReadsThemTransparencyOverWhite) {
  cv::Mat indices(37, 53, CV_8U);
  cv::randu(indices, 0, 4);
  const std::vector<cv::Vec3b> rgb = {{250, 248, 240}, {20, 20, 30}, {200, 40, 40}, {90, 160, 90}};
  const std::string opaque = PalettePng(indices, rgb, {});
  Result<cv::Mat> ours = scan::internal::DecodeImage(opaque, scan::internal::ImageFormat::kPng);
  ASSERT_TRUE(ours) << ours.error();
  const cv::Mat theirs = cv::imdecode(
      cv::Mat(1, static_cast<int>(opaque.size()), CV_8U, const_cast<char*>(opaque.data())), cv::IMREAD_COLOR);
  ASSERT_EQ(ours->size(), theirs.size());
  EXPECT_EQ(cv::norm(*ours, theirs, cv::NORM_INF), 0);
  // With a tRNS chunk: entry 0 clear paper, entry 2 half clear, the others opaque.
  const std::vector<uint8_t> alpha = {0, 255, 128, 255};
  Result<cv::Mat> over =
      scan::internal::DecodeImage(PalettePng(indices, rgb, alpha), scan::internal::ImageFormat::kPng);
  ASSERT_TRUE(over) << over.error();
  for (int y = 0; y < indices.rows; ++y) {
    for (int x = 0; x < indices.cols; ++x) {
      const int i = indices.at<uint8_t>(y, x);
      cv::Vec3b expected;
      for (int c = 0; c < 3; ++c)
        expected[2 - c] = static_cast<uint8_t>((rgb[i][c] * alpha[i] + 255 * (255 - alpha[i]) + 127) / 255);
      ASSERT_EQ(over->at<cv::Vec3b>(y, x), expected) << "at " << x << ", " << y;
    }
  }
}

// The page's pixels must be what OpenCV's decoder (the independent reference) gives, for every kind of PNG and JPEG
// a camera, a scanner or a drawing app writes; transparency is laid over white paper.
TEST(Scan, PngAndJpegPagesDecodeAsOpenCvReadsThem) {
  std::mt19937 random(11);
  cv::Mat colour(61, 83, CV_8UC3);
  cv::randu(colour, 0, 256);
  cv::GaussianBlur(colour, colour, {5, 5}, 1.5);  // photo-like, so JPEG keeps some of it
  cv::Mat grey, wide;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  colour.convertTo(wide, CV_16UC3, 257.0, 3);  // 16 bits whose low byte is not the high byte
  const auto bytes_of = [](const cv::Mat& image, const std::string& ext, std::vector<int> params = {}) {
    std::vector<uchar> out;
    EXPECT_TRUE(cv::imencode(ext, image, out, params));
    return std::string(out.begin(), out.end());
  };
  const auto expect_as_opencv = [](const std::string& bytes, scan::internal::ImageFormat format,
                                   const std::string& what) {
    Result<cv::Mat> ours = scan::internal::DecodeImage(bytes, format);
    ASSERT_TRUE(ours) << what << ": " << ours.error();
    const cv::Mat theirs = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), cv::IMREAD_COLOR);
    ASSERT_EQ(ours->type(), CV_8UC3) << what;
    ASSERT_EQ(ours->size(), theirs.size()) << what;
    EXPECT_EQ(cv::norm(*ours, theirs, cv::NORM_INF), 0) << what;
  };
  using scan::internal::ImageFormat;
  expect_as_opencv(bytes_of(colour, ".png"), ImageFormat::kPng, "colour PNG");
  expect_as_opencv(bytes_of(grey, ".png"), ImageFormat::kPng, "grey PNG");
  expect_as_opencv(bytes_of(wide, ".png"), ImageFormat::kPng, "16-bit colour PNG");
  cv::Mat wide_grey;
  grey.convertTo(wide_grey, CV_16U, 257.0, 5);
  expect_as_opencv(bytes_of(wide_grey, ".png"), ImageFormat::kPng, "16-bit grey PNG");
  expect_as_opencv(bytes_of(grey > 128, ".png", {cv::IMWRITE_PNG_BILEVEL, 1}), ImageFormat::kPng, "1-bit PNG");
  cv::Mat opaque;
  cv::cvtColor(colour, opaque, cv::COLOR_BGR2BGRA);
  expect_as_opencv(bytes_of(opaque, ".png"), ImageFormat::kPng, "opaque PNG with alpha");
  for (const int quality : {40, 95}) {
    expect_as_opencv(bytes_of(colour, ".jpg", {cv::IMWRITE_JPEG_QUALITY, quality}), ImageFormat::kJpeg,
                     "JPEG q" + std::to_string(quality));
  }
  expect_as_opencv(bytes_of(colour, ".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}), ImageFormat::kJpeg, "progressive JPEG");
  expect_as_opencv(bytes_of(grey, ".jpg"), ImageFormat::kJpeg, "grey JPEG");
  // Every EXIF orientation, big- and little-endian: APP1 "Exif", one IFD entry, tag 0x0112 SHORT 1.
  const std::string jpeg = bytes_of(colour, ".jpg");
  for (const bool little : {false, true}) {
    for (char orientation = 1; orientation <= 8; ++orientation) {
      const std::string ifd =
          little ? std::string("II\x2A\x00\x08\x00\x00\x00\x01\x00\x12\x01\x03\x00\x01\x00\x00\x00", 18) + orientation +
                       std::string(3, '\0') + std::string(4, '\0')
                 : std::string("MM\x00\x2A\x00\x00\x00\x08\x00\x01\x01\x12\x00\x03\x00\x00\x00\x01\x00", 19) +
                       orientation + std::string(2, '\0') + std::string(4, '\0');
      const std::string app1 = "Exif" + std::string(2, '\0') + ifd;
      const std::string marker = std::string("\xFF\xE1", 2) + static_cast<char>((app1.size() + 2) >> 8) +
                                 static_cast<char>((app1.size() + 2) & 0xFF) + app1;
      expect_as_opencv(jpeg.substr(0, 2) + marker + jpeg.substr(2), ImageFormat::kJpeg,
                       std::string("EXIF orientation ") + char('0' + orientation) + (little ? " II" : " MM"));
    }
  }
  // Transparent ink on no paper, as a drawing app exports it: over white, the ink as drawn.
  cv::Mat layer(40, 50, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  cv::line(layer, {5, 5}, {45, 35}, cv::Scalar(20, 30, 40, 255), 3);
  layer.at<cv::Vec4b>(20, 10) = {100, 0, 200, 128};
  Result<cv::Mat> over = scan::internal::DecodeImage(bytes_of(layer, ".png"), ImageFormat::kPng);
  ASSERT_TRUE(over) << over.error();
  EXPECT_EQ(over->at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(over->at<cv::Vec3b>(5, 5), cv::Vec3b(20, 30, 40));
  EXPECT_EQ(over->at<cv::Vec3b>(20, 10),
            cv::Vec3b((100 * 128 + 255 * 127 + 127) / 255, 127, (200 * 128 + 255 * 127 + 127) / 255));
  // Damaged data is refused with libpng's or libjpeg's reason, never half a page.
  std::string broken = bytes_of(colour, ".png");
  broken[broken.size() / 2] ^= 0x55;
  Result<cv::Mat> png = scan::internal::DecodeImage(broken, ImageFormat::kPng);
  ASSERT_FALSE(png);
  EXPECT_THAT(png.error(), HasSubstr("the PNG image is damaged ("));
  // Cut inside its tables, before the scan starts: there is no image to read.
  ASSERT_GT(jpeg.find("\xFF\xDA"), 200u);
  Result<cv::Mat> cut = scan::internal::DecodeImage(jpeg.substr(0, 200), ImageFormat::kJpeg);
  ASSERT_FALSE(cut);
  EXPECT_THAT(cut.error(), HasSubstr("the JPEG image is damaged ("));
  Result<cv::Mat> garbage = scan::internal::DecodeImage("\xFF\xD8\xFF\xE0 not a JPEG at all", ImageFormat::kJpeg);
  ASSERT_FALSE(garbage);
  EXPECT_THAT(garbage.error(), HasSubstr("the JPEG image is damaged ("));
}

// A transparent PNG page, as a drawing app exports it, reads as the figure drawn on white paper.
TEST(Scan, ATransparentPageReadsAsDrawnOnWhitePaper) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.effects = false;
  const DrawnPage page = DrawPage({Standing(human, 1300, {1240, 1754})}, style, 4);
  const cv::Mat drawn =
      cv::imdecode(cv::Mat(1, static_cast<int>(page.encoded.size()), CV_8U, const_cast<char*>(page.encoded.data())),
                   cv::IMREAD_GRAYSCALE);
  // Ink black with its darkness as opacity; paper fully transparent, and black under it.
  cv::Mat layer(drawn.size(), CV_8UC4, cv::Scalar(0, 0, 0, 0));
  for (int y = 0; y < drawn.rows; ++y)
    for (int x = 0; x < drawn.cols; ++x) layer.at<cv::Vec4b>(y, x)[3] = 255 - drawn.at<unsigned char>(y, x);
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", layer, png));
  auto found = scan::ScanImageBytes(std::string(png.begin(), png.end()), "layer.png", HumanOptions(human));
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  const Comparison c = Compare(human, (*found)[0], page.truth[0]);
  EXPECT_TRUE(c.topology);
  EXPECT_LT(c.sum_error_px / c.joints, 1.5);
}

// A phone photo stored sideways with EXIF orientation 6 (rotate 90 degrees clockwise to view): joints come in
// the upright picture's pixels.
TEST(Scan, HonoursExifOrientation) {
  const Skeleton human = LoadBundled("human");
  PageStyle style;
  style.width_px = 2000;
  style.height_px = 1500;
  style.effects = false;
  const DrawnPage page = DrawPage({Standing(human, 1300, {1000, 750})}, style, 3);
  // APP1 "Exif", big-endian TIFF, one IFD entry: tag 0x0112 Orientation, SHORT, 1, value 6.
  const std::string exif(
      "\xFF\xE1\x00\x22"
      "Exif\0\0"
      "MM\x00\x2A\x00\x00\x00\x08"
      "\x00\x01"
      "\x01\x12\x00\x03\x00\x00\x00\x01\x00\x06\x00\x00"
      "\x00\x00\x00\x00",
      36);
  const std::string rotated = page.encoded.substr(0, 2) + exif + page.encoded.substr(2);
  auto found = scan::ScanImageBytes(rotated, "phone.jpg", HumanOptions(human));
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  Figure upright = page.truth[0];
  for (auto& q : upright.joints_px) q = Eigen::Vector2d(style.height_px - 1 - q.y(), q.x());
  const Comparison c = Compare(human, (*found)[0], upright);
  EXPECT_TRUE(c.topology);
  EXPECT_LT(c.sum_error_px / c.joints, 1.5);
}

}  // namespace
}  // namespace keysketch::testing
