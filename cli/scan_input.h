// Figures read from page images, for `keysketch scan` and for `reconstruct` given images instead of figure files.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/scan/scan.h"

namespace CLI {
class App;
}

namespace keysketch::cli {

// The figures on one page image, in reading order, each named for messages and reports: the path itself when the
// page holds one figure, "path#k" when it holds several, read or refused, k its place among them from 1 ("figure k of n" in
// the warnings), so a figure keeps its number when one before it is refused.
struct ScannedPage {
  std::vector<Figure> figures;
  std::vector<std::string> names;
  std::vector<int> places;  // per figure: its k (from 1), or 0 when the page holds one figure
  std::string rectified;    // when the page was a photo at an angle: one line saying from where it was rectified
  int refused = 0;          // figures on the page that could not be read (each a warning on stderr)
};

// How page images are read, as the commands that read them are told.
struct PageOptions {
  std::string ink;         // empty (dark ink) or an --ink value
  std::string debug_path;  // as scan::ScanOptions::debug_path
  std::int64_t max_pixels = scan::kDefaultMaxPixels;
};

// --max-pixels, the same for every command that reads page images.
void AddMaxPixelsOption(CLI::App* command, std::int64_t* max_pixels);

// Scans `path` for figures of `skeleton`. On success, ink that was not read (a figure at the page's edge, a border)
// is reported on stderr, one "keysketch: warning: " line each.
Result<ScannedPage> ScanPage(const std::string& path, const Skeleton& skeleton, const PageOptions& options);
// As ScanPage for `path` opened as `page`, which keeps what does not depend on the template for the next reading.
Result<ScannedPage> ScanPage(scan::Page* page, const std::string& path, const Skeleton& skeleton,
                             const PageOptions& options);

}  // namespace keysketch::cli
