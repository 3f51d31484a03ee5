// Joint dots: distance-transform threshold chosen in one union-find pass, and the paper's repeated erosion.
#include <algorithm>
#include <boost/sort/spreadsort/integer_sort.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// Centroid of each region of {dist > t}, after dilating the region by a disc of radius t (the ink's opening by
// that disc, restricted to the region): the dot as drawn, without the lines' stubs.
// Also each region's depth (radius as drawn) and the largest spread: the dot's area as drawn over that of a round
// dot as deep, π R². Measured on the opened dot, not on {dist > t}, whose area is π (R − t)² for a round dot: a
// dot only a little deeper than t made that ratio large on dots 1.1 wide for their depth.
// Only ink pixels are seeds: the distance of paper is not trusted (OpenCV 4.6 gives some of it 1, see below).
// A region is kept when it holds one of the pixels `peaks` (indices into `ink`): the peaks that stand out.
std::vector<cv::Point2d> OpenedCentroids(const cv::Mat& ink, const cv::Mat& dist, double t,
                                         const std::vector<int>& peaks, int* count, std::vector<double>* radii,
                                         double* spread) {
  const cv::Mat seeds = (dist > t) & ink;
  cv::Mat labels;
  const std::vector<PieceBox> regions = LabelPieces(seeds, &labels);
  const int n = static_cast<int>(regions.size());
  std::vector<bool> kept(static_cast<size_t>(n), false);
  for (const int p : peaks) kept[static_cast<size_t>(labels.at<int>(p / ink.cols, p % ink.cols))] = true;
  kept[0] = false;
  *count = static_cast<int>(std::count(kept.begin(), kept.end(), true));
  const int r = std::max(0, static_cast<int>(std::floor(t)));
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1});
  std::vector<cv::Point2d> out;
  for (int i = 1; i < n; ++i) {
    if (!kept[static_cast<size_t>(i)]) continue;
    const cv::Rect& seed = regions[static_cast<size_t>(i)].box;
    const cv::Rect box(seed.x - r - 1, seed.y - r - 1, seed.width + 2 * r + 2, seed.height + 2 * r + 2);
    const cv::Rect inside = box & cv::Rect(0, 0, dist.cols, dist.rows);
    cv::Mat region = labels(inside) == i;
    double deepest = 0;
    cv::minMaxLoc(dist(inside), nullptr, &deepest, nullptr, nullptr, region);
    radii->push_back(deepest);
    cv::Mat dot;
    cv::dilate(region, dot, disc);
    const cv::Moments m = cv::moments(dot, true);
    *spread = std::max(*spread, m.m00 / (CV_PI * std::max(1.0, deepest * deepest)));
    out.emplace_back(inside.x + m.m10 / m.m00, inside.y + m.m01 / m.m00);  // the region is not empty, nor its dot
  }
  return out;
}

}  // namespace

cv::Mat DistanceToPaper(const cv::Mat& ink) {
  CV_Assert(ink.type() == CV_8U);
  cv::Mat dist;
  // OpenCV 4.6's DIST_MASK_PRECISE is wrong past column 4096 (opencv/opencv#22732, fixed in 4.8): paper pixels get
  // 1 or √2 and ink is off by up to 0.41. Narrower masks keep OpenCV's transform, as measured in docs/scanning.md.
  if (ink.cols <= 4096) {
    cv::distanceTransform(ink, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    return dist;
  }
  // Exact transform of Felzenszwalb and Huttenlocher: per column the distance to the nearest paper pixel along it
  // (kept in `dist`, exact integers), then per row the lower envelope of the parabolas (x − p)² + g(p)².
  const int rows = ink.rows, cols = ink.cols;
  const float far = static_cast<float>(rows + cols);  // no paper in the column: farther than any paper could be
  dist.create(ink.size(), CV_32F);
  for (int y = 0; y < rows; ++y) {
    const unsigned char* in = ink.ptr<unsigned char>(y);
    const float* above = y > 0 ? dist.ptr<float>(y - 1) : nullptr;
    float* out = dist.ptr<float>(y);
    for (int x = 0; x < cols; ++x) out[x] = !in[x] ? 0.0f : above ? std::min(far, above[x] + 1) : far;
  }
  for (int y = rows - 2; y >= 0; --y) {
    const float* below = dist.ptr<float>(y + 1);
    float* out = dist.ptr<float>(y);
    for (int x = 0; x < cols; ++x) out[x] = std::min(out[x], below[x] + 1);
  }
  std::vector<double> f(cols), z(cols + 1);
  std::vector<int> v(cols);
  for (int y = 0; y < rows; ++y) {
    float* out = dist.ptr<float>(y);
    for (int x = 0; x < cols; ++x) f[x] = static_cast<double>(out[x]) * out[x];
    int k = 0;
    v[0] = 0;
    z[0] = -HUGE_VAL;
    z[1] = HUGE_VAL;
    for (int q = 1; q < cols; ++q) {
      double s = 0;
      for (;; --k) {  // k ≥ 0 always: z[0] is −∞
        const int p = v[k];
        const double dq = q, dp = p;
        s = ((f[q] + dq * dq) - (f[p] + dp * dp)) / (2.0 * (dq - dp));
        if (s > z[k]) break;
      }
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = HUGE_VAL;
    }
    for (int q = 0, j = 0; q < cols; ++q) {
      while (z[j + 1] < q) ++j;
      const double dx = q - v[j];
      out[q] = static_cast<float>(std::sqrt(dx * dx + f[v[j]]));
    }
  }
  return dist;
}

// Four times the median depth of ink pixels (along a line of width w the depths run evenly from 0 to w/2; the dots
// are a small share of a figure's ink), from the padded mask and its DistanceToPaper.
double StrokeWidthFromDepth(const cv::Mat& padded, const cv::Mat& depth) {
  std::vector<float> depths;
  for (int y = 1; y + 1 < padded.rows; ++y) {
    const unsigned char* m = padded.ptr<unsigned char>(y);
    const float* d = depth.ptr<float>(y);
    for (int x = 1; x + 1 < padded.cols; ++x) {
      if (m[x]) depths.push_back(d[x]);
    }
  }
  if (depths.empty()) return 1;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return std::max(1.0, 4.0 * depths[depths.size() / 2]);
}

double StrokeWidth(const cv::Mat& ink) {
  cv::Mat padded;
  cv::copyMakeBorder(ink, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  return StrokeWidthFromDepth(padded, DistanceToPaper(padded));
}

namespace {

using Peak = InkDepth::Peak;

// Does the peak stand `prominence` above its saddle? A region that never runs into deeper ink (a piece of its own)
// always does.
bool Stands(const Peak& peak, double prominence) { return peak.saddle == 0 || peak.top - peak.saddle >= prominence; }

// Every region's peak and saddle, from the deepest pixel down (union-find over the ink pixels of `padded`, the ink
// with a border of paper, whose distance to paper is `dist`).
std::vector<Peak> Peaks(const cv::Mat& padded, const cv::Mat& dist) {
  // The ink is the mask's, not {dist > 0}: a distance transform that errs on paper must not make it ink.
  const int w = dist.cols, h = dist.rows;
  CV_Assert(padded.isContinuous() && dist.isContinuous());
  // Deepest first, by a radix sort: a page's figure has a million ink pixels, and the order within a level does
  // not change what it joins. Distances are not negative, so their bits order as unsigned integers do; inverted,
  // the deepest come first. Each key carries its pixel's index in the low half.
  std::vector<uint64_t> keyed;
  keyed.reserve(cv::countNonZero(padded));
  const float* d = dist.ptr<float>(0);
  const unsigned char* inked = padded.ptr<unsigned char>(0);
  const auto pixels = static_cast<uint32_t>(padded.total());  // not inlined: per pixel, 16 M instructions a page
  for (uint32_t i = 0; i < pixels; ++i) {
    if (!inked[i]) continue;
    uint32_t bits;
    std::memcpy(&bits, &d[i], sizeof bits);
    keyed.push_back(static_cast<uint64_t>(~bits) << 32 | i);
  }
  boost::sort::spreadsort::integer_sort(keyed.begin(), keyed.end());
  std::vector<int> parent(dist.total(), -1);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  // A root's region's peak is its first pixel, the root itself: the deeper root stays the root.
  std::vector<Peak> peaks;
  for (const uint64_t key : keyed) {
    const int p = static_cast<int>(key & 0xffffffffu), px = p % w, py = p / w;
    parent[p] = p;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        // Bounded by coordinates, not by trusting the border to be paper: a row's end is no neighbour of the next.
        const int qx = px + dx, qy = py + dy;
        if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
        const int q = qy * w + qx;
        if (parent[q] < 0) continue;
        int a = find(p), b = find(q);
        if (a == b) continue;
        // The later-sorted root is the shallower (or as deep, sorted after): it ends here.
        if (d[a] > d[b] || (d[a] == d[b] && a != p && b == p)) std::swap(a, b);
        if (a != p) peaks.push_back({d[a], d[p], a});
        parent[a] = b;
      }
    }
  }
  for (const uint64_t key : keyed) {
    const int p = static_cast<int>(key & 0xffffffffu);
    if (parent[p] == p) peaks.push_back({d[p], 0, p});
  }
  return peaks;
}

struct Run {
  int count = 0;
  double low = 0, high = 0;
};

// The thresholds t merged into runs with one count of regions of {dist > t} among the peaks that stand at least
// `prominence` above their saddles, deepest first. A peak counts for t in [saddle, top).
std::vector<Run> RunsOfCounts(const std::vector<Peak>& peaks, double prominence) {
  std::vector<float> tops, saddles;
  for (const Peak& p : peaks) {
    if (!Stands(p, prominence)) continue;
    tops.push_back(p.top);
    saddles.push_back(p.saddle);
  }
  std::vector<float> breaks = tops;
  breaks.insert(breaks.end(), saddles.begin(), saddles.end());
  const auto deepest_first = [](float a, float b) { return a > b; };
  for (std::vector<float>* v : {&tops, &saddles, &breaks}) std::sort(v->begin(), v->end(), deepest_first);
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  // For t in [breaks[k+1], breaks[k]) no top or saddle lies strictly inside, so a peak counts when its top is at
  // least breaks[k] and its saddle not: its saddle at or above breaks[k] means its top is too.
  std::vector<Run> runs;
  size_t above_top = 0, above_saddle = 0;
  for (size_t k = 0; k < breaks.size(); ++k) {
    const double high = breaks[k], low = k + 1 < breaks.size() ? breaks[k + 1] : 0.0;
    while (above_top < tops.size() && tops[above_top] >= high) ++above_top;
    while (above_saddle < saddles.size() && saddles[above_saddle] >= high) ++above_saddle;
    const int count = static_cast<int>(above_top - above_saddle);
    if (low >= high) continue;
    if (!runs.empty() && runs.back().count == count) {
      runs.back().low = low;
    } else {
      runs.push_back({count, low, high});
    }
  }
  return runs;
}

}  // namespace

InkDepth::InkDepth(const cv::Mat& ink) {
  cv::copyMakeBorder(ink, padded_, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  dist_ = DistanceToPaper(padded_);
  stroke_width_px_ = StrokeWidthFromDepth(padded_, dist_);
  peaks_ = Peaks(padded_, dist_);
}

JointRegions InkDepth::Regions(int joint_count, double prominence) const {
  JointRegions result;
  result.stroke_width_px = stroke_width_px_;
  const double prominence_px = prominence * stroke_width_px_ / 2;
  const std::vector<Run> runs = RunsOfCounts(peaks_, prominence_px);
  const Run* best = nullptr;
  const Run* longest_other = nullptr;
  for (const Run& run : runs) {
    if (run.count == joint_count && (!best || run.high - run.low > best->high - best->low)) best = &run;
    if (run.count >= 2 && (!longest_other || run.high - run.low > longest_other->high - longest_other->low)) {
      longest_other = &run;
    }
  }
  // The wanted count must be a stable reading of the ink, not a level where one dot happens to split in two (two
  // dots drawn over each other, and lines meeting beside a third, once gave 15 regions for 0.45 px of depth against
  // 14 for 4 px): its run at least a quarter as long as the longest.
  auto length = [](const Run* r) { return r->high - r->low; };
  const Run* chosen = best && 4 * length(best) >= length(longest_other) ? best : longest_other;
  if (!chosen) {
    result.count = runs.empty() ? 0 : 1;
    return result;
  }
  result.threshold_px = 0.5 * (chosen->low + chosen->high);
  std::vector<int> standing;
  for (const Peak& p : peaks_) {
    if (Stands(p, prominence_px) && p.top > result.threshold_px) standing.push_back(p.pixel);
  }
  result.centres_px =
      OpenedCentroids(padded_, dist_, result.threshold_px, standing, &result.count, &result.radii_px, &result.spread);
  for (cv::Point2d& c : result.centres_px) c -= cv::Point2d(1, 1);  // undo the border
  result.ok = result.count == joint_count;
  return result;
}

JointRegions FindJointsByDistance(const cv::Mat& ink, int joint_count, double prominence) {
  return InkDepth(ink).Regions(joint_count, prominence);
}

JointRegions FindJointsByErosion(const cv::Mat& ink, int joint_count) {
  JointRegions result;
  const cv::Mat step = cv::getStructuringElement(cv::MORPH_CROSS, {3, 3});
  cv::Mat current = ink.clone();
  for (int erosions = 0; cv::countNonZero(current) > 0; ++erosions) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(current, labels, stats, centroids, 8, CV_32S) - 1;
    if (n == joint_count) {
      result.ok = true;
      result.count = n;
      result.threshold_px = erosions;
      for (int i = 1; i <= n; ++i)
        result.centres_px.emplace_back(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
      return result;
    }
    result.count = n;
    cv::erode(current, current, step);
  }
  return result;
}

}  // namespace keysketch::scan::internal
