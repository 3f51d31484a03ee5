// Page → ink mask: background flattening, then a threshold.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// Per pixel 0..255: how much it looks like ink before flattening.
cv::Mat Darkness(const cv::Mat& bgr, std::optional<double> ink_hue_deg) {
  cv::Mat darkness;
  if (!ink_hue_deg) {
    cv::cvtColor(bgr, darkness, cv::COLOR_BGR2GRAY);
    cv::bitwise_not(darkness, darkness);  // 255 - grey, in place: a page-sized buffer fewer to fault in
    return darkness;
  }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);  // hue 0..255 for the full circle
  const double target = std::fmod(std::fmod(*ink_hue_deg, 360.0) + 360.0, 360.0) * 256.0 / 360.0;
  constexpr double kHueWidth = 30.0 * 256.0 / 360.0;  // full weight at the hue, none 30 degrees away
  darkness.create(bgr.size(), CV_8U);
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* in = hsv.ptr<cv::Vec3b>(y);
    unsigned char* out = darkness.ptr<unsigned char>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      double d = std::abs(in[x][0] - target);
      d = std::min(d, 256.0 - d);
      const double weight = std::max(0.0, 1.0 - d / kHueWidth);
      // Saturation counts only where there is colour enough to see: dark pixels have unreliable hue.
      const double value = in[x][2] / 255.0;
      out[x] = cv::saturate_cast<unsigned char>(in[x][1] * weight * std::min(1.0, 2.5 * value));
    }
  }
  return darkness;
}

// A soft pencil's stroke lightens where the pencil lifts, and its grain leaves paper between the specks: above the
// threshold such a stroke is a dotted line of pieces. Fainter ink (a quarter as dark) within a stroke's width of
// ink above the threshold is kept as faint ink, closing those gaps (hysteresis, as in Canny's edge detector, but
// held to the stroke: a smudge or a shadow around a line does not grow it). Only full ink makes joint dots, so a
// smudge or an eraser's ghost on a stroke is never a joint; faint marks away from ink are paper.
constexpr double kFaint = 0.25;

// The box `box` grown by `by` pixels on each side, within an image of `size`.
cv::Rect Grown(const cv::Rect& box, int by, const cv::Size& size) {
  const cv::Rect grown(box.x - by, box.y - by, box.width + 2 * by, box.height + 2 * by);
  return grown & cv::Rect({}, size);
}

cv::Mat WithFaintInk(const cv::Mat& flat, double level, double faint) {
  cv::Mat ink;
  cv::threshold(flat, ink, level, kInk, cv::THRESH_BINARY);
  // The rest is worked inside the ink's box, grown by what each step reaches: outside it there is no ink nor ink
  // near, and a page with one figure on it is mostly outside. The steps give what they give on the whole page.
  const cv::Rect box = cv::boundingRect(ink);
  if (box.empty()) return ink;
  // The lines' width, roughly: four times the 3 × 3 erosions that take away half the ink (its median depth). On a
  // whole page erosions cost a few milliseconds where a distance transform costs a hundred and fifty.
  // At most 8 erosions (lines 32 px wide): a page of solid ink must not cost 64 erosions and a huge dilation.
  // One pixel of paper round the box (where the page has it) erodes the ink at the box's edge as the page does.
  const std::int64_t total = cv::countNonZero(ink(box));
  cv::Mat eroded = ink(Grown(box, 1, ink.size())).clone(), next;
  int erosions = 0;
  for (; erosions < 8 && 2 * static_cast<std::int64_t>(cv::countNonZero(eroded)) > total; ++erosions) {
    cv::erode(eroded, next, cv::Mat());
    std::swap(eroded, next);
  }
  const int width = std::max(1, 4 * erosions);
  const cv::Rect reach = Grown(box, width, ink.size());
  cv::Mat near;
  cv::dilate(ink(reach), near, cv::getStructuringElement(cv::MORPH_RECT, {2 * width + 1, 2 * width + 1}));
  // Faint where not ink, weak and near.
  for (int y = 0; y < reach.height; ++y) {
    unsigned char* out = ink.ptr<unsigned char>(reach.y + y) + reach.x;
    const unsigned char* f = flat.ptr<unsigned char>(reach.y + y) + reach.x;
    const unsigned char* n = near.ptr<unsigned char>(y);
    for (int x = 0; x < reach.width; ++x) {
      if (out[x] == 0 && n[x] != 0 && f[x] > faint) out[x] = kFaintInk;
    }
  }
  return ink;
}

// The paper's own darkness under the ink: a grey-level opening (erase anything darker and smaller than the
// kernel) on a copy about 600 px across, then smoothed; the kernel (about 1/15 of the page) is wider than any dot.
cv::Mat Background(const cv::Mat& darkness) {
  const double reduce = std::max(1.0, std::max(darkness.cols, darkness.rows) / 600.0);
  cv::Mat small;
  // The size given, at least 1 × 1: from the factor alone a very thin page reduces to no pixels, which resize refuses.
  const cv::Size reduced(std::max(1, static_cast<int>(std::lround(darkness.cols / reduce))),
                         std::max(1, static_cast<int>(std::lround(darkness.rows / reduce))));
  cv::resize(darkness, small, reduced, 0, 0, cv::INTER_AREA);
  const int k = std::max(15, static_cast<int>(std::max(small.cols, small.rows) / 15) | 1);
  cv::Mat background;
  cv::morphologyEx(small, background, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  const int smooth = std::max(3, k / 4) | 1;  // light: a wide blur would lag behind a shadow's edge
  cv::blur(background, background, {smooth, smooth});
  cv::resize(background, background, darkness.size(), 0, 0, cv::INTER_LINEAR);
  return background;
}

// Flattened darkness, in place: ink's contrast over the local paper, as a fraction of what the paper leaves
// (division).
void Flatten(cv::Mat& darkness, const cv::Mat& background) {
  // Every (paper, darkness) pair's value, looked up: a division per pixel was a third of binarizing a page.
  static const std::vector<unsigned char> table = [] {
    std::vector<unsigned char> t(256 * 256);
    for (int b = 0; b < 256; ++b) {
      const int room = std::max(32, 255 - b);
      for (int d = 0; d < 256; ++d)
        t[b * 256 + d] = cv::saturate_cast<unsigned char>(255.0 * std::max(0, d - b) / room);
    }
    return t;
  }();
  for (int y = 0; y < darkness.rows; ++y) {
    unsigned char* d = darkness.ptr<unsigned char>(y);
    const unsigned char* b = background.ptr<unsigned char>(y);
    const unsigned char* lookup = table.data();
    for (int x = 0, cols = darkness.cols; x < cols; ++x) d[x] = lookup[b[x] * 256 + d[x]];
  }
}

using Histogram = std::array<std::int64_t, 256>;

Histogram CountLevels(const cv::Mat& flat) {
  // Counted in four histograms, summed after: a page is mostly one value, and incrementing one counter waits
  // for its last increment.
  std::int64_t counts[4][256] = {};
  const int cols = flat.cols;
  for (int y = 0; y < flat.rows; ++y) {
    const unsigned char* f = flat.ptr<unsigned char>(y);
    int x = 0;
    for (; x + 4 <= cols; x += 4) {
      ++counts[0][f[x]], ++counts[1][f[x + 1]], ++counts[2][f[x + 2]], ++counts[3][f[x + 3]];
    }
    for (; x < cols; ++x) ++counts[0][f[x]];
  }
  Histogram histogram;
  for (int v = 0; v < 256; ++v) histogram[v] = counts[0][v] + counts[1][v] + counts[2][v] + counts[3][v];
  return histogram;
}

// The paper's own noise in the flattened darkness: its median + 6 robust deviations.
double NoiseFloor(const Histogram& histogram, double total) {
  double seen = 0;
  int median = 0;
  for (; median < 255; ++median) {
    seen += histogram[median];
    if (seen >= 0.5 * total) break;
  }
  std::int64_t deviation_count[256] = {};
  for (int v = 0; v < 256; ++v) deviation_count[std::abs(v - median)] += histogram[v];
  seen = 0;
  int mad = 0;
  for (; mad < 255; ++mad) {
    seen += deviation_count[mad];
    if (seen >= 0.5 * total) break;
  }
  return median + 6.0 * 1.4826 * std::max(1, mad);
}

}  // namespace

double OtsuLevel(const std::array<std::int64_t, 256>& histogram) {
  // Otsu's method as cv::threshold computes it (the same sums in the same order, so the same level), without the
  // page-sized mask cv::threshold would also write.
  double total = 0, mu = 0;
  for (int i = 0; i < 256; ++i) total += static_cast<double>(histogram[i]);
  if (total == 0) return 0;
  const double scale = 1.0 / total;
  for (int i = 0; i < 256; ++i) mu += i * static_cast<double>(histogram[i]);
  mu *= scale;
  double mu1 = 0, q1 = 0, max_sigma = 0, level = 0;
  for (int i = 0; i < 256; ++i) {
    const double p = static_cast<double>(histogram[i]) * scale;
    mu1 *= q1;
    q1 += p;
    const double q2 = 1.0 - q1;
    if (std::min(q1, q2) < FLT_EPSILON || std::max(q1, q2) > 1.0 - FLT_EPSILON) continue;
    mu1 = (mu1 + i * p) / q1;
    const double mu2 = (mu - q1 * mu1) / q2;
    const double sigma = q1 * q2 * (mu1 - mu2) * (mu1 - mu2);
    if (sigma > max_sigma) {
      max_sigma = sigma;
      level = i;
    }
  }
  return level;
}

cv::Mat BinarizeInk(const cv::Mat& bgr, std::optional<double> ink_hue_deg, cv::Mat* flattened) {
  cv::Mat flat = Darkness(bgr, ink_hue_deg);
  Flatten(flat, Background(flat));
  // Threshold: Otsu, but never inside the paper's own noise.
  const Histogram levels = CountLevels(flat);
  const double noise_floor = NoiseFloor(levels, static_cast<double>(flat.total()));
  const double level = std::min(200.0, std::max(OtsuLevel(levels), noise_floor));
  cv::Mat ink = WithFaintInk(flat, level, std::max(noise_floor, kFaint * level));
  if (flattened) *flattened = std::move(flat);
  return ink;
}

}  // namespace keysketch::scan::internal
