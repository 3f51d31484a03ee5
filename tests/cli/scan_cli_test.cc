// `keysketch scan` and `keysketch reconstruct` on page images, run as a user runs them: the example pages read to
// their truth files, --ink and sheets, the --debug picture is a whole PNG (every chunk's CRC and the pixel data
// inflated by zlib to its exact size), and each bad input gives its one-line error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "keysketch/io/figure_file.h"
#include "run_keysketch.h"
#include "scan/scan_accuracy_common.h"
#include "scan_pages.h"
#include "synthetic.h"
#include "temp_dir.h"

namespace keysketch {
namespace {

namespace fs = std::filesystem;
using namespace cli_testing;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

const std::string kScans = std::string(KEYSKETCH_SOURCE_DIR) + "/examples/scans/";

void ExpectMatchesTruth(const std::string& found_path, const std::string& truth_path, double max_mean_px = 1.5) {
  const Skeleton human = testing::LoadBundled("human");
  Result<Figure> found = io::ReadFigure(found_path);
  Result<Figure> truth = io::ReadFigure(truth_path);
  ASSERT_TRUE(found) << found.error();
  ASSERT_TRUE(truth) << truth.error();
  const testing::Comparison c = testing::Compare(human, *found, *truth);
  EXPECT_TRUE(c.topology) << found_path;
  EXPECT_TRUE(c.labeling) << found_path;
  EXPECT_LT(c.sum_error_px / std::max(1, c.joints), max_mean_px) << found_path;
}

std::uint32_t Be32(const std::string& s, size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(s[at + k]);
  return v;
}

struct PngCheck {
  bool whole = false;  // signature, IHDR first, IEND last, every CRC right, IDAT inflates to the exact size
  std::uint32_t width = 0, height = 0;
  std::string why;
};

// Walks the chunks of an 8-bit RGB PNG and inflates its pixel data with zlib: independent of the writer.
PngCheck CheckPng(const std::string& png) {
  PngCheck r;
  if (png.compare(0, 8, "\x89PNG\r\n\x1A\n", 8) != 0) return r.why = "no PNG signature", r;
  std::string idat;
  bool end = false;
  for (size_t at = 8; at < png.size() && !end;) {
    if (at + 12 > png.size()) return r.why = "a chunk runs past the file", r;
    const std::uint32_t length = Be32(png, at);
    if (at + 12 + length > png.size()) return r.why = "a chunk runs past the file", r;
    const std::string type = png.substr(at + 4, 4);
    const std::uint32_t crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(png.data() + at + 4), static_cast<uInt>(length + 4)));
    if (crc != Be32(png, at + 8 + length)) return r.why = "bad CRC in " + type, r;
    if (at == 8 && type != "IHDR") return r.why = "IHDR is not first", r;
    if (type == "IHDR") {
      r.width = Be32(png, at + 8), r.height = Be32(png, at + 12);
      if (png[at + 16] != 8 || png[at + 17] != 2) return r.why = "not 8-bit RGB", r;
    }
    if (type == "IDAT") idat += png.substr(at + 8, length);
    end = type == "IEND";
    at += 12 + length;
  }
  if (!end) return r.why = "no IEND", r;
  const uLongf expected = static_cast<uLongf>(r.height) * (1 + 3 * static_cast<uLongf>(r.width));
  std::string pixels(expected + 1, '\0');
  uLongf got = pixels.size();
  if (uncompress(reinterpret_cast<Bytef*>(pixels.data()), &got, reinterpret_cast<const Bytef*>(idat.data()),
                 static_cast<uLong>(idat.size())) != Z_OK) {
    return r.why = "IDAT does not inflate", r;
  }
  if (got != expected)
    return r.why = "IDAT inflates to " + std::to_string(got) + " bytes, not " + std::to_string(expected), r;
  r.whole = true;
  return r;
}

// A blank white page as an uncompressed 24-bit BMP.
std::string BlankBmp(int width, int height) {
  auto le32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v & 255), static_cast<char>((v >> 8) & 255),
                       static_cast<char>((v >> 16) & 255), static_cast<char>(v >> 24)};
  };
  const std::uint32_t row = (3 * width + 3) / 4 * 4;
  return "BM" + le32(54 + row * height) + le32(0) + le32(54) + le32(40) + le32(width) + le32(height) +
         std::string("\x01\x00\x18\x00", 4) + std::string(24, '\0') + std::string(row * height, '\xFF');
}

// An 8-bit grey PNG, `ink(x, y)` black on white, encoded with zlib: a page of any size without an image library.
template <typename Ink>
std::string GreyPng(std::uint32_t width, std::uint32_t height, Ink ink) {
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>((v >> 16) & 255),
                       static_cast<char>((v >> 8) & 255), static_cast<char>(v & 255)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    return be32(static_cast<std::uint32_t>(data.size())) + body +
           be32(static_cast<std::uint32_t>(
               crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
  };
  std::string rows;
  for (std::uint32_t y = 0; y < height; ++y) {
    rows += '\0';  // no filter
    for (std::uint32_t x = 0; x < width; ++x) rows += ink(x, y) ? '\0' : '\xFF';
  }
  uLongf size = compressBound(static_cast<uLong>(rows.size()));
  std::string packed(size, '\0');
  compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(rows.data()),
            static_cast<uLong>(rows.size()), 9);
  packed.resize(size);
  return "\x89PNG\r\n\x1A\n" + chunk("IHDR", be32(width) + be32(height) + std::string("\x08\x00\x00\x00\x00", 5)) +
         chunk("IDAT", packed) + chunk("IEND", "");
}

// A 6000 × 800 page with a line 5200 px long and 12 px wide and 14 dots of radius 14 along it.
std::string WideInkPng() {
  return GreyPng(6000, 800, [](int x, int y) {
    if (x >= 400 && x <= 5600 && std::abs(y - 400) <= 6) return true;
    const int k = std::clamp((x - 200) / 400, 0, 13), dx = x - (400 + 400 * k), dy = y - 400;
    return dx * dx + dy * dy <= 14 * 14;
  });
}

// A stick figure as people draw one (arms from the neck, legs from one hip point), dots at its 11 joints, on an A4
// page: `scan` and `reconstruct` choose the `stick` template from it without being told.
TEST(ScanCli, AStickFigurePageIsReadWithTheStickTemplate) {
  const Skeleton stick = testing::LoadBundled("stick");
  const Figure figure = testing::HabitualStickFigureOnA4(stick);
  ASSERT_TRUE(testing::Drawable(figure, 17));
  testing::TempDir dir;
  dir.Write("stick.jpg", testing::DrawPage({figure}, testing::PageStyle{}, 5).encoded);
  const Output scanned = Keysketch(dir, "scan stick.jpg -o stick.json");
  ASSERT_EQ(scanned.exit_code, 0) << scanned.err;
  EXPECT_THAT(scanned.out, HasSubstr("template `stick`: the one the drawings fit"));
  EXPECT_THAT(scanned.out, HasSubstr("stick.jpg: 11 joints, 10 bones"));
  const Output posed = Keysketch(dir, "reconstruct stick.jpg -o stick.bvh");
  ASSERT_EQ(posed.exit_code, 0) << posed.err;
  EXPECT_THAT(posed.out, HasSubstr("stick.jpg: template stick, labeling "));
  // Told `human`, the page is refused with what was found.
  const Output human = Keysketch(dir, "scan -t human stick.jpg");
  EXPECT_NE(human.exit_code, 0);
  EXPECT_THAT(human.err, HasSubstr("human"));
}

// The same kind of figure drawn without dots, its elbows and knees bent (docs/scanning.md, step 6): `scan`, told
// no template, reads it for `stick` from its lines, each joint within two line widths of where it was drawn.
TEST(ScanCli, AStickFigureDrawnWithoutDotsIsReadFromItsLines) {
  const Figure figure = testing::BentStickFigureOnA4(testing::LoadBundled("stick"));
  testing::PageStyle style;
  style.dot_radius_px = style.line_width_px / 2;  // no dots: lines only
  const testing::DrawnPage page = testing::DrawPage({figure}, style, 7);
  testing::TempDir dir;
  dir.Write("lines.jpg", page.encoded);
  const Output scanned = Keysketch(dir, "scan lines.jpg -o lines.json");
  ASSERT_EQ(scanned.exit_code, 0) << scanned.err;
  EXPECT_THAT(scanned.out, HasSubstr("template `stick`: the one the drawings fit"));
  const json read = json::parse(ReadText(dir / "lines.json"));
  ASSERT_EQ(read["joints"].size(), figure.joints_px.size());
  for (const auto& joint : read["joints"]) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& p : page.truth[0].joints_px) {
      nearest = std::min(nearest, std::hypot(joint[0].get<double>() - p.x(), joint[1].get<double>() - p.y()));
    }
    EXPECT_LT(nearest, 2 * style.line_width_px) << joint;
  }
}

// Issue 15: pages as users bring them, in styles the reader was not built around (../shared/data/pages, with
// their truth). Each must read to its truth: every joint within 5 px of its dot's centre (0.4 mm at 300 dpi; a
// smudged pencil dot's ink centroid moves) and 1.5 px on average, the bones the truth's.
// The refuse page (two dots drawn over each other) must be refused.
struct SharedPage {
  std::string image;
  std::string extra_args;
  std::set<size_t> refused = {};  // figures (from 1, in reading order) the reader refuses: the others are written
};

void ExpectSharedPageReadsToTruth(const SharedPage& page) {
  const std::string folder = std::string(KEYSKETCH_SHARED_DATA_DIR) + "/pages/";
  const std::string image = folder + page.image;
  if (!fs::exists(image)) GTEST_SKIP() << image << " is absent: the shared pages are not here (../shared/data)";
  const std::string stem = page.image.substr(0, page.image.rfind('.'));
  const json truth = json::parse(ReadText(folder + stem + ".json"));
  testing::TempDir dir;
  const Output o = Keysketch(dir, "scan -t human " + page.extra_args + " " + Quoted(image) + " -o fig.json");
  ASSERT_EQ(o.exit_code, page.refused.empty() ? 0 : 3) << o.err;
  const size_t count = truth["figures"].size();
  for (size_t k = 0, written = 0; k < count; ++k) {
    if (page.refused.count(k + 1)) {
      EXPECT_THAT(o.err, HasSubstr("figure " + std::to_string(k + 1) + " of " + std::to_string(count) + " (x "));
      continue;
    }
    ++written;
    const std::string file = count == 1 ? "fig.json" : "fig-" + std::to_string(written) + ".json";
    Result<Figure> found = io::ReadFigure((dir.path() / file).string());
    ASSERT_TRUE(found) << found.error();
    const json& figure = truth["figures"][k];
    std::vector<std::string> names;
    double sum = 0;
    for (const Eigen::Vector2d& p : found->joints_px) {
      std::string nearest;
      double best = 1e18;
      for (const auto& [name, xy] : figure["joints"].items()) {
        const double d = (p - Eigen::Vector2d(xy[0].get<double>(), xy[1].get<double>())).norm();
        if (d < best) best = d, nearest = name;
      }
      EXPECT_LT(best, 5.0) << page.image << " figure " << k + 1 << ": a joint found " << best << " px from any dot";
      sum += best;
      names.push_back(nearest);
    }
    EXPECT_LT(sum / std::max<size_t>(1, names.size()), 1.5) << page.image << " figure " << k + 1;
    std::set<std::set<std::string>> bones, true_bones;
    for (auto [a, b] : found->bones) bones.insert({names[a], names[b]});
    for (const auto& b : figure["bones"]) true_bones.insert({b[0].get<std::string>(), b[1].get<std::string>()});
    EXPECT_EQ(bones, true_bones) << page.image << " figure " << k + 1;
  }
}

TEST(ScanCli, SoftPencilWithBrokenStrokesReadsToItsTruth) { ExpectSharedPageReadsToTruth({"pencil.png", ""}); }
TEST(ScanCli, FeltTipPhonePhotoReadsToItsTruth) { ExpectSharedPageReadsToTruth({"marker-photo.jpg", ""}); }
TEST(ScanCli, RedInkOverPencilReadsToItsTruth) { ExpectSharedPageReadsToTruth({"ink-over-pencil.png", "--ink red"}); }
// Four felt-tip figures photographed on one sheet, drawn close enough that their boxes touch: told apart by
// their ink, which does not come near.
TEST(ScanCli, FeltTipSheetPhotoReadsEachFigureToItsTruth) {
  ExpectSharedPageReadsToTruth({"marker-photo-sheet.jpg", ""});
}
// The ruling runs through the figure and into the page's edges, with a red margin line: taken out first.
TEST(ScanCli, BallpointOnARuledNotebookPageReadsToItsTruth) {
  ExpectSharedPageReadsToTruth({"ballpoint-ruled.png", ""});
}

TEST(ScanCli, TwoDotsDrawnOverEachOtherAreRefused) {
  const std::string image = std::string(KEYSKETCH_SHARED_DATA_DIR) + "/pages/ballpoint-ruled-refuse.png";
  if (!fs::exists(image)) GTEST_SKIP() << image << " is absent: the shared pages are not here (../shared/data)";
  testing::TempDir dir;
  const Output o = Keysketch(dir, "scan -t human " + Quoted(image) + " -o fig.json");
  // Two of the fifteen dots are one blot: fourteen regions.
  ExpectOneLineError(o, {"ballpoint-ruled-refuse.png: ", "found 14 joint regions, template `human` has 15"});
  EXPECT_FALSE(fs::exists(dir.path() / "fig.json"));
}

// A soft-pencil sheet of four, whose strokes lighten and break into grainy pieces where the pencil lifted (gaps of
// up to 9% of a figure's height, drawn over in faint graphite): closed along the faint ink. Figure 3's left ankle
// dot stands apart from its stroke and is small beside a whole figure: kept for its depth (docs/scanning.md).
TEST(ScanCli, SoftPencilSheetReadsEachFigureToItsTruth) { ExpectSharedPageReadsToTruth({"pencil-sheet.png", ""}); }

// A scan writes over no other output of its own, nor a page: the debug picture and a figure file are never one
// file, and a figure file is named .json.
TEST(ScanCli, NoOutputReplacesAnother) {
  testing::TempDir dir;
  const std::string page = Quoted(kScans + "sheet-of-six.jpg");
  dir.Write("other.jpg", "a page");
  ExpectOneLineError(Keysketch(dir, "scan " + page + " -o other.jpg"),
                     {"other.jpg: not a name for a figure file, which is JSON (.json)"});
  EXPECT_EQ(ReadText((dir.path() / "other.jpg").string()), "a page");
  ExpectOneLineError(Keysketch(dir, "scan " + page + " -o d.json --debug d.json"),
                     {"d.json: given for both -o and --debug"});
  ExpectOneLineError(Keysketch(dir, "scan " + page + " -o x.json --debug x-3.json"),
                     {"x-3.json: is also the --debug picture"});
  EXPECT_FALSE(fs::exists(dir.path() / "x-1.json"));
  ExpectOneLineError(Keysketch(dir, "scan " + page + " -o ."), {".: is a folder; give a file name"});
  // A device or a pipe is written in place, whatever its name.
  EXPECT_EQ(Keysketch(dir, "scan " + Quoted(kScans + "a4-ballpoint.jpg") + " -o /dev/null").exit_code, 0);
}

// Figure files of an earlier scan under the same name are not this page's: they are kept, and named in a warning,
// since reading f*.json would take them for this page's figures.
TEST(ScanCli, FigureFilesOfAnEarlierScanAreNamed) {
  testing::TempDir dir;
  ASSERT_EQ(Keysketch(dir, "scan " + Quoted(kScans + "sheet-of-six.jpg") + " -o f.json").exit_code, 0);
  const Output one = Keysketch(dir, "scan " + Quoted(kScans + "a4-ballpoint.jpg") + " -o f.json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_THAT(one.err, HasSubstr("keysketch: warning: f-1.json, f-2.json, f-3.json, f-4.json, f-5.json, f-6.json are "
                                 "not from this page"));
  EXPECT_TRUE(fs::exists(dir.path() / "f-6.json"));
  const Output again = Keysketch(dir, "scan " + Quoted(kScans + "sheet-of-six.jpg") + " -o f.json");
  EXPECT_THAT(again.err, HasSubstr("keysketch: warning: f.json is not from this page"));
}

// Issue 15, item 4: a sheet of three whose middle figure has no left forearm is read but for that figure: a warning
// names it with its box and reason, the others are written, and the exit status says some were refused.
TEST(ScanCli, ASheetWithAnUnreadableFigureKeepsTheOthers) {
  const Skeleton human = testing::LoadBundled("human");
  testing::PageStyle style;  // A4 landscape, three figures across
  style.width_px = 3508;
  style.height_px = 2480;
  std::vector<Figure> figures;
  std::mt19937 random(3);
  for (const double x : {600.0, 1754.0, 2900.0}) {
    figures.push_back(testing::DrawableStanding(human, 1300, {x, 1240}, &random));
  }
  figures[1].bones.erase(figures[1].bones.begin() + 4);
  const std::string sheet = testing::DrawPage(figures, style, 9).encoded;
  testing::TempDir dir;
  dir.Write("sheet.jpg", sheet);
  const Output o = Keysketch(dir, "scan -t human sheet.jpg -o fig.json");
  EXPECT_EQ(o.exit_code, 3) << o.err;
  EXPECT_THAT(o.err, HasSubstr("keysketch: warning: sheet.jpg: figure 2 of 3 (x "));
  EXPECT_THAT(o.err, HasSubstr("in 2 pieces of ink"));
  EXPECT_THAT(o.err, HasSubstr("; it is not read"));
  EXPECT_THAT(o.out, HasSubstr("sheet.jpg#1: 15 joints, 14 bones -> fig-1.json"));
  // Each file is numbered as the warnings number the figures: the refused second leaves fig-2.json unwritten.
  EXPECT_THAT(o.out, HasSubstr("sheet.jpg#3: 15 joints, 14 bones -> fig-3.json"));
  EXPECT_FALSE(fs::exists(dir.path() / "fig-2.json"));
  // --strict refuses the page whole, and writes nothing.
  testing::TempDir strict_dir;
  strict_dir.Write("sheet.jpg", sheet);
  const Output strict = Keysketch(strict_dir, "scan -t human --strict sheet.jpg -o fig.json");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_THAT(strict.err, HasSubstr("sheet.jpg: 1 of 3 figures could not be read"));
  EXPECT_FALSE(fs::exists(strict_dir.path() / "fig-1.json"));
  // reconstruct takes each figure for a keyframe: one missing would shift every key after it.
  const Output keys = Keysketch(strict_dir, "reconstruct -t human sheet.jpg -o poses.json");
  EXPECT_EQ(keys.exit_code, 2);
  EXPECT_THAT(keys.err, HasSubstr("1 of 3 figures could not be read"));
  EXPECT_FALSE(fs::exists(strict_dir.path() / "poses.json"));
}

TEST(ScanCli, ReadsAnExamplePageToItsTruth) {
  testing::TempDir dir;
  const Output o = Keysketch(dir, "scan " + Quoted(kScans + "a4-ballpoint.jpg") + " -o fig.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, IsEmpty());
  EXPECT_THAT(o.out, HasSubstr("a4-ballpoint.jpg: 15 joints, 14 bones -> fig.json"));
  ExpectMatchesTruth(dir / "fig.json", kScans + "a4-ballpoint.truth.json");

  const Output stdout_json = Keysketch(dir, "scan " + Quoted(kScans + "a4-ballpoint.jpg") + " -o -");
  ASSERT_EQ(stdout_json.exit_code, 0) << stdout_json.err;
  dir.Write("stdout.json", stdout_json.out);
  ExpectMatchesTruth(dir / "stdout.json", kScans + "a4-ballpoint.truth.json");
}

TEST(ScanCli, RedInkAndASheetOfSix) {
  testing::TempDir dir;
  const Output red = Keysketch(dir, "scan " + Quoted(kScans + "red-over-sketch.jpg") + " --ink red -o red.json");
  ASSERT_EQ(red.exit_code, 0) << red.err;
  ExpectMatchesTruth(dir / "red.json", kScans + "red-over-sketch.truth.json");

  const Output sheet = Keysketch(dir, "scan " + Quoted(kScans + "sheet-of-six.jpg") + " -o key.json");
  ASSERT_EQ(sheet.exit_code, 0) << sheet.err;
  for (int k = 1; k <= 6; ++k) {
    EXPECT_THAT(sheet.out, HasSubstr("sheet-of-six.jpg#" + std::to_string(k) + ": 15 joints, 14 bones -> key-" +
                                     std::to_string(k) + ".json"));
    ExpectMatchesTruth(dir / ("key-" + std::to_string(k) + ".json"),
                       kScans + "sheet-of-six.truth-" + std::to_string(k) + ".json");
  }
}

// A photo of an A4 page at an angle (draw_pages --kind tilted): scan says it rectified the page and into what
// size; scaled from that size to the flat A4 page (2480 × 3508), the joints are those drawn on it.
TEST(ScanCli, TiltedPhotoIsRectified) {
  testing::TempDir dir;
  const Output o = Keysketch(dir, "scan " + Quoted(kScans + "tilted-photo.jpg") + " -o fig.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string says = "a photo at an angle: the page's corners";
  ASSERT_THAT(o.out, HasSubstr(says));
  const size_t at = o.out.find(" mapped to a ");
  ASSERT_NE(at, std::string::npos);
  int width = 0, height = 0;
  ASSERT_EQ(std::sscanf(o.out.c_str() + at, " mapped to a %d \xC3\x97 %d px page", &width, &height), 2) << o.out;
  Result<Figure> found = io::ReadFigure(dir / "fig.json");
  ASSERT_TRUE(found) << found.error();
  for (auto& q : found->joints_px) q = q.cwiseProduct(Eigen::Vector2d(2480.0 / width, 3508.0 / height));
  dir.Write("scaled.json", io::FigureToJson(*found));
  ExpectMatchesTruth(dir / "scaled.json", kScans + "tilted-photo.flat.json", 3.0);
}

TEST(ScanCli, DebugPictureIsAWholeSmallPng) {
  testing::TempDir dir;
  const Output o = Keysketch(dir, "scan " + Quoted(kScans + "a4-ballpoint.jpg") + " --debug found.png");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("what was found is drawn in found.png"));
  const std::string png = ReadText(dir / "found.png");
  const PngCheck check = CheckPng(png);
  EXPECT_TRUE(check.whole) << check.why;
  // The page is 2480 × 3508: reduced to 1600 px on its long side, keeping its shape.
  EXPECT_EQ(check.height, 1600u);
  EXPECT_EQ(check.width, 1131u);
  EXPECT_LT(png.size(), 1'000'000u);
}

TEST(ScanCli, WrongJointCountNamesTheCountAndThePicture) {
  testing::TempDir dir;
  // The human page read against the 17-joint quadruped.
  const Output o =
      Keysketch(dir, "scan " + Quoted(kScans + "a4-ballpoint.jpg") + " --template quadruped --debug found.png");
  ExpectOneLineError(o, {"a4-ballpoint.jpg: (x ", "found 15 joint regions, template `quadruped` has 17",
                         "(what was found is drawn in found.png)"});
  EXPECT_TRUE(CheckPng(ReadText(dir / "found.png")).whole);
}

TEST(ScanCli, EachBadInputHasItsOneLineError) {
  testing::TempDir dir;
  dir.Write("blank.bmp", BlankBmp(400, 300));
  ExpectOneLineError(Keysketch(dir, "scan blank.bmp"), {"blank.bmp: no ink found: the page is empty"});
  dir.Write("notes.png", "not an image at all\n");
  ExpectOneLineError(Keysketch(dir, "scan notes.png"), {"notes.png: not a readable PNG, JPEG, TIFF or BMP image"});
  const std::string page = ReadText(kScans + "a4-ballpoint.jpg");
  dir.Write("cut.jpg", page.substr(0, page.size() / 2));
  ExpectOneLineError(Keysketch(dir, "scan cut.jpg --debug found.png"), {"cut.jpg: the image file is truncated"});
  EXPECT_FALSE(std::filesystem::exists(dir / "found.png"));  // nothing decoded, nothing drawn, none claimed
  // A JPEG header claiming 60000 × 60000 pixels, then the end marker.
  dir.Write("huge.jpg", std::string("\xFF\xD8\xFF\xC0\x00\x11\x08\xEA\x60\xEA\x60\x03\x01\x22\x00\x02\x11\x01\x03"
                                    "\x11\x01\xFF\xD9",
                                    23));
  ExpectOneLineError(Keysketch(dir, "scan huge.jpg"),
                     {"huge.jpg: the image is 60000 × 60000 = 3600000000 pixels, over the limit of 100000000; "
                      "--max-pixels raises it"});
  ExpectOneLineError(Keysketch(dir, "scan missing.png"), {"missing.png: cannot open the file"});
  ExpectOneLineError(Keysketch(dir, "scan " + Quoted(kScans + "red-over-sketch.jpg") + " --ink mauve"),
                     {"--ink 'mauve'"});
}

// Ink wider than 4096 px once made scan and reconstruct abort (a heap overflow in the joint search, docs/scanning.md):
// now both read the page and say what they found, in one line.
TEST(ScanCli, InkWiderThan4096PixelsGivesItsOneLineError) {
  testing::TempDir dir;
  const std::string png = WideInkPng();
  ASSERT_LT(png.size(), 20'000u);
  dir.Write("wide.png", png);
  const std::vector<std::string> says = {
      "wide.png: (x 386–5615, y 386–415 px): found 14 joint regions, template "
      "`human` has 15"};
  ExpectOneLineError(Keysketch(dir, "scan wide.png -o fig.json"), says);
  EXPECT_FALSE(std::filesystem::exists(dir / "fig.json"));
  ExpectOneLineError(Keysketch(dir, "reconstruct wide.png -q -o poses.json"), says);
  dir.Write("thin.png", GreyPng(1, 30000, [](int, int) { return false; }));
  ExpectOneLineError(Keysketch(dir, "scan thin.png"),
                     {"thin.png: the image is 1 × 30000 pixels; a page must be at least 16 pixels on each side"});
}

// --max-pixels, for scan and for reconstruct: a page of exactly the limit is read (here: found empty), a pixel over
// it is refused before decoding, naming the option that lifts it.
TEST(ScanCli, MaxPixelsAtAndOverTheLimit) {
  testing::TempDir dir;
  dir.Write("blank.bmp", BlankBmp(400, 300));
  for (const std::string command : {"scan blank.bmp", "reconstruct blank.bmp -q"}) {
    ExpectOneLineError(Keysketch(dir, command + " --max-pixels 120000"),
                       {"blank.bmp: no ink found: the page is empty"});
    ExpectOneLineError(Keysketch(dir, command + " --max-pixels 119999"),
                       {"blank.bmp: the image is 400 × 300 = 120000 pixels, over the limit of 119999; --max-pixels "
                        "raises it"});
    ExpectOneLineError(Keysketch(dir, command + " --max-pixels 0"),
                       {"--max-pixels: Value 0 not in range 1 to 1073741824"});
  }
  EXPECT_THAT(Keysketch(dir, "scan --help").out, HasSubstr("--max-pixels"));
  EXPECT_THAT(Keysketch(dir, "reconstruct --help").out, HasSubstr("--max-pixels"));
}

// reconstruct given the sheet's image makes the same keyframes as given its six truth files: the same labels,
// and joints within the scan's error (1.5 px at the fixed scale of 300 px a unit; no optimization, so each
// keyframe's joints are its own).
TEST(ScanCli, ReconstructReadsImagesAsKeyframes) {
  testing::TempDir dir;
  const std::string options = " --scale 300 --no-optimize -q";
  const Output scanned =
      Keysketch(dir, "reconstruct " + Quoted(kScans + "sheet-of-six.jpg") + options + " -o scanned.json");
  ASSERT_EQ(scanned.exit_code, 0) << scanned.err;
  std::string truths;
  for (int k = 1; k <= 6; ++k) truths += " " + Quoted(kScans + "sheet-of-six.truth-" + std::to_string(k) + ".json");
  const Output truth = Keysketch(dir, "reconstruct" + truths + options + " -o truth.json");
  ASSERT_EQ(truth.exit_code, 0) << truth.err;
  const json s = json::parse(ReadText(dir / "scanned.json")), t = json::parse(ReadText(dir / "truth.json"));
  ASSERT_EQ(s["keyframes"].size(), 6u);
  ASSERT_EQ(t["keyframes"].size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const json& ks = s["keyframes"][k];
    const json& kt = t["keyframes"][k];
    EXPECT_THAT(ks["figure"].get<std::string>(), HasSubstr("sheet-of-six.jpg#" + std::to_string(k + 1)));
    ASSERT_EQ(kt["joints"].size(), 15u);
    for (const auto& [joint, xyz] : kt["joints"].items()) {
      ASSERT_TRUE(ks["joints"].contains(joint)) << joint;
      for (int axis = 0; axis < 2; ++axis) {  // X = u / s, Y = −v / s: the drawn joint, not the chosen depth
        EXPECT_NEAR(ks["joints"][joint][axis].get<double>(), xyz[axis].get<double>(), 1.5 / 300) << k << " " << joint;
      }
    }
  }
}

}  // namespace
}  // namespace keysketch
