// Page images as `keysketch scan` reads them: any bytes give figures that pass ValidateFigure or one error line.
// The decoders are OpenCV's (not instrumented); what is fuzzed is our handling of whatever they return.
#include <opencv2/core/utility.hpp>

#include "scan_fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Keep OpenCV's decoders from allocating a claimed 2^30-pixel page before our pixel check can refuse it.
  setenv("OPENCV_IO_MAX_IMAGE_PIXELS", "1000000", 1);
  cv::setNumThreads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  scan::ScanOptions options;
  options.joint_count = 5;  // as the seeds' stars have
  options.template_name = "star";
  options.max_pixels = 1'000'000;
  Result<std::vector<Figure>> figures = scan::ScanImageBytes(fuzz::Text(data, size), "fuzz.png", options);
  fuzz::CheckScanResult(figures, options);
  return 0;
}
