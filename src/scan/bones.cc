// Bones: band connectivity between joint pairs, then the longest edge of every cycle removed.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// Whether `image` has a nonzero pixel among the four around `p`: the nearest one alone breaks a thin line that
// crosses the band at a slant (a pencil stroke one or two pixels wide where it lightened) into pieces.
bool Marked(const cv::Mat& image, cv::Point2d p) {
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  for (int k = 0; k < 4; ++k) {
    const int x = x0 + (k & 1), y = y0 + (k >> 1);
    if (x >= 0 && y >= 0 && x < image.cols && y < image.rows && image.at<unsigned char>(y, x) != 0) return true;
  }
  return false;
}

// True when the band from a to b (half-width h) holds one 8-connected piece of ink from end to end, once gaps
// along it of up to `gaps.plain` pixels are closed (a pencil line fading, a ballpoint skipping), and up to
// `gaps.traced` where `gaps.traces` mark the band's middle in all but `gaps.plain` of them — as long as they are under a
// quarter of the band's length together. The band is resampled into a straight strip, one pixel per step along the
// segment and across it.
bool BandConnected(const cv::Mat& ink, cv::Point2d a, cv::Point2d b, double h, const BoneGaps& gaps_allowed) {
  const cv::Point2d along = b - a;
  const double length = std::hypot(along.x, along.y);
  if (length < 1) return false;
  const cv::Point2d u = along / length, n(-u.y, u.x);
  const int cols = static_cast<int>(std::ceil(length)) + 1;
  const int half = static_cast<int>(std::ceil(h));
  const int gap_allowed = static_cast<int>(std::floor(gaps_allowed.plain));
  const int traced_allowed = std::max(gap_allowed, static_cast<int>(std::floor(gaps_allowed.traced)));
  const cv::Mat& traces = gaps_allowed.traces;
  // Traces only on the line from dot to dot: faint ink beside a stroke running near the band is not this bone's.
  const double trace_reach = gaps_allowed.trace_half_width;
  cv::Mat strip(2 * half + 1, cols, CV_8U);
  int gap = 0, plain = 0, gaps = 0;
  for (int i = 0; i < cols; ++i) {
    const cv::Point2d c = a + u * std::min<double>(i, length);
    bool any = false, traced = false;
    for (int j = -half; j <= half; ++j) {
      const cv::Point2d p = c + n * static_cast<double>(j);
      const bool on = Marked(ink, p);
      // A trace (faint ink, a dash) is the stroke's where it lightened or skipped: the strip holds it as ink.
      const bool trace = !on && !traces.empty() && std::abs(j) <= trace_reach && Marked(traces, p);
      strip.at<unsigned char>(j + half, i) = on || trace ? 255 : 0;
      any |= on;
      traced |= trace;
    }
    gap = any ? 0 : gap + 1;
    plain = any || traced ? 0 : plain + 1;
    gaps += any ? 0 : 1;
    // A gap across the whole band longer than a stroke's skip: no bone (most pairs stop here).
    if (plain > gap_allowed || gap > traced_allowed || 4 * gaps > cols) return false;
  }
  if (gaps > 0) {  // close the plain gaps along the band, not across it
    cv::morphologyEx(strip, strip, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(gap_allowed + 2, 1)));
  }
  cv::Mat labels;
  cv::connectedComponents(strip, labels, 8, CV_32S);
  const int start = labels.at<int>(half, 0), end = labels.at<int>(half, cols - 1);
  return start != 0 && start == end;
}

// Does the band of half-width h from joint a to joint b run through another joint's dot, between the two dots? Its
// ink would then join a and b through that joint (a hand by the hip), not by a bone of their own: the drawing rule
// keeps every dot clear of the bones not its own (docs/scanning.md), and a pair in line with a joint between them
// is two bones, not one.
bool ThroughAnotherDot(const std::vector<cv::Point2d>& centres, const std::vector<double>& radii, int a, int b,
                       double h) {
  const cv::Point2d along = centres[b] - centres[a];
  const double length = std::hypot(along.x, along.y);
  if (length < 1) return false;
  const cv::Point2d u = along / length;
  for (size_t c = 0; c < centres.size(); ++c) {
    if (static_cast<int>(c) == a || static_cast<int>(c) == b) continue;
    const cv::Point2d to = centres[c] - centres[a];
    const double t = to.dot(u), off = std::abs(to.x * u.y - to.y * u.x);
    if (t > radii[a] && t < length - radii[b] && off < radii[c] + h) return true;
  }
  return false;
}

}  // namespace

std::vector<std::pair<int, int>> FindBones(const cv::Mat& ink, const std::vector<cv::Point2d>& centres_px,
                                           const std::vector<double>& radii_px, double band_half_px,
                                           const BoneGaps& gaps) {
  struct Edge {
    double length;
    int a, b;
  };
  std::vector<Edge> edges;
  const int n = static_cast<int>(centres_px.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!ThroughAnotherDot(centres_px, radii_px, a, b, band_half_px) &&
          BandConnected(ink, centres_px[a], centres_px[b], band_half_px, gaps)) {
        const cv::Point2d d = centres_px[b] - centres_px[a];
        edges.push_back({std::hypot(d.x, d.y), a, b});
      }
    }
  }
  // Kruskal: keeping the shortest edges that close no cycle removes exactly the longest edge of every cycle.
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.length < y.length; });
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<std::pair<int, int>> bones;
  for (const Edge& e : edges) {
    const int ra = find(e.a), rb = find(e.b);
    if (ra == rb) continue;
    parent[ra] = rb;
    bones.emplace_back(e.a, e.b);
  }
  return bones;
}

std::optional<cv::Point> UnexplainedInk(const cv::Mat& ink, const std::vector<cv::Point2d>& centres_px,
                                        const std::vector<double>& radii_px,
                                        const std::vector<std::pair<int, int>>& bones, double reach_px,
                                        double min_area_px) {
  cv::Mat explained(ink.size(), CV_8U, cv::Scalar(0));
  const int reach = std::max(1, static_cast<int>(std::lround(reach_px)));
  for (const auto& [a, b] : bones) {
    cv::line(explained, centres_px[a], centres_px[b], 255, 2 * reach + 1, cv::LINE_8);
  }
  for (size_t j = 0; j < centres_px.size(); ++j) {
    cv::circle(explained, centres_px[j], static_cast<int>(std::lround(radii_px[j])) + reach, 255, cv::FILLED);
  }
  cv::Mat left = (ink != 0) & (explained == 0);
  // Too little ink left for any stretch of it to count (a figure read right leaves its lines' bows and blots): no
  // pieces to label.
  if (cv::countNonZero(left) <= min_area_px) return std::nullopt;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(left, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) > min_area_px &&
        (largest == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA))) {
      largest = i;
    }
  }
  if (largest == 0) return std::nullopt;
  return cv::Point(static_cast<int>(std::lround(centroids.at<double>(largest, 0))),
                   static_cast<int>(std::lround(centroids.at<double>(largest, 1))));
}

}  // namespace keysketch::scan::internal
