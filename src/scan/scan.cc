// Page image → figures: load and check the file, binarize, split into figures, find joints and bones.
#include "keysketch/scan/scan.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "keysketch/io/limits.h"     // constants only
#include "keysketch/io/read_file.h"  // the bounded reader alone (keysketch_read_file)
#include "keysketch/label/figure_difference.h"
#include "keysketch/label/labeling.h"
#include "scan_internal.h"

namespace keysketch::scan {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// No page within the pixel limit needs more: 8 bytes a pixel is uncompressed 16-bit RGBA, the largest we decode.
std::int64_t MaxFileBytes(const ScanOptions& options) {
  return std::min<std::int64_t>(std::numeric_limits<int>::max(), 8 * options.max_pixels + (1 << 20));
}

std::string Place(const cv::Rect& box, int index, int total) {
  std::ostringstream s;
  if (total > 1) s << "figure " << index + 1 << " of " << total << " ";
  s << "(x " << box.x << "–" << box.x + box.width << ", y " << box.y << "–" << box.y + box.height << " px)";
  return s.str();
}

using Found = internal::FoundFigure;

// Each joint's label against the template, by labeling as usual; the joint's index when it cannot be labeled.
std::vector<std::vector<std::string>> JointNames(const std::vector<Found>& found, const Skeleton* skeleton) {
  std::vector<std::vector<std::string>> names;
  for (const Found& fig : found) {
    names.emplace_back(fig.joints.size());
    for (size_t j = 0; j < fig.joints.size(); ++j) names.back()[j] = std::to_string(j);
    if (!fig.ok || !skeleton) continue;
    Figure figure;
    for (const cv::Point2d& p : fig.joints) figure.joints_px.emplace_back(p.x, p.y);
    figure.bones = fig.bones;
    Result<std::vector<Labeling>> labelings = EnumerateLabelings(*skeleton, figure, "");
    if (!labelings || labelings->empty()) continue;
    const Labeling& l = (*labelings)[ChooseLabeling(*skeleton, figure, *labelings, nullptr)];
    for (size_t j = 0; j < fig.joints.size(); ++j) names.back()[j] = skeleton->joint_names[l[j]];
  }
  return names;
}

// Writes the debug picture; empty when written, else the one-line error.
std::string WriteDebug(const cv::Mat& page, const cv::Mat& ink, const std::vector<Found>& found,
                       const ScanOptions& options, const std::string& message) {
  const std::string png = internal::DebugPicturePng(page, ink, found, JointNames(found, options.label_with), message);
  std::ofstream out(options.debug_path, std::ios::binary | std::ios::trunc);
  if (!(out << png) || !out.flush()) return options.debug_path + ": cannot write the debug picture";
  return "";
}

// Drawn dots spread 1.1–1.4 on the shared pages and under 1.5 on 95% of the second generator's figures (its dots
// lumpy and oval); 1.8 and more where the deepest ink is lines: handwriting, and the real pencil figure drawn
// without dots (char4, 44), whose thickest ink is where lines cross or the pencil pressed. The limit lies between.
constexpr double kMaxDotSpread = 1.6;

// A figure at the page's edge is whole when all its ink on the edge belongs to joint dots (a dot drawn over the
// edge); a line running into the edge means the figure goes on beyond it. Empty when whole, else where it runs off.
std::string RunsOffThePage(const cv::Mat& ink, const cv::Rect& box, const internal::JointRegions& regions,
                           cv::Size page) {
  for (int y = 0; y < box.height; ++y) {
    const unsigned char* row = ink.ptr<unsigned char>(y);
    const bool edge_row = box.y + y == 0 || box.y + y == page.height - 1;
    for (int x = 0; x < box.width; ++x) {
      if (!row[x] || !(edge_row || box.x + x == 0 || box.x + x == page.width - 1)) continue;
      bool in_dot = false;
      for (size_t j = 0; j < regions.centres_px.size() && !in_dot; ++j) {
        // The dot's radius as drawn, with room for a lopsided dot and for its part past the edge.
        const double reach = 1.5 * regions.radii_px[j] + 3;
        in_dot = cv::norm(cv::Point2d(x, y) - regions.centres_px[j]) <= reach;
      }
      if (!in_dot) return "(x " + std::to_string(box.x + x) + ", y " + std::to_string(box.y + y) + " px)";
    }
  }
  return "";
}

// A figure's ink as it is read: specks dropped and short gaps closed.
struct ClosedInk {
  cv::Mat ink;                            // crop pixels; bridges drawn in half a stroke wide
  std::vector<internal::Bridge> bridges;  // crop pixels
  int pieces_as_drawn = 0, pieces = 0;
  double max_gap_px = 0;
};

// The figure is read from its full ink; faint ink (docs/scanning.md) is the evidence that a longer gap is a stroke
// that lightened. A stroke that fades or skips for a few pixels is closed where its pieces line up: gaps up to 3% of
// the figure's size, 12% (and 32 stroke widths) where faint ink runs along the gap.
ClosedInk CloseGaps(const internal::InkGroup& drawn) {
  ClosedInk out;
  out.ink = internal::WithoutSpecks(drawn.ink == internal::kInk);
  cv::Mat labels;
  out.pieces = out.pieces_as_drawn = cv::connectedComponents(out.ink, labels, 8, CV_32S) - 1;
  const double size = std::max(drawn.box.width, drawn.box.height);
  out.max_gap_px = 0.03 * size;
  if (out.pieces > 1) {
    out.bridges = internal::BridgeGaps(&out.ink, out.max_gap_px, drawn.ink != 0, 0.12 * size);
    out.pieces = cv::connectedComponents(out.ink, labels, 8, CV_32S) - 1;
  }
  return out;
}

// The bones between the joints found, into `fig` and `figure`; empty when they are the drawing's and make the
// template's tree, else why not (naming `place`).
std::string ReadBones(const ClosedInk& closed, const internal::JointRegions& regions, const cv::Rect& box,
                      const std::string& place, const ScanOptions& options, Found* fig, Figure* figure) {
  // Gaps along a bone are closed only in a figure whose strokes were seen to break: an unbroken drawing keeps the
  // strict test, where joints drawn close together (a hand by the hip) are never joined across paper.
  const double width = internal::StrokeWidth(closed.ink);
  const cv::Mat bone_ink = internal::WithBridges(closed.ink, closed.bridges, width);
  fig->bones = internal::FindBones(bone_ink, regions.centres_px, std::max(3.0, regions.threshold_px),
                                   closed.pieces_as_drawn > 1 ? closed.max_gap_px : 0);
  for (const cv::Point2d& p : fig->joints) figure->joints_px.emplace_back(p.x, p.y);
  figure->bones = fig->bones;
  if (figure->bones.size() + 1 != figure->joints_px.size()) {
    return place + ": the bones found (" + std::to_string(figure->bones.size()) + ") do not join all " +
           std::to_string(figure->joints_px.size()) + " joints into one figure";
  }
  // Every stroke drawn must be a bone found: ink that no bone explains means a bone was missed and another taken
  // in its place (a hand drawn by the hip joined to it), a wrong figure. Lines bow and dots are lopsided, so ink
  // within two stroke widths of a bone's segment or a dot is explained; what is left must be a stretch of line
  // six widths long to count.
  if (const auto at = internal::UnexplainedInk(bone_ink, regions.centres_px, regions.radii_px, fig->bones,
                                               std::max(regions.threshold_px, 2 * width), 6 * width * width)) {
    return place + ": a line at (x " + std::to_string(box.x + at->x) + ", y " + std::to_string(box.y + at->y) +
           " px) joins no two joints found; every bone must run from dot to dot";
  }
  if (Status valid = ValidateFigure(*figure, place); !valid) return valid.error();
  // A figure whose tree is not the template's cannot be posed: a dot too many or too few that the count hid.
  if (options.label_with) {
    if (const std::vector<FigureDifference> differ = CompareWithTemplate(*options.label_with, *figure);
        !differ.empty()) {
      return place + ": " + differ.front().message;
    }
  }
  return "";
}

constexpr const char* kNotTried = "not tried";

// A figure drawn without dots, read from its lines against the template (the dotted reading is the first choice:
// a dot says where the joint is, a bend only roughly). Empty when read into `fig` and `figure`; kNotTried when
// there is no template to read against, the ink is in pieces or at the page's edge, or it is a dotted figure after
// all; else why not.
std::string ReadWithoutDots(const internal::InkGroup& drawn, const ClosedInk& closed, const ScanOptions& options,
                            Found* fig, Figure* figure) {
  if (!options.label_with || closed.pieces != 1 || drawn.touches_edge) return kNotTried;
  const double width = internal::StrokeWidth(closed.ink);
  const cv::Mat ink = internal::WithBridges(closed.ink, closed.bridges, width);
  const internal::DotlessFigure read =
      internal::ReadDotless(ink, closed.ink, *options.label_with, width, drawn.box.tl());
  if (!read.why.empty()) return read.why;
  // Its joints are found as bends and line ends, a dot's centre only roughly: the dotted reading's reason stands.
  if (read.dotted) return kNotTried;
  fig->joints.clear();
  for (const cv::Point2d& p : read.joints) {
    fig->joints.push_back(p + cv::Point2d(drawn.box.tl()));
    figure->joints_px.emplace_back(fig->joints.back().x, fig->joints.back().y);
  }
  fig->bones = figure->bones = read.bones;
  if (!ValidateFigure(*figure, "")) return "two of its joints fall on one place";
  if (const std::vector<FigureDifference> differ = CompareWithTemplate(*options.label_with, *figure); !differ.empty()) {
    return differ.front().message;
  }
  fig->ok = true;
  return "";
}

// Reads one group of ink as a figure into `fig`; empty when it worked, else why not (naming `place`).
std::string ReadGroup(const internal::InkGroup& drawn, cv::Size page, const std::string& place,
                      const ScanOptions& options, Found* fig, Figure* figure) {
  fig->box = drawn.box;
  const ClosedInk closed = CloseGaps(drawn);
  for (const internal::Bridge& b : closed.bridges) {
    fig->bridges.push_back({b.from + cv::Point2d(drawn.box.tl()), b.to + cv::Point2d(drawn.box.tl())});
  }
  const internal::JointRegions regions = internal::FindJointsByDistance(closed.ink, options.joint_count);
  for (const cv::Point2d& c : regions.centres_px) fig->joints.push_back(c + cv::Point2d(drawn.box.tl()));
  fig->dotted = 2 * regions.count >= options.joint_count && regions.spread <= kMaxDotSpread;
  // Checked first: without dots, every other message would be a consequence of it.
  // Without dots: the thickest ink is line, or too few dots stand out to be a dotted figure.
  const bool lines_only = regions.count >= 2 && regions.spread > kMaxDotSpread;
  if (lines_only || !fig->dotted) {
    const std::string why = ReadWithoutDots(drawn, closed, options, fig, figure);
    if (why.empty()) return "";
    const std::string without = why == kNotTried ? "" : "; read as a figure without dots, " + why;
    if (lines_only) {
      return place +
             ": no joint dots found (the thickest ink is stretches of line, not round dots; docs/scanning.md asks "
             "for a filled dot at each joint, three times as wide as the lines)" +
             without;
    }
    if (!without.empty()) {
      return place + ": found " + std::to_string(regions.count) + " joint regions, template `" + options.template_name +
             "` has " + std::to_string(options.joint_count) + without;
    }
  }
  if (closed.pieces > 1) {
    return place + ": the figure is in " + std::to_string(closed.pieces) +
           " pieces of ink; every bone must be one unbroken line" +
           (fig->bridges.empty() ? std::string()
                                 : " (" + std::to_string(fig->bridges.size()) + " short gaps were closed)");
  }
  if (!regions.ok) {
    return place + ": found " + std::to_string(regions.count) + " joint regions, template `" + options.template_name +
           "` has " + std::to_string(options.joint_count);
  }
  if (drawn.touches_edge) {
    if (const std::string where = RunsOffThePage(closed.ink, drawn.box, regions, page); !where.empty()) {
      return place + ": a line runs into the page's edge at " + where + ": the figure is cut off";
    }
  }
  if (std::string why = ReadBones(closed, regions, drawn.box, place, options, fig, figure); !why.empty()) return why;
  fig->ok = true;
  return "";
}

// The figures lost into `info`: each one refused inside the page, and each at its edge drawn with dots or as wide
// and tall as a figure (cut off by it). Other ink at the edge (a sliver of the table round a photographed page) is
// no figure. `reasons` are per group, each beginning with the page's `name`.
void RecordLostFigures(const std::vector<internal::InkGroup>& groups, const std::vector<Found>& found,
                       const std::vector<std::string>& reasons, cv::Size page, const std::string& name,
                       ScanPageInfo* info) {
  const int figure_side = std::max(page.width, page.height) / 20;  // 175 px at A4 300 dpi
  for (size_t g = 0; g < found.size(); ++g) {
    const cv::Rect& box = groups[g].box;
    const bool figure_sized = std::min(box.width, box.height) >= figure_side;
    const bool lost = !found[g].ok && (!groups[g].touches_edge || found[g].dotted || figure_sized);
    if (!lost) continue;
    info->refused.push_back(
        {static_cast<int>(g), box.x, box.y, box.width, box.height, reasons[g].substr(name.size() + 2)});
  }
}

Result<std::vector<Figure>> ScanDecoded(const cv::Mat& page, const std::string& name, const ScanOptions& options) {
  cv::Mat darkness;
  cv::Mat ink = internal::BinarizeInk(page, options.ink_hue_deg, &darkness);
  internal::RemovePrintedLines(&ink, darkness);
  std::vector<cv::Rect> borders;
  std::vector<internal::InkGroup> groups = internal::SplitInk(ink, &borders);
  std::vector<std::string> warnings;
  for (const cv::Rect& box : borders) {
    warnings.push_back(name + ": ink along the page's edge " + Place(box, 0, 1) +
                       " is taken for the page's or the scanner's border and not read");
  }
  std::vector<Found> found;
  std::vector<Figure> figures;
  std::string error;
  if (groups.empty()) {
    error = borders.empty() ? name + ": no ink found: the page is empty" : warnings.front() + "; no other ink found";
    if (!borders.empty()) warnings.erase(warnings.begin());
  }
  // Each figure is read or refused on its own: one bad figure on a sheet does not lose the good ones. The page
  // fails only when none reads, with the first figure's reason (a figure inside the page before edge ink).
  std::string first_failure;
  std::vector<std::string> reasons;  // per group read: why it is not a figure, or empty
  for (size_t g = 0; g < groups.size() && error.empty(); ++g) {
    const std::string place = name + ": " + Place(groups[g].box, static_cast<int>(g), static_cast<int>(groups.size()));
    Found fig;
    Figure figure;
    const std::string why = ReadGroup(groups[g], page.size(), place, options, &fig, &figure);
    reasons.push_back(why);
    if (why.empty()) {
      figures.push_back(std::move(figure));
    } else if (groups[g].touches_edge) {
      // Edge ink may be a figure cut off by the page or something that is not a figure: reported, not lost.
      warnings.push_back(why + "; it touches the page's edge and is not read");
    } else {
      warnings.push_back(why + "; it is not read");
      if (first_failure.empty()) first_failure = why;
    }
    found.push_back(std::move(fig));
  }
  if (error.empty() && figures.empty()) {
    if (!first_failure.empty()) {
      error = first_failure;
      warnings.erase(std::find(warnings.begin(), warnings.end(), first_failure + "; it is not read"));
    } else {  // only edge ink that could not be read: that is the page's error
      error = name + ": no figure found; " + warnings.back().substr(name.size() + 2);
      warnings.pop_back();
    }
  }
  if (!options.debug_path.empty()) {
    const std::string written =
        WriteDebug(page, ink, found, options, error.empty() ? "" : error.substr(name.size() + 2));
    if (error.empty()) error = written;
  }
  if (options.warnings) options.warnings->insert(options.warnings->end(), warnings.begin(), warnings.end());
  if (!error.empty()) return Error{error};
  if (options.page_info) RecordLostFigures(groups, found, reasons, page.size(), name, options.page_info);
  return figures;
}

}  // namespace

std::string ScanOptions::Validate() const {
  if (joint_count < 2) return "joint_count must be at least 2";
  if (max_pixels < 1 || max_pixels > kMaxPixelsLimit) {
    return "max_pixels must be from 1 to " + std::to_string(kMaxPixelsLimit);
  }
  return "";
}

Result<double> ParseInkHue(const std::string& text) {
  static const std::map<std::string, double> kNames = {{"red", 0},      {"orange", 30},  {"yellow", 60},
                                                       {"green", 120},  {"cyan", 180},   {"blue", 225},
                                                       {"purple", 275}, {"magenta", 300}};
  const auto named = kNames.find(Lower(text));
  if (named != kNames.end()) return named->second;
  try {
    size_t used = 0;
    const double hue = std::stod(text, &used);
    if (used == text.size() && hue >= 0 && hue <= 360) return hue;
  } catch (const std::exception&) {
  }
  return Error{"--ink '" + text +
               "': expected red, orange, yellow, green, cyan, blue, purple, magenta or a hue "
               "in degrees 0-360"};
}

bool IsImagePath(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" || ext == ".bmp";
}

namespace {

// What OpenCV said, as a person can read it: its message names its own source file and assertion, two lines.
std::string OpenCvFailure(const std::string& name, const char* stage, const cv::Exception& e) {
  std::string where = e.func.empty() ? std::string() : " in `" + e.func + "`";
  for (char& c : where) c = c == '\n' || c == '\r' ? ' ' : c;
  return name + ": cannot " + stage + " the image (OpenCV failed" + where + "; please report it with the image)";
}

Result<std::vector<Figure>> ScanBytes(const std::string& bytes, const std::string& name, const ScanOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return Error{name + ": " + why};
  if (bytes.empty()) return Error{name + ": the file is empty"};
  if (bytes.size() > static_cast<size_t>(MaxFileBytes(options))) return Error{name + ": the file is too large"};
  // Everything the decoder would allocate for is checked from the header first; only the four formats are read.
  const internal::ImageHeader header = internal::ReadImageHeader(bytes);
  if (header.format == internal::ImageFormat::kUnknown) {
    return Error{name + ": not a readable PNG, JPEG, TIFF or BMP image"};
  }
  if (!header.malformed.empty()) return Error{name + ": " + header.malformed};
  const auto over = [&](std::uint64_t width, std::uint64_t height) {
    const bool fits = height == 0 || width <= UINT64_MAX / height;
    return Error{name + ": the image is " + std::to_string(width) + " × " + std::to_string(height) +
                 (fits ? " = " + std::to_string(width * height) : std::string()) + " pixels, over the limit of " +
                 std::to_string(options.max_pixels) +
                 (options.max_pixels_setting.empty() ? "" : "; " + options.max_pixels_setting + " raises it")};
  };
  const auto small = [&](std::uint64_t width, std::uint64_t height) {
    return Error{name + ": the image is " + std::to_string(width) + " × " + std::to_string(height) +
                 " pixels; a page must be at least " + std::to_string(kMinPageSide) + " pixels on each side"};
  };
  // Compared without multiplying: sides up to 2^64 (BigTIFF) would overflow.
  const auto limit = static_cast<std::uint64_t>(options.max_pixels);
  if (header.width > 0 && (header.width > limit || header.height > limit / header.width)) {
    return over(header.width, header.height);
  }
  if (header.truncated) return Error{name + ": the image file is truncated"};
  if (header.width == 0 || header.height == 0) return Error{name + ": the image header gives no width and height"};
  if (header.width < kMinPageSide || header.height < kMinPageSide) return small(header.width, header.height);
  cv::Mat page;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    page = cv::imdecode(raw, cv::IMREAD_COLOR);  // applies the EXIF orientation
  } catch (const cv::Exception& e) {
    return Error{OpenCvFailure(name, "decode", e)};
  }
  if (page.empty()) return Error{name + ": not a readable PNG, JPEG, TIFF or BMP image (the decoder failed)"};
  if (std::int64_t{page.cols} * page.rows > options.max_pixels)
    return over(page.cols, page.rows);  // never, by the header
  // A TIFF's first page, the one decoded, may be smaller than its largest.
  if (page.cols < kMinPageSide || page.rows < kMinPageSide) return small(page.cols, page.rows);
  try {
    std::optional<internal::PageQuad> quad;
    if (options.rectify) quad = internal::FindPage(page);
    if (quad) page = internal::RectifyPage(page, *quad);
    if (options.page_info) {
      *options.page_info = {page.cols, page.rows, quad.has_value(), {}, {}};
      for (int k = 0; quad && k < 4; ++k) {
        options.page_info->corners_px[k][0] = quad->corners[k].x;
        options.page_info->corners_px[k][1] = quad->corners[k].y;
      }
    }
    return ScanDecoded(page, name, options);
  } catch (const cv::Exception& e) {
    return Error{OpenCvFailure(name, "process", e)};
  }
}

}  // namespace

Result<std::vector<Figure>> ScanImageBytes(const std::string& bytes, const std::string& name,
                                           const ScanOptions& options) {
  // Nothing OpenCV throws leaves the library: every failure is one line naming the page.
  try {
    return ScanBytes(bytes, name, options);
  } catch (const cv::Exception& e) {
    return Error{OpenCvFailure(name, "read", e)};
  } catch (const std::bad_alloc&) {
    return Error{name + ": not enough memory to read the image"};
  }
}

Result<std::vector<Figure>> ScanImageFile(const std::string& path, const ScanOptions& options) {
  // The stated limit (docs/limits.md), or less when the pixel limit says no page can need that many bytes. Devices
  // and pipes are refused unread (keysketch/io/read_file.h).
  const std::int64_t limit = std::min<std::int64_t>(io::kMaxImageFileBytes, MaxFileBytes(options));
  Result<std::string> bytes = io::ReadFileBounded(path, limit);
  if (!bytes) return Error{bytes.error()};
  return ScanImageBytes(*bytes, path, options);
}

}  // namespace keysketch::scan
