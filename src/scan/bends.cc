// A line as straight pieces, and where it bends (scan_internal.h, Bends).
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// A bend this sharp or sharper is a joint; drawn limbs that are nearly straight are refused, not guessed.
constexpr double kMinBendDeg = 25;
// A gentler bend is a joint too when its corner stands this many line widths off the straight line between its
// neighbours (an arm bent 10° over 300 px bows 25 px): the drawing shows it, where a hand's wobble on a straight
// stroke stays within a width. Never under kMinGentleBendDeg, which a long straight stroke's drift can reach.
constexpr double kMinBowWidths = 2;
constexpr double kMinGentleBendDeg = 10;

double SegmentDistance(cv::Point2d p, cv::Point2d a, cv::Point2d b) {
  const cv::Point2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.dot(ab), 1e-12), 0.0, 1.0);
  return cv::norm(p - (a + t * ab));
}

// The line's corners: its ends and the bends.
std::vector<cv::Point2d> Corners(const std::vector<cv::Point2d>& line, const std::vector<cv::Point2d>& bends) {
  std::vector<cv::Point2d> corners{line.front()};
  corners.insert(corners.end(), bends.begin(), bends.end());
  corners.push_back(line.back());
  return corners;
}

}  // namespace

std::vector<cv::Point2d> Bends(const std::vector<cv::Point2d>& points, int count, double width) {
  const size_t n = points.size(), pieces = static_cast<size_t>(count) + 1;
  if (n < pieces + 1) return {};  // too short a line for so many bends
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, 0));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 2; j < n; ++j) {
      for (size_t l = i + 1; l < j; ++l) cost[i][j] += std::pow(SegmentDistance(points[l], points[i], points[j]), 2);
    }
  }
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> best(pieces + 1, std::vector<double>(n, kNone));
  std::vector<std::vector<size_t>> from(pieces + 1, std::vector<size_t>(n, 0));
  best[0][0] = 0;
  for (size_t m = 1; m <= pieces; ++m) {
    for (size_t j = m; j < n; ++j) {
      for (size_t i = m - 1; i < j; ++i) {
        if (best[m - 1][i] + cost[i][j] < best[m][j]) best[m][j] = best[m - 1][i] + cost[i][j], from[m][j] = i;
      }
    }
  }
  std::vector<size_t> breaks{n - 1};
  for (size_t m = pieces; m > 0; --m) breaks.push_back(from[m][breaks.back()]);
  std::reverse(breaks.begin(), breaks.end());  // 0, the bends, n - 1
  std::vector<cv::Vec4f> fitted;
  for (size_t s = 0; s + 1 < breaks.size(); ++s) {
    std::vector<cv::Point2f> piece;
    for (size_t l = breaks[s]; l <= breaks[s + 1]; ++l) {
      const bool clear = cv::norm(points[l] - points[breaks[s]]) >= 1.5 * width &&
                         cv::norm(points[l] - points[breaks[s + 1]]) >= 1.5 * width;
      if (clear) piece.emplace_back(points[l]);
    }
    if (piece.size() < 3) piece = {points[breaks[s]], points[breaks[s + 1]]};
    cv::Vec4f line;
    cv::fitLine(piece, line, cv::DIST_L2, 0, 0.01, 0.01);
    fitted.push_back(line);
  }
  std::vector<cv::Point2d> bends;
  for (size_t s = 1; s + 1 < breaks.size(); ++s) {
    const cv::Vec4f &u = fitted[s - 1], &v = fitted[s];
    const double cross = u[0] * v[1] - u[1] * v[0];
    cv::Point2d at = points[breaks[s]];
    if (std::abs(cross) > 1e-6) {
      const double t = ((v[2] - u[2]) * v[1] - (v[3] - u[3]) * v[0]) / cross;
      const cv::Point2d meet(u[2] + t * u[0], u[3] + t * u[1]);
      if (cv::norm(meet - at) <= 2 * width) at = meet;
    }
    bends.push_back(at);
  }
  return bends;
}

bool ClearBends(const std::vector<cv::Point2d>& line, const std::vector<cv::Point2d>& bends, double width) {
  const std::vector<cv::Point2d> corners = Corners(line, bends);
  for (size_t k = 1; k + 1 < corners.size(); ++k) {
    const cv::Point2d in = corners[k] - corners[k - 1], out = corners[k + 1] - corners[k];
    const double turn = std::acos(std::clamp(in.dot(out) / std::max(cv::norm(in) * cv::norm(out), 1e-12), -1.0, 1.0));
    if (std::min(cv::norm(in), cv::norm(out)) < 3 * width || turn < kMinGentleBendDeg * M_PI / 180) return false;
    const double bow = SegmentDistance(corners[k], corners[k - 1], corners[k + 1]);
    if (turn < kMinBendDeg * M_PI / 180 && bow < kMinBowWidths * width) return false;
  }
  return true;
}

}  // namespace keysketch::scan::internal
