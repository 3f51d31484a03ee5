// What every scan fuzz target asserts of a page read: one error line in our words, or figures that have the asked joint count
// and pass ValidateFigure.
#pragma once

#include "fuzz_support.h"
#include "keysketch/scan/scan.h"

namespace keysketch::fuzz {

inline void CheckScanResult(const Result<std::vector<Figure>>& figures, const scan::ScanOptions& options) {
  if (!figures) {
    KEYSKETCH_FUZZ_CHECK(!figures.error().empty() && figures.error().find('\n') == std::string::npos);
    // OpenCV's own text (its source path, "error: (-215:Assertion failed)") is no message for a person.
    KEYSKETCH_FUZZ_CHECK(figures.error().find("OpenCV(") == std::string::npos &&
                         figures.error().find("Assertion failed") == std::string::npos);
    return;
  }
  for (const Figure& f : *figures) {
    KEYSKETCH_FUZZ_CHECK(static_cast<int>(f.joints_px.size()) == options.joint_count && ValidateFigure(f, "").ok());
  }
}

}  // namespace keysketch::fuzz
