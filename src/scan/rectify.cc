// Perspective of a phone photo: the page is the bright quadrilateral wholly inside a darker photo; it is mapped
// back to a rectangle, so the figure is read as drawn, not as foreshortened by the camera.
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <tuple>
#include <utility>
#include <vector>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

constexpr int kWorkSide = 1000;  // the page is found on a copy this size

// The line through the contour points near the side from a to b (the middle 80% of it), as point and direction.
cv::Vec4f SideLine(const std::vector<cv::Point>& contour, cv::Point2f a, cv::Point2f b, float near_px) {
  const cv::Point2f d = b - a;
  const float length = std::hypot(d.x, d.y);
  const cv::Point2f u = d / length, n(-u.y, u.x);
  std::vector<cv::Point2f> points;
  for (const cv::Point& p : contour) {
    const cv::Point2f q = cv::Point2f(p) - a;
    const float along = q.dot(u), across = q.dot(n);
    if (std::abs(across) <= near_px && along > 0.1f * length && along < 0.9f * length) points.emplace_back(p);
  }
  if (points.size() < 10) return {u.x, u.y, a.x, a.y};
  cv::Vec4f line;
  cv::fitLine(points, line, cv::DIST_HUBER, 0, 0.01, 0.01);
  return line;
}

cv::Point2d Meet(const cv::Vec4f& l, const cv::Vec4f& m) {
  // p + s·d = q + t·e, solved for s by the 2D cross product.
  const cv::Point2d d(l[0], l[1]), p(l[2], l[3]), e(m[0], m[1]), q(m[2], m[3]);
  const double cross = d.x * e.y - d.y * e.x;
  if (std::abs(cross) < 1e-9) return p;
  const cv::Point2d w = q - p;
  return p + d * ((w.x * e.y - w.y * e.x) / cross);
}

// The surround is what lies along the photo's border (the page is wholly inside): its median; the paper is the
// bright end of the photo's middle: its 90th percentile.
std::pair<double, double> RimAndPaper(const cv::Mat& grey) {
  std::vector<unsigned char> rim, middle;
  const int b = std::max(2, std::max(grey.cols, grey.rows) / 50);
  for (int y = 0; y < grey.rows; ++y) {
    const unsigned char* row = grey.ptr<unsigned char>(y);
    for (int x = 0; x < grey.cols; ++x) {
      if (x < b || y < b || x >= grey.cols - b || y >= grey.rows - b) rim.push_back(row[x]);
      if (std::abs(x - grey.cols / 2) < grey.cols / 4 && std::abs(y - grey.rows / 2) < grey.rows / 4) {
        middle.push_back(row[x]);
      }
    }
  }
  auto percentile = [](std::vector<unsigned char>& v, double p) {
    if (v.empty()) return 0.0;  // a photo a few pixels wide has no middle (FindPage refuses those first)
    const auto at = v.begin() + static_cast<std::ptrdiff_t>(p * (v.size() - 1));
    std::nth_element(v.begin(), at, v.end());
    return static_cast<double>(*at);
  };
  return {percentile(rim, 0.5), percentile(middle, 0.9)};
}

struct Outline {
  std::vector<cv::Point> points;  // the outline's pixels
  std::vector<cv::Point> quad;    // its hull reduced to four vertices
};

// The page's outline on the reduced copy `grey`: the largest bright region, its hull reduced to four corners,
// wholly inside the photo and between a fifth and nearly all of it; none when there is no such page.
std::optional<Outline> PageOutline(const cv::Mat& grey, double surround, double paper) {
  // The cut sits 15% of the way up from the surround to the paper: below paper under a deep shadow.
  cv::Mat bright = grey > surround + 0.15 * (paper - surround);
  // The ink and its dots are holes in the page: closed over, so the page's outline is its edge alone.
  cv::morphologyEx(bright, bright, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {15, 15}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bright, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return std::nullopt;
  Outline outline;
  outline.points = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  std::vector<cv::Point> hull;
  cv::convexHull(outline.points, hull);
  cv::approxPolyDP(hull, outline.quad, 0.02 * cv::arcLength(hull, true), true);
  const double image_area = static_cast<double>(grey.cols) * grey.rows;
  const double area = cv::contourArea(outline.quad);
  if (outline.quad.size() != 4 || area < 0.2 * image_area || area > 0.97 * image_area) return std::nullopt;
  // Wholly inside the photo: a page cut by the frame, or a shadow's edge across a scan, is no page outline.
  const int margin = std::max(2, std::max(grey.cols, grey.rows) / 100);
  for (const cv::Point& p : outline.quad) {
    if (p.x < margin || p.y < margin || p.x >= grey.cols - margin || p.y >= grey.rows - margin) return std::nullopt;
  }
  return outline;
}

// The four vertices in order: top-left, top-right, bottom-right, bottom-left (by x + y and y − x).
std::array<cv::Point2f, 4> InCornerOrder(const std::vector<cv::Point>& quad) {
  auto by = [&](auto key, bool largest) {
    return cv::Point2f(*std::max_element(quad.begin(), quad.end(), [&](const cv::Point& a, const cv::Point& b) {
      return largest ? key(a) < key(b) : key(a) > key(b);
    }));
  };
  std::array<cv::Point2f, 4> c;
  c[0] = by([](const cv::Point& p) { return p.x + p.y; }, false);
  c[2] = by([](const cv::Point& p) { return p.x + p.y; }, true);
  c[1] = by([](const cv::Point& p) { return p.x - p.y; }, true);
  c[3] = by([](const cv::Point& p) { return p.x - p.y; }, false);
  return c;
}

// The flattened page's size from its corners. Opposite sides' mean lengths give the page's shape only roughly
// under perspective (−7% to +11% on generated photos of A4): within 12% of ISO 216's √2 (A4, A5...), the shape is
// taken as √2, keeping the area. A US Letter page (1.29) is taken for A4 too.
cv::Size PageSize(const std::array<cv::Point2d, 4>& corners) {
  auto length = [&](int a, int b) { return cv::norm(corners[a] - corners[b]); };
  double width = 0.5 * (length(0, 1) + length(3, 2)), height = 0.5 * (length(0, 3) + length(1, 2));
  const bool wide = width > height;
  const double ratio = wide ? width / height : height / width;
  if (std::abs(ratio / std::sqrt(2.0) - 1) < 0.12) {
    const double short_side = std::sqrt(width * height / std::sqrt(2.0)), long_side = short_side * std::sqrt(2.0);
    width = wide ? long_side : short_side;
    height = wide ? short_side : long_side;
  }
  return {static_cast<int>(std::lround(width)), static_cast<int>(std::lround(height))};
}

}  // namespace

std::optional<PageQuad> FindPage(const cv::Mat& bgr) {
  const double f = std::min(1.0, static_cast<double>(kWorkSide) / std::max(bgr.cols, bgr.rows));
  // Too small to hold a photographed page's outline, on the photo or on the copy (a thin strip reduces to nothing).
  if (std::min(bgr.cols, bgr.rows) * f < 64) return std::nullopt;
  // First on a copy of sampled pixels, a tenth of the cost of the careful copy: a scan stops here.
  cv::Mat grey;
  cv::resize(bgr, grey, cv::Size(), f, f, cv::INTER_NEAREST);
  cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(grey, grey, {5, 5}, 0);
  auto [surround, paper] = RimAndPaper(grey);
  if (paper - surround < 60) return std::nullopt;  // a scan, or a page on something as pale as itself
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, grey, cv::Size(), f, f, cv::INTER_AREA);
  cv::GaussianBlur(grey, grey, {5, 5}, 0);
  std::tie(surround, paper) = RimAndPaper(grey);
  if (paper - surround < 60) return std::nullopt;
  const std::optional<Outline> outline = PageOutline(grey, surround, paper);
  if (!outline) return std::nullopt;
  const std::array<cv::Point2f, 4> c = InCornerOrder(outline->quad);
  // Each side refitted to the outline's points along it, the corners where the sides meet: finer than the
  // polygon's vertices, which sit on outline pixels.
  std::array<cv::Vec4f, 4> sides;
  for (int k = 0; k < 4; ++k) sides[k] = SideLine(outline->points, c[k], c[(k + 1) % 4], 4.0f);
  PageQuad page;
  for (int k = 0; k < 4; ++k) {  // pixel centres: x on the copy is (x + ½) / f − ½ on the photo
    page.corners[k] = (Meet(sides[(k + 3) % 4], sides[k]) + cv::Point2d(0.5, 0.5)) / f - cv::Point2d(0.5, 0.5);
  }
  page.size = PageSize(page.corners);
  return page;
}

cv::Mat RectifyPage(const cv::Mat& bgr, const PageQuad& page) {
  const float w = static_cast<float>(page.size.width), h = static_cast<float>(page.size.height);
  std::vector<cv::Point2f> from, to = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (const cv::Point2d& c : page.corners) from.emplace_back(c);
  cv::Mat out;
  cv::warpPerspective(bgr, out, cv::getPerspectiveTransform(from, to), page.size, cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  return out;
}

}  // namespace keysketch::scan::internal
