// The scan reader's own stages on any page, encoded losslessly and read as a page image. Fuzzing pixels rather than
// compressed bytes reaches binarizing, splitting, joints and bones far more often. Two kinds of page:
// - small (first byte 0..254): the first two bytes are the width and height (8..262 px and 8..263 px), the rest the
//   pixels' blue, green and red, row by row (repeated to fill the page);
// - large (first byte 255): the next four bytes give the width (1000..8000 px), the height (64..1084 px) and the
//   joint count, the rest strokes of six bytes drawn black on white — from (x, y) to (x, y) as fractions of the page, a width, and a
//   dot at each end when the last byte is odd. Ink thousands of pixels wide is what small pages never have, and
//   where OpenCV 4.6's distance transform errs (past column 4096).
// With 15 or 11 joints the page is read against `human` or `stick`, so figures without dots are read too.
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "scan_fuzz_support.h"

namespace {

constexpr size_t kMaxStrokes = 24;  // a figure's worth: more only slows each run

cv::Mat LargePage(const uint8_t* data, size_t size) {
  const int width = 1000 + (data[1] << 8 | data[2]) % 7001, height = 64 + data[3] * 4;
  cv::Mat page(height, width, CV_8U, cv::Scalar(255));
  for (size_t at = 5, strokes = 0; at + 6 <= size && strokes < kMaxStrokes; at += 6, ++strokes) {
    const uint8_t* s = data + at;
    const cv::Point a(s[0] * (width - 1) / 255, s[1] * (height - 1) / 255);
    const cv::Point b(s[2] * (width - 1) / 255, s[3] * (height - 1) / 255);
    const int thickness = 1 + s[4] % 24;
    cv::line(page, a, b, cv::Scalar(0), thickness);
    if (s[5] & 1) {
      const int radius = thickness + s[5] / 8;  // up to 31 px past the line's width
      cv::circle(page, a, radius, cv::Scalar(0), cv::FILLED);
      cv::circle(page, b, radius, cv::Scalar(0), cv::FILLED);
    }
  }
  return page;
}

cv::Mat SmallPage(const uint8_t* data, size_t size) {
  const int width = 8 + data[0], height = 8 + data[1];
  cv::Mat page(height, width, CV_8UC3);
  for (int i = 0; i < width * height * 3; ++i) page.data[i] = data[2 + i % (size - 2)];
  return page;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  const bool large = size >= 5 && data[0] == 255;
  if (size < 3) return 0;
  const cv::Mat page = large ? LargePage(data, size) : SmallPage(data, size);
  std::vector<uchar> png;
  // Fastest compression for large pages: they are mostly white, and encoding is not what is fuzzed.
  if (!cv::imencode(".png", page, png, {cv::IMWRITE_PNG_COMPRESSION, large ? 1 : 0})) return 0;
  scan::ScanOptions options;
  options.joint_count = 2 + data[large ? 4 : 0] % 14;  // 2..15 joints
  options.template_name = "fuzz";
  // A template to label with (also what a figure without dots is read against): 15 and 11 joints.
  if (const int joints = options.joint_count; joints == 15 || joints == 11) {
    options.label_with = joints == 15 ? &fuzz::Human() : &fuzz::Stick();
    options.template_name = options.label_with->name;
  }
  if (!large && (data[1] & 1)) options.ink_hue_deg = (data[1] >> 1) * 360.0 / 128;
  Result<std::vector<Figure>> figures = scan::ScanImageBytes(std::string(png.begin(), png.end()), "fuzz.png", options);
  fuzz::CheckScanResult(figures, options);
  return 0;
}
