// Printed paper: the ruled, squared and margin lines of notebook and graph paper, found in the ink mask and taken
// out before figures are found (docs/scanning.md, step 2).
//
// A printed line is straight, thin, runs across most of the page and into its edge; a drawn figure has no such line
// (its longest bone is a fraction of the page, a hand never draws it dead straight, and it ends inside the page).
// Each family of lines is found by projection: for angles within ±6° of the page's axes, the ink's histogram
// across the lines, the angle whose histogram is sharpest (sum of squares) being the ruling's, found coarse to
// fine. Each peak long enough is then followed along the page, column by column, and only the runs of ink as thin
// and as light as the line itself are removed, so a stroke crossing it (whose run across the line is longer) or
// drawn along it (darker than print) is kept.
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

constexpr double kMaxTiltDeg = 6;     // scans and rectified photos: rotated a few degrees at most
constexpr double kTiltStepDeg = 0.1;  // 1 px over 570 px of line
constexpr double kMinCoverage = 0.6;  // of the page's extent along the line: "across most of the page"
constexpr double kEdgeShare = 0.03;   // "into the edge": within 3% of it, past a scan's blank rim
constexpr int kMaxRunPx = 64;         // a run across the line longer than this is a stroke or a dot, not the line

// The ink pixels' coordinates (x along the lines, y across them), every pixel or, on a page with a great deal of
// ink, every n-th: the histogram's shape, not its counts, picks the angle.
std::vector<cv::Point> InkSample(const cv::Mat& ink) {
  std::vector<cv::Point> points;
  cv::findNonZero(ink, points);
  constexpr size_t kMaxSample = 100000;
  if (points.size() > kMaxSample) {
    const size_t step = points.size() / kMaxSample + 1;
    std::vector<cv::Point> sampled;
    for (size_t i = 0; i < points.size(); i += step) sampled.push_back(points[i]);
    points = std::move(sampled);
  }
  return points;
}

// The across-line histogram of `points` for lines tilted by `tan` (bin y0 + offset), and its sharpness.
double Sharpness(const std::vector<cv::Point>& points, double tan, int offset, std::vector<int>* histogram) {
  std::fill(histogram->begin(), histogram->end(), 0);
  // RoundHalfAway, not std::lround: glibc's is a call, and these histograms make millions of them a page.
  for (const cv::Point& p : points) ++(*histogram)[RoundHalfAway(p.y - p.x * tan) + offset];
  double score = 0;
  for (int c : *histogram) score += static_cast<double>(c) * c;
  return score;
}

// The tilt (its tangent, y = y0 + x·tan) whose across-line histogram is sharpest, and that histogram (bin
// y0 + offset): every half degree first, then tenths around the best (a family of lines stands out within a
// quarter of a degree of its tilt, so the coarse pass does not miss it). The coarse pass looks at every fourth
// point: it only has to land within half a degree, and it is two thirds of the histograms.
double SharpestTilt(const std::vector<cv::Point>& points, int width, int height, std::vector<int>* histogram,
                    int* offset) {
  *offset = static_cast<int>(std::ceil(width * std::tan(kMaxTiltDeg * M_PI / 180))) + 2;
  std::vector<int> h(height + 2 * *offset);
  std::vector<cv::Point> coarse_points;
  for (size_t i = 0; i < points.size(); i += 4) coarse_points.push_back(points[i]);
  auto best_in = [&](const std::vector<cv::Point>& among, double from, double to, double step) {
    double best_score = -1, best_deg = from;
    for (double deg = from; deg <= to + 1e-9; deg += step) {
      const double score = Sharpness(among, std::tan(deg * M_PI / 180), *offset, &h);
      if (score > best_score) best_score = score, best_deg = deg;
    }
    return best_deg;
  };
  const double coarse = best_in(coarse_points, -kMaxTiltDeg, kMaxTiltDeg, 0.5);
  const double fine =
      best_in(points, std::max(-kMaxTiltDeg, coarse - 0.5), std::min(kMaxTiltDeg, coarse + 0.5), kTiltStepDeg);
  Sharpness(points, std::tan(fine * M_PI / 180), *offset, &h);
  *histogram = std::move(h);
  return std::tan(fine * M_PI / 180);
}

// One line followed across the page: at each column, the run of ink through the line's predicted row.
struct Run {
  int x, y0, y1;  // rows y0..y1 inclusive
  int darkest;    // the run's darkest pixel
};

// The page with x along the lines and y across them: as it is for lines across the page, transposed (without a
// copy) for lines down it.
struct Page {
  cv::Mat* ink;
  const cv::Mat* darkness;
  bool down;
  int cols() const { return down ? ink->rows : ink->cols; }
  int rows() const { return down ? ink->cols : ink->rows; }
  unsigned char& Ink(int y, int x) const { return down ? ink->at<unsigned char>(x, y) : ink->at<unsigned char>(y, x); }
  int Darkness(int y, int x) const {
    return down ? darkness->at<unsigned char>(x, y) : darkness->at<unsigned char>(y, x);
  }
};

// The line's ink is looked for within 3 px of the straight line: print is straight, and that takes a scan's slight
// bow.
std::vector<Run> FollowLine(const Page& page, double y_start, double tilt) {
  std::vector<Run> runs;
  for (int x = 0; x < page.cols(); ++x) {
    const int centre = static_cast<int>(std::lround(y_start + x * tilt));
    int found = -1;
    for (int d = 0; d <= 3 && found < 0; ++d) {
      for (int y : {centre - d, centre + d}) {
        if (y >= 0 && y < page.rows() && page.Ink(y, x)) {
          found = y;
          break;
        }
      }
    }
    if (found < 0) continue;
    int y0 = found, y1 = found;
    while (y0 > 0 && page.Ink(y0 - 1, x) && found - y0 < kMaxRunPx) --y0;
    while (y1 + 1 < page.rows() && page.Ink(y1 + 1, x) && y1 - found < kMaxRunPx) ++y1;
    int darkest = 0;
    for (int y = y0; y <= y1; ++y) darkest = std::max<int>(darkest, page.Darkness(y, x));
    runs.push_back({x, y0, y1, darkest});
  }
  return runs;
}

// The median of `values` (not empty).
int Median(std::vector<int> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The printed lines running along the page's x (within ±6°) taken out of its ink; returns how many. `points` are
// a sample of the ink pixels (x along, y across), `sample_share` the part of all ink they are.
int RemoveLinesAlongX(const Page& page, const std::vector<cv::Point>& points, double sample_share,
                      double max_width_px) {
  std::vector<int> histogram;
  int offset = 0;
  const double tilt = SharpestTilt(points, page.cols(), page.rows(), &histogram, &offset);
  const double min_count = 0.5 * kMinCoverage * page.cols() * sample_share;  // a peak worth following
  int removed = 0;
  std::vector<char> done(histogram.size(), 0);
  for (size_t bin = 0; bin < histogram.size(); ++bin) {
    if (histogram[bin] < min_count || done[bin]) continue;
    // The peak's bins: a line a few pixels thick spreads over neighbouring bins.
    size_t top = bin;
    for (size_t b = bin; b < histogram.size() && b < bin + 8 && histogram[b] >= min_count / 4; ++b) {
      if (histogram[b] > histogram[top]) top = b;
      done[b] = 1;
    }
    const double y_start = static_cast<double>(top) - offset;
    const std::vector<Run> runs = FollowLine(page, y_start, tilt);
    if (runs.size() < kMinCoverage * page.cols()) continue;
    // Print runs into the page's edge (on one side at least: a margin may stop it on the other); a drawn line ends
    // inside the page.
    if (runs.front().x > kEdgeShare * page.cols() && runs.back().x < (1 - kEdgeShare) * page.cols()) continue;
    std::vector<int> lengths, darkest;
    for (const Run& r : runs) {
      lengths.push_back(r.y1 - r.y0 + 1);
      darkest.push_back(r.darkest);
    }
    const int width = Median(lengths);
    if (width > max_width_px) continue;  // a thick band along the page: a border or a shadow's edge, not print
    // The line's own runs are as thin as it and no darker: a stroke crossing it runs on above or below, and ink
    // drawn along it (over it) is darker than print. Runs beside a stroke's are kept too: the stroke's edge.
    const int thin = static_cast<int>(std::ceil(width + std::max(2.0, 0.5 * width)));
    const int print = Median(darkest);
    const int dark = print + std::max(24, print / 2);
    std::vector<char> stroke(page.cols(), 0);
    for (const Run& r : runs) {
      if (r.y1 - r.y0 + 1 <= thin && r.darkest <= dark) continue;
      const int pad = width + 2;
      for (int x = std::max(0, r.x - pad); x <= std::min(page.cols() - 1, r.x + pad); ++x) stroke[x] = 1;
    }
    for (const Run& r : runs) {
      if (stroke[r.x]) continue;
      for (int y = r.y0; y <= r.y1; ++y) page.Ink(y, r.x) = 0;
    }
    ++removed;
  }
  return removed;
}

}  // namespace

int RemovePrintedLines(cv::Mat* ink, const cv::Mat& darkness) {
  // Thin: ruling is a fraction of a millimetre; 0.5% of the page's shorter side is 12 px at A4 300 dpi.
  const double max_width = std::max(3.0, 0.005 * std::min(ink->cols, ink->rows));
  std::vector<cv::Point> points = InkSample(*ink);
  if (points.empty()) return 0;
  const double sample_share = static_cast<double>(points.size()) / cv::countNonZero(*ink);
  const int across = RemoveLinesAlongX({ink, &darkness, false}, points, sample_share, max_width);
  for (cv::Point& p : points) std::swap(p.x, p.y);  // the lines taken out are not followed again: print is thin
  const int down = RemoveLinesAlongX({ink, &darkness, true}, points, sample_share, max_width);
  return across + down;
}

}  // namespace keysketch::scan::internal
