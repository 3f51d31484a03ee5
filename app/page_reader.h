// Reading one page image for the app's import (Qt-free; runs on a worker thread): the figures on it, read for the
// first template whose tree they all have.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/scan/scan.h"

namespace keysketch::app {

struct PageRead {
  Result<std::vector<Figure>> figures = Error{""};
  std::vector<std::string> warnings;  // figures cut by the page's edge, borders: said, never silently dropped
  scan::ScanPageInfo info;            // where the page lay in a photo taken at an angle
};

// Reads `file` for each of `templates` in turn (the dots are counted against its joints) and keeps the first read
// whose figures all fit that template; when none does, the first template's read, error or misfits and all. The
// options' joint count, template name, warnings and page info are set here. Never throws: running out of memory
// is an error naming the file.
PageRead ReadPage(const std::string& file, scan::ScanOptions options, const std::vector<Skeleton>& templates);

}  // namespace keysketch::app
