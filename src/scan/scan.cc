// Page image → figures: load and check the file, binarize, split into figures, find joints and bones.
#include "keysketch/scan/scan.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "keysketch/io/limits.h"  // constants only
#include "keysketch/label/labeling.h"
#include "scan_internal.h"

namespace keysketch::scan {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A file cut short: JPEG without its end-of-image marker after the last scan, PNG without IEND.
bool LooksTruncated(const std::string& bytes) {
  auto starts = [&](const char* magic, size_t n) { return bytes.size() >= n && bytes.compare(0, n, magic, n) == 0; };
  if (starts("\xFF\xD8\xFF", 3)) {
    const size_t eoi = bytes.rfind("\xFF\xD9");
    const size_t sos = bytes.rfind("\xFF\xDA");
    return eoi == std::string::npos || sos == std::string::npos || eoi < sos;
  }
  if (starts("\x89PNG\r\n\x1A\n", 8)) return bytes.find("IEND", bytes.size() >= 64 ? bytes.size() - 64 : 0) == std::string::npos;
  return false;
}

// Width × height from a PNG's header without decoding, so an oversized page is refused cheaply; 0 when unknown.
// Unsigned 64 bits: two 32-bit sides always fit; a signed product overflowed (UBSan; fuzz/regressions/scan_image).
std::uint64_t PngPixels(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1A\n", 8) != 0) return 0;
  auto be32 = [&](size_t at) {
    return (std::uint64_t{static_cast<unsigned char>(bytes[at])} << 24) |
           (std::uint64_t{static_cast<unsigned char>(bytes[at + 1])} << 16) |
           (std::uint64_t{static_cast<unsigned char>(bytes[at + 2])} << 8) | static_cast<unsigned char>(bytes[at + 3]);
  };
  return be32(16) * be32(20);
}

std::string Place(const cv::Rect& box, int index, int total) {
  std::ostringstream s;
  if (total > 1) s << "figure " << index + 1 << " of " << total << " ";
  s << "(x " << box.x << "–" << box.x + box.width << ", y " << box.y << "–" << box.y + box.height << " px)";
  return s.str();
}

struct Found {
  cv::Rect box;
  std::vector<cv::Point2d> joints;  // page pixels
  std::vector<std::pair<int, int>> bones;
  bool ok = false;
};

void WriteDebug(const cv::Mat& page, const cv::Mat& ink, const std::vector<Found>& found, const ScanOptions& options,
                const std::string& message) {
  cv::Mat picture = page.clone();
  picture.setTo(cv::Scalar(150, 200, 150), ink);  // the ink that was read, in pale green
  const double unit = std::max(1.0, std::max(page.cols, page.rows) / 1000.0);
  const int thick = std::max(1, static_cast<int>(std::lround(unit * 1.5)));
  for (size_t f = 0; f < found.size(); ++f) {
    const Found& fig = found[f];
    const cv::Scalar colour = fig.ok ? cv::Scalar(200, 60, 0) : cv::Scalar(0, 0, 230);
    cv::rectangle(picture, fig.box, colour, thick);
    cv::putText(picture, std::to_string(f + 1), fig.box.tl() + cv::Point(0, -static_cast<int>(4 * unit)),
                cv::FONT_HERSHEY_SIMPLEX, 0.8 * unit, colour, thick);
    for (const auto& [a, b] : fig.bones) cv::line(picture, fig.joints[a], fig.joints[b], colour, thick, cv::LINE_AA);
    std::vector<std::string> names(fig.joints.size());
    if (fig.ok && options.label_with) {
      Figure figure;
      for (const cv::Point2d& p : fig.joints) figure.joints_px.emplace_back(p.x, p.y);
      figure.bones = fig.bones;
      if (ValidateFigure(figure, "").ok()) {
        Result<std::vector<Labeling>> labelings = EnumerateLabelings(*options.label_with, figure, "");
        if (labelings) {
          const Labeling& l = (*labelings)[ChooseLabeling(*options.label_with, figure, *labelings, nullptr)];
          for (size_t j = 0; j < names.size(); ++j) names[j] = options.label_with->joint_names[l[j]];
        }
      }
    }
    for (size_t j = 0; j < fig.joints.size(); ++j) {
      cv::circle(picture, fig.joints[j], static_cast<int>(4 * unit), cv::Scalar(0, 0, 230), cv::FILLED, cv::LINE_AA);
      const std::string text = names[j].empty() ? std::to_string(j) : names[j];
      cv::putText(picture, text, fig.joints[j] + cv::Point2d(6 * unit, -3 * unit), cv::FONT_HERSHEY_SIMPLEX,
                  0.45 * unit, cv::Scalar(120, 0, 120), std::max(1, thick / 2), cv::LINE_AA);
    }
  }
  if (!message.empty()) {
    cv::putText(picture, message, cv::Point(static_cast<int>(10 * unit), static_cast<int>(25 * unit)),
                cv::FONT_HERSHEY_SIMPLEX, 0.6 * unit, cv::Scalar(0, 0, 230), thick, cv::LINE_AA);
  }
  cv::imwrite(options.debug_path, picture);
}

Result<std::vector<Figure>> ScanDecoded(const cv::Mat& page, const std::string& name, const ScanOptions& options) {
  const cv::Mat ink = internal::BinarizeInk(page, options.ink_hue_deg);
  std::vector<internal::InkGroup> groups = internal::SplitInk(ink);
  std::vector<Found> found;
  std::vector<Figure> figures;
  std::string error;
  if (groups.empty()) error = name + ": no ink found: the page is empty";
  for (size_t g = 0; g < groups.size() && error.empty(); ++g) {
    const internal::InkGroup& group = groups[g];
    const std::string place = name + ": " + Place(group.box, static_cast<int>(g), static_cast<int>(groups.size()));
    Found fig;
    fig.box = group.box;
    const internal::JointRegions regions = internal::FindJointsByDistance(group.ink, options.joint_count);
    for (const cv::Point2d& c : regions.centres_px) fig.joints.push_back(c + cv::Point2d(group.box.tl()));
    if (group.pieces > 1) {
      error = place + ": the figure is in " + std::to_string(group.pieces) +
              " pieces of ink; every bone must be one unbroken line";
    } else if (!regions.ok) {
      error = place + ": found " + std::to_string(regions.count) + " joint regions, template `" +
              options.template_name + "` has " + std::to_string(options.joint_count);
    } else {
      fig.bones = internal::FindBones(group.ink, regions.centres_px, std::max(3.0, regions.threshold_px));
      Figure figure;
      for (const cv::Point2d& p : fig.joints) figure.joints_px.emplace_back(p.x, p.y);
      figure.bones = fig.bones;
      if (figure.bones.size() + 1 != figure.joints_px.size()) {
        error = place + ": the bones found (" + std::to_string(figure.bones.size()) + ") do not join all " +
                std::to_string(figure.joints_px.size()) + " joints into one figure";
      } else if (Status valid = ValidateFigure(figure, place); !valid) {
        error = valid.error();
      } else {
        fig.ok = true;
        figures.push_back(std::move(figure));
      }
    }
    found.push_back(std::move(fig));
  }
  if (!options.debug_path.empty()) WriteDebug(page, ink, found, options, error.empty() ? "" : error.substr(name.size() + 2));
  if (!error.empty()) return Error{error};
  return figures;
}

}  // namespace

std::string ScanOptions::Validate() const {
  if (joint_count < 2) return "joint_count must be at least 2";
  if (max_pixels < 1) return "max_pixels must be positive";
  return "";
}

Result<double> ParseInkHue(const std::string& text) {
  static const std::map<std::string, double> kNames = {{"red", 0},    {"orange", 30}, {"yellow", 60},
                                                      {"green", 120}, {"cyan", 180},  {"blue", 225},
                                                      {"purple", 275}, {"magenta", 300}};
  const auto named = kNames.find(Lower(text));
  if (named != kNames.end()) return named->second;
  try {
    size_t used = 0;
    const double hue = std::stod(text, &used);
    if (used == text.size() && hue >= 0 && hue <= 360) return hue;
  } catch (const std::exception&) {
  }
  return Error{"--ink '" + text + "': expected red, orange, yellow, green, cyan, blue, purple, magenta or a hue "
               "in degrees 0-360"};
}

bool IsImagePath(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" || ext == ".bmp";
}

Result<std::vector<Figure>> ScanImageBytes(const std::string& bytes, const std::string& name,
                                           const ScanOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return Error{name + ": " + why};
  if (bytes.empty()) return Error{name + ": the file is empty"};
  if (LooksTruncated(bytes)) return Error{name + ": the image file is truncated"};
  const std::uint64_t header_pixels = PngPixels(bytes);
  if (header_pixels > static_cast<std::uint64_t>(options.max_pixels)) {
    return Error{name + ": the image has " + std::to_string(header_pixels) + " pixels, over the limit of " +
                 std::to_string(options.max_pixels)};
  }
  cv::Mat page;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    page = cv::imdecode(raw, cv::IMREAD_COLOR);  // applies the EXIF orientation
  } catch (const cv::Exception& e) {
    return Error{name + ": cannot decode the image (" + e.msg + ")"};
  }
  if (page.empty()) return Error{name + ": not a readable PNG, JPEG, TIFF or BMP image"};
  const std::int64_t pixels = std::int64_t{page.cols} * page.rows;
  if (pixels > options.max_pixels) {
    return Error{name + ": the image has " + std::to_string(pixels) + " pixels, over the limit of " +
                 std::to_string(options.max_pixels)};
  }
  try {
    return ScanDecoded(page, name, options);
  } catch (const cv::Exception& e) {
    return Error{name + ": cannot process the image (" + e.msg + ")"};
  }
}

Result<std::vector<Figure>> ScanImageFile(const std::string& path, const ScanOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Error{path + ": is a folder, not a file"};
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > static_cast<std::uintmax_t>(io::kMaxImageFileBytes)) {
    return Error{path + ": the file is " + std::to_string(size) + " bytes; at most " +
                 std::to_string(io::kMaxImageFileBytes) + " are read"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the file"};
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return ScanImageBytes(bytes.str(), path, options);
}

}  // namespace keysketch::scan
