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

// Whether a group not read is a figure lost: refused inside the page, or at its edge drawn with dots or as wide and
// tall as a figure (cut off by it). Other ink at the edge (a sliver of the table round a photographed page) is no
// figure.
bool IsLostFigure(const internal::GroupReading& read, cv::Size page) {
  const int figure_side = std::max(page.width, page.height) / 20;  // 175 px at A4 300 dpi
  const cv::Rect& box = read.group.box;
  return !read.group.touches_edge || read.fig.dotted || std::min(box.width, box.height) >= figure_side;
}

}  // namespace

namespace internal {

// What every template's reading of a page shares.
struct PageWork {
  std::string error;   // the page cannot be read: the same for every template
  int pages = 1;       // a TIFF's: only the first is read
  std::string damage;  // the decoder's word that the data is damaged in places, or empty
  cv::Mat page, ink;   // the page decoded (and rectified), and its ink after printed lines are taken out
  ScanPageInfo info;   // its size and rectification, without the refused figures
  std::vector<cv::Rect> borders;
  std::vector<PreparedGroup> groups;
};

// A page as scan::Page keeps it: where it comes from, and its work for the page options it was prepared for.
struct PreparedPage {
  std::string path;   // the file, when read from one
  std::string bytes;  // the encoded image, when held in memory
  std::string name;   // for messages
  std::optional<ScanOptions> prepared_for;
  PageWork work;
};

}  // namespace internal

namespace {

bool SamePageOptions(const ScanOptions& a, const ScanOptions& b) {
  return a.ink_hue_deg == b.ink_hue_deg && a.max_pixels == b.max_pixels &&
         a.max_pixels_setting == b.max_pixels_setting && a.rectify == b.rectify;
}

// The figures of the prepared page for `options`' template.
Result<std::vector<Figure>> ReadPrepared(internal::PreparedPage* prepared, const ScanOptions& options) {
  const cv::Mat& page = prepared->work.page;
  const std::string& name = prepared->name;
  const std::vector<cv::Rect>& borders = prepared->work.borders;
  if (options.page_info) *options.page_info = prepared->work.info;
  std::vector<internal::GroupReading> groups = internal::ReadGroups(&prepared->work.groups, page.size(), options);
  std::vector<std::string> warnings;
  for (const cv::Rect& box : borders) {
    warnings.push_back(name + ": ink along the page's edge " + Place(box, 0, 1) +
                       " is taken for the page's or the scanner's border and not read");
  }
  std::vector<Found> found;
  std::vector<Figure> figures;
  std::vector<int> positions;
  std::string error;
  if (groups.empty()) {
    // Ink is what is darker than the paper around it: a page dark all over (a lens cap on, a negative) holds no
    // paper to find it against, and is not an empty page.
    const cv::Scalar mean = cv::mean(page);
    const double brightness = (mean[0] + mean[1] + mean[2]) / 3;
    const std::string nothing = brightness < 64 ? name + ": no paper found: the image is dark all over (brightness " +
                                                      std::to_string(static_cast<int>(std::lround(brightness))) +
                                                      " of 255); a page is light paper with dark ink on it"
                                                : name + ": no ink found: the page is empty";
    error = borders.empty() ? nothing : warnings.front() + "; no other ink found";
    if (!borders.empty()) warnings.erase(warnings.begin());
  }
  // Each figure is read or refused on its own: one bad figure on a sheet does not lose the good ones. The page
  // fails only when none reads, with the first figure's reason (a figure inside the page before edge ink). The
  // figures are numbered in reading order, "figure 3 of 6", read or not; ink at the edge that is no figure is not.
  std::vector<bool> is_figure(groups.size());
  int figure_count = 0;
  for (size_t g = 0; g < groups.size(); ++g) {
    is_figure[g] = groups[g].why.empty() || IsLostFigure(groups[g], page.size());
    figure_count += is_figure[g] ? 1 : 0;
  }
  std::vector<RefusedFigure> refused;
  std::string first_failure;
  for (size_t g = 0, number = 0; g < groups.size() && error.empty(); ++g) {
    internal::GroupReading& read = groups[g];
    const cv::Rect& box = read.group.box;
    const int k = is_figure[g] ? static_cast<int>(number++) : -1;
    const std::string place = is_figure[g] ? Place(box, k, figure_count) : "ink at the page's edge " + Place(box, 0, 1);
    if (read.why.empty()) {
      figures.push_back(std::move(read.figure));
      positions.push_back(k);
    } else {
      const std::string why = name + ": " + place + ": " + read.why;
      if (is_figure[g]) refused.push_back({k, box.x, box.y, box.width, box.height, place + ": " + read.why});
      if (!is_figure[g]) {
        warnings.push_back(why + "; it is not read");
      } else if (read.group.touches_edge) {
        // Edge ink may be a figure cut off by the page or something that is not a figure: reported, not lost.
        warnings.push_back(why + "; it touches the page's edge and is not read");
      } else {
        warnings.push_back(why + "; it is not read");
        if (first_failure.empty()) first_failure = why;
      }
    }
    read.fig.number = k;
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
        WriteDebug(page, prepared->work.ink, found, options, error.empty() ? "" : error.substr(name.size() + 2));
    if (error.empty()) error = written;
  }
  // What the file itself leaves out: a warning first when the page reads, else part of its reason.
  const auto about_the_file = [&](const std::string& note, const std::string& advice) {
    if (error.empty()) {
      warnings.insert(warnings.begin(), name + ": " + note + advice);
    } else {
      error += " (" + note + ")";
    }
  };
  // A damaged JPEG decodes with grey where its data was lost: what is read there may be wrong or missing.
  if (const std::string& damage = prepared->work.damage; !damage.empty()) {
    about_the_file("the image's data is damaged in places (" + damage + "), shown grey there",
                   "; check the figures read against the page");
  }
  if (const int pages = prepared->work.pages; pages > 1) {
    about_the_file("the TIFF file holds " + std::to_string(pages) + " pages; only the first is read",
                   " (save each page as an image of its own)");
  }
  if (options.warnings) options.warnings->insert(options.warnings->end(), warnings.begin(), warnings.end());
  if (!error.empty()) return Error{error};
  if (options.page_info) {
    options.page_info->refused = std::move(refused);
    options.page_info->positions = std::move(positions);
    options.page_info->places = figure_count;
  }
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

// The page in `bytes` decoded (and rectified when a photo at an angle) into `prepared`; empty, or why it cannot be
// read.
std::string Decode(std::string_view bytes, const ScanOptions& options, internal::PreparedPage* prepared) {
  const std::string& name = prepared->name;
  if (bytes.empty()) return name + ": the file is empty";
  if (bytes.size() > static_cast<size_t>(MaxFileBytes(options))) return name + ": the file is too large";
  // Everything the decoder would allocate for is checked from the header first; only the four formats are read.
  const internal::ImageHeader header = internal::ReadImageHeader(bytes);
  if (header.format == internal::ImageFormat::kUnknown) return name + ": not a readable PNG, JPEG, TIFF or BMP image";
  if (!header.malformed.empty()) return name + ": " + header.malformed;
  const auto over = [&](std::uint64_t width, std::uint64_t height) {
    const bool fits = height == 0 || width <= UINT64_MAX / height;
    return name + ": the image is " + std::to_string(width) + " × " + std::to_string(height) +
           (fits ? " = " + std::to_string(width * height) : std::string()) + " pixels, over the limit of " +
           std::to_string(options.max_pixels) +
           (options.max_pixels_setting.empty() ? "" : "; " + options.max_pixels_setting + " raises it");
  };
  const auto small = [&](std::uint64_t width, std::uint64_t height) {
    return name + ": the image is " + std::to_string(width) + " × " + std::to_string(height) +
           " pixels; a page must be at least " + std::to_string(kMinPageSide) + " pixels on each side";
  };
  // Compared without multiplying: sides up to 2^64 (BigTIFF) would overflow.
  const auto limit = static_cast<std::uint64_t>(options.max_pixels);
  if (header.width > 0 && (header.width > limit || header.height > limit / header.width)) {
    return over(header.width, header.height);
  }
  if (header.truncated) return name + ": the image file is truncated";
  if (header.width == 0 || header.height == 0) return name + ": the image header gives no width and height";
  if (header.width < kMinPageSide || header.height < kMinPageSide) return small(header.width, header.height);
  cv::Mat page;
  try {
    Result<cv::Mat> decoded = internal::DecodeImage(bytes, header.format, &prepared->work.damage);
    if (!decoded) return name + ": " + decoded.error();
    page = std::move(*decoded);
  } catch (const cv::Exception& e) {
    return OpenCvFailure(name, "decode", e);
  }
  if (page.empty()) return name + ": not a readable PNG, JPEG, TIFF or BMP image (the decoder failed)";
  if (std::int64_t{page.cols} * page.rows > options.max_pixels)
    return over(page.cols, page.rows);  // never, by the header
  // A TIFF's first page, the one decoded, may be smaller than its largest.
  const std::string pages = std::to_string(header.pages);
  if (page.cols < kMinPageSide || page.rows < kMinPageSide) {
    return small(page.cols, page.rows) + (header.pages > 1 ? " (its first of " + pages + " pages, the one read)" : "");
  }
  prepared->work.pages = header.pages;
  try {
    std::optional<internal::PageQuad> quad;
    if (options.rectify) quad = internal::FindPage(page);
    if (quad) page = internal::RectifyPage(page, *quad);
    prepared->work.info = {};
    prepared->work.info.width_px = page.cols;
    prepared->work.info.height_px = page.rows;
    prepared->work.info.rectified = quad.has_value();
    for (int k = 0; quad && k < 4; ++k) {
      prepared->work.info.corners_px[k][0] = quad->corners[k].x;
      prepared->work.info.corners_px[k][1] = quad->corners[k].y;
    }
  } catch (const cv::Exception& e) {
    return OpenCvFailure(name, "process", e);
  }
  prepared->work.page = std::move(page);
  return "";
}

// What every template's reading of the page shares, into `prepared`: the page decoded, its ink without printed
// lines, and the ink split into groups with their gaps closed. Empty, or why the page cannot be read.
std::string Prepare(std::string_view bytes, const ScanOptions& options, internal::PreparedPage* prepared) {
  if (std::string why = Decode(bytes, options, prepared); !why.empty()) return why;
  try {
    cv::Mat darkness;
    prepared->work.ink = internal::BinarizeInk(prepared->work.page, options.ink_hue_deg, &darkness);
    internal::RemovePrintedLines(&prepared->work.ink, darkness);
    std::vector<internal::InkGroup> split = internal::SplitInk(prepared->work.ink, &prepared->work.borders);
    for (internal::InkGroup& g : split) g.darkness = darkness(g.box);
    prepared->work.groups = internal::PrepareGroups(std::move(split));
  } catch (const cv::Exception& e) {
    return OpenCvFailure(prepared->name, "process", e);
  }
  return "";
}

// `prepared` read for `options`, prepared first unless it was for the same page options; `bytes` are its encoded
// image when it is not read from a file.
Result<std::vector<Figure>> PrepareAndRead(internal::PreparedPage* prepared, std::string_view bytes,
                                           const ScanOptions& options) {
  const std::string& name = prepared->name;
  if (const std::string why = options.Validate(); !why.empty()) return Error{name + ": " + why};
  // Nothing OpenCV throws leaves the library: every failure is one line naming the page.
  try {
    if (!prepared->prepared_for || !SamePageOptions(*prepared->prepared_for, options)) {
      prepared->prepared_for.reset();
      prepared->work = {};
      const std::string& path = prepared->path;
      Result<std::string> file = std::string();
      if (!path.empty()) {
        // The stated limit (docs/limits.md), or less when the pixel limit says no page can need that many bytes.
        // Devices and pipes are refused unread (keysketch/io/read_file.h).
        file = io::ReadFileBounded(path, std::min<std::int64_t>(kMaxImageFileBytes, MaxFileBytes(options)));
        if (file) bytes = *file;
      }
      prepared->work.error = file ? Prepare(bytes, options, prepared) : file.error();
      prepared->prepared_for = options;
    }
    if (!prepared->work.error.empty()) return Error{prepared->work.error};
    return ReadPrepared(prepared, options);
  } catch (const cv::Exception& e) {
    return Error{OpenCvFailure(name, "read", e)};
  } catch (const std::bad_alloc&) {
    return Error{name + ": not enough memory to read the image"};
  }
}

}  // namespace

Page::Page(std::unique_ptr<internal::PreparedPage> prepared) : prepared_(std::move(prepared)) {}
Page::Page(Page&&) noexcept = default;
Page& Page::operator=(Page&&) noexcept = default;
Page::~Page() = default;

Page Page::FromFile(std::string path) {
  auto prepared = std::make_unique<internal::PreparedPage>();
  prepared->name = path;
  prepared->path = std::move(path);
  return Page(std::move(prepared));
}

Page Page::FromBytes(std::string bytes, std::string name) {
  auto prepared = std::make_unique<internal::PreparedPage>();
  prepared->bytes = std::move(bytes);
  prepared->name = std::move(name);
  return Page(std::move(prepared));
}

Result<std::vector<Figure>> Page::Read(const ScanOptions& options) {
  return PrepareAndRead(prepared_.get(), prepared_->bytes, options);
}

Result<std::vector<Figure>> ScanImageBytes(const std::string& bytes, const std::string& name,
                                           const ScanOptions& options) {
  internal::PreparedPage prepared;  // the bytes are the caller's: read in place, not copied
  prepared.name = name;
  return PrepareAndRead(&prepared, bytes, options);
}

Result<std::vector<Figure>> ScanImageFile(const std::string& path, const ScanOptions& options) {
  return Page::FromFile(path).Read(options);
}

}  // namespace keysketch::scan
