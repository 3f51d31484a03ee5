// The scan reader's own stages on any page: the input's first two bytes are the width and height (8..263 px),
// the rest the pixels' blue, green and red, row by row (repeated to fill the page), encoded losslessly and read as a page image.
// Fuzzing pixels rather than compressed bytes reaches binarizing, splitting, joints and bones far more often.
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "scan_fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  if (size < 3) return 0;
  const int width = 8 + data[0], height = 8 + data[1];
  cv::Mat page(height, width, CV_8UC3);
  for (int i = 0; i < width * height * 3; ++i) page.data[i] = data[2 + i % (size - 2)];
  std::vector<uchar> png;
  if (!cv::imencode(".png", page, png, {cv::IMWRITE_PNG_COMPRESSION, 0})) return 0;
  scan::ScanOptions options;
  options.joint_count = 2 + data[0] % 14;  // 2..15 joints
  options.template_name = "fuzz";
  if (data[1] & 1) options.ink_hue_deg = (data[1] >> 1) * 360.0 / 128;
  Result<std::vector<Figure>> figures =
      scan::ScanImageBytes(std::string(png.begin(), png.end()), "fuzz.png", options);
  fuzz::CheckScanResult(figures, options);
  return 0;
}
