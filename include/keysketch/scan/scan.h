// Reading scanned and photographed stick figures (Davis et al. 2003, section 4, "Extract joint locations"): the
// figure is drawn with thick dots at the joints and thin lines between them. The page is flattened and
// thresholded, the dots are found by thresholding the ink's distance transform until the number of regions equals
// the template's joint count (the same answer as eroding step by step), and two joints are joined when the band
// between them is one connected piece of ink. A figure drawn without dots is read from its thinned lines (joints
// where they end, branch and bend clearly; a round loop is the head) when a template is given. No OpenCV type
// appears here; the library links it privately.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::scan {
namespace internal {
struct PreparedPage;
}

// A figure on a page that could not be read, while others on it were.
struct RefusedFigure {
  int position = 0;                         // its place among all the page's figures in reading order, from 0
  int x = 0, y = 0, width = 0, height = 0;  // its box, page pixels (the rectified page's when rectified)
  std::string reason;  // in a person's words, without the page's name: "figure 3 of 4 (x ...): ..."
};

// The page as read: its size, and when it was a photo taken at an angle, the page's corners in the photo.
struct ScanPageInfo {
  int width_px = 0, height_px = 0;  // the page the joints are in: the rectified page when rectified
  bool rectified = false;
  double corners_px[4][2] = {};  // when rectified: top-left, top-right, bottom-right, bottom-left, photo pixels
  // The figures not read (each also a warning) when the page's other figures were: each refused inside the page,
  // and each at its edge (cut off by it) drawn with dots for at least half the joints or at least 5% of the page's
  // longer side across both ways. Other ink at the edge (a border, a sliver of the table round a photographed
  // page) is only a warning.
  std::vector<RefusedFigure> refused;
  // Each figure returned: its place among the page's figures (as RefusedFigure::position), and how many figures
  // the page holds, read or refused ("figure 3 of 6" in the warnings; ink at the edge that is no figure is not one).
  std::vector<int> positions;
  int places = 0;
};

// Pages with a side shorter than this are refused: none can hold a figure, and OpenCV's reductions fail on them.
inline constexpr int kMinPageSide = 16;
// The largest pixel limit a caller may set: OpenCV's decoders refuse more (OPENCV_IO_MAX_IMAGE_PIXELS, 2^30 by
// default), and the reader's pixel indices stay within int.
inline constexpr std::int64_t kMaxPixelsLimit = std::int64_t{1} << 30;
// An A3 page at 600 dpi (7016 × 9933 = 69.7 MP) reads by default; its peak memory is 3.4–6.3 times the decoded
// page (docs/limits.md).
inline constexpr std::int64_t kDefaultMaxPixels = 100'000'000;

struct ScanOptions {
  // Joints every figure must have (the template's joint_count()). Required, ≥ 2.
  int joint_count = 0;
  // The template's name, for messages ("template `human` has 15").
  std::string template_name = "the template";
  // Read only ink of this hue, degrees on the HSV circle (0 red, 120 green, 240 blue); none: dark ink of any hue.
  std::optional<double> ink_hue_deg;
  // Pages with more pixels than this are refused before any processing (width × height); 1 to kMaxPixelsLimit.
  std::int64_t max_pixels = kDefaultMaxPixels;
  // How the user sets max_pixels (`--max-pixels` for keysketch), named in the message refusing a page over it.
  std::string max_pixels_setting;
  // When set, a picture of what was found (ink, joints, bones, labels) is written here as PNG, also on failure.
  std::string debug_path;
  // The template the figures are read for (its joint count is joint_count's). When set, a figure whose tree is
  // not the template's is refused, saying where it differs; a figure drawn without dots is read from its lines
  // against it (docs/scanning.md, step 6); and the debug picture names each joint by its label.
  const Skeleton* label_with = nullptr;
  // Find the page in a photo taken at an angle (a bright quadrilateral on a darker surround, wholly inside the
  // photo) and map it to its rectangle before reading; the joints are then in the rectified page's pixels.
  bool rectify = true;
  // When set, filled with the page's size and whether (and from where) it was rectified.
  ScanPageInfo* page_info = nullptr;
  // When set, one line is appended here for each piece of ink that was not read without failing the page: ink
  // along the page's edge taken for its border, and a figure touching the edge that could not be read.
  std::vector<std::string>* warnings = nullptr;

  // Empty when the options are usable, else why not.
  std::string Validate() const;
};

// Parses an ink hue for --ink: a name (red, orange, yellow, green, cyan, blue, purple, magenta) or degrees.
Result<double> ParseInkHue(const std::string& text);

// Reads every stick figure on a page image (PNG, JPEG, TIFF, BMP; JPEG EXIF orientation honoured).
// Returns the figures in reading order (rows top to bottom, left to right in a row), each with joints in the
// image's pixels (x right, y down, after EXIF rotation) and bones, checked by ValidateFigure. Fails with a message
// naming `path`: unreadable or truncated file, over max_pixels (checked from the header, before decoding), empty
// page, a figure in several pieces, or "found 13 joint regions, template has 15". A figure touching the page's
// edge is read like any other; when it cannot be, that is a warning (options.warnings) and the page's other
// figures are still returned — or the error, when the page holds no other figure.
Result<std::vector<Figure>> ScanImageFile(const std::string& path, const ScanOptions& options);

// As ScanImageFile for an encoded image held in memory; `name` stands for the file in messages.
Result<std::vector<Figure>> ScanImageBytes(const std::string& bytes, const std::string& name,
                                           const ScanOptions& options);

// A page image opened once and read for one template after another, as `--template auto` tries each in turn.
// Reading the file, decoding, finding the page in a photo, binarizing, taking out printed ruling, splitting the ink
// into figures, closing gaps and the ink's depth do not depend on the template: they are done for the first Read
// and kept. The page's decoded image and ink stay in memory while the Page lives.
class Page {
 public:
  static Page FromFile(std::string path);
  // An encoded image held in memory; `name` stands for the file in messages.
  static Page FromBytes(std::string bytes, std::string name);
  Page(Page&&) noexcept;
  Page& operator=(Page&&) noexcept;
  ~Page();

  // As ScanImageFile with `options`. The work kept is for the first Read's page options (ink_hue_deg, max_pixels,
  // max_pixels_setting, rectify); a Read with other page options starts afresh.
  Result<std::vector<Figure>> Read(const ScanOptions& options);

 private:
  explicit Page(std::unique_ptr<internal::PreparedPage> prepared);
  std::unique_ptr<internal::PreparedPage> prepared_;
};

// True when the path's extension is one ScanImageFile reads (.png .jpg .jpeg .tif .tiff .bmp, any case).
bool IsImagePath(const std::string& path);

}  // namespace keysketch::scan
