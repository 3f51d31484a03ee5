// Page image → figures: load and check the file, binarize, split into figures, find joints and bones.
#include "keysketch/scan/scan.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "keysketch/core/limits.h"   // constants only
#include "keysketch/io/read_file.h"  // the bounded reader alone (keysketch_read_file)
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
  const Result<std::string> png =
      internal::DebugPicturePng(page, ink, found, JointNames(found, options.label_with), message);
  if (!png) return options.debug_path + ": cannot draw the debug picture: " + png.error();
  std::ofstream out(options.debug_path, std::ios::binary | std::ios::trunc);
  if (!(out << *png) || !out.flush()) return options.debug_path + ": cannot write the debug picture";
  return "";
}

// The figures lost into `info`: each one refused inside the page, and each at its edge drawn with dots or as wide
// and tall as a figure (cut off by it). Other ink at the edge (a sliver of the table round a photographed page) is
// no figure. `reasons` are per group, each beginning with the page's `name`.
void RecordLostFigures(const std::vector<internal::GroupReading>& groups, const std::vector<Found>& found,
                       const std::vector<std::string>& reasons, cv::Size page, const std::string& name,
                       ScanPageInfo* info) {
  const int figure_side = std::max(page.width, page.height) / 20;  // 175 px at A4 300 dpi
  for (size_t g = 0; g < found.size(); ++g) {
    const cv::Rect& box = groups[g].group.box;
    const bool figure_sized = std::min(box.width, box.height) >= figure_side;
    const bool lost = !found[g].ok && (!groups[g].group.touches_edge || found[g].dotted || figure_sized);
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
  std::vector<internal::InkGroup> split = internal::SplitInk(ink, &borders);
  for (internal::InkGroup& g : split) g.darkness = darkness(g.box);
  std::vector<internal::GroupReading> groups = internal::ReadGroups(std::move(split), page.size(), options);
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
    internal::GroupReading& read = groups[g];
    const std::string place = name + ": " + Place(read.group.box, static_cast<int>(g), static_cast<int>(groups.size()));
    const std::string why = read.why.empty() ? "" : place + ": " + read.why;
    reasons.push_back(why);
    if (why.empty()) {
      figures.push_back(std::move(read.figure));
    } else if (read.group.touches_edge) {
      // Edge ink may be a figure cut off by the page or something that is not a figure: reported, not lost.
      warnings.push_back(why + "; it touches the page's edge and is not read");
    } else {
      warnings.push_back(why + "; it is not read");
      if (first_failure.empty()) first_failure = why;
    }
    found.push_back(std::move(read.fig));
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
    Result<cv::Mat> decoded = internal::DecodeImage(bytes, header.format);
    if (!decoded) return Error{name + ": " + decoded.error()};
    page = std::move(*decoded);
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
  const std::int64_t limit = std::min<std::int64_t>(kMaxImageFileBytes, MaxFileBytes(options));
  Result<std::string> bytes = io::ReadFileBounded(path, limit);
  if (!bytes) return Error{bytes.error()};
  return ScanImageBytes(*bytes, path, options);
}

}  // namespace keysketch::scan
