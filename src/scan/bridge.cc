// Bridging broken strokes (scan_internal.h, BridgeGaps).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

enum class End { kAlong, kRound, kNot };

// Does the piece's ink near `end` run along `direction` (unit, pointing away from the piece) and lie behind it?
// A round blob (a joint dot) may be met from any side.
End EndKind(const cv::Mat& labels, int piece, const cv::Point& end, const cv::Point2d& direction, double radius) {
  const int r = static_cast<int>(std::ceil(radius));
  // The ink's shape is the same seen on a grid: about 25 samples across the disc, every pixel in small ones. A
  // thick stroke's end reaches 190 px, and hundreds of tries a piece would each look at a hundred thousand pixels.
  const int step = std::max(1, r / 12);
  const int from_y = end.y - std::min(r, end.y) / step * step;  // on the grid through `end`, inside the image
  const int from_x = end.x - std::min(r, end.x) / step * step;
  cv::Point2d mean(0, 0);
  std::vector<cv::Point2d> near;
  for (int y = from_y; y <= std::min(labels.rows - 1, end.y + r); y += step) {
    const int* l = labels.ptr<int>(y);
    for (int x = from_x; x <= std::min(labels.cols - 1, end.x + r); x += step) {
      if (l[x] != piece) continue;
      const cv::Point2d p(x - end.x, y - end.y);
      if (p.dot(p) > radius * radius) continue;
      near.push_back(p);
      mean += p;
    }
  }
  if (near.size() < 3) return End::kRound;  // a speck at the end: nothing to say
  mean *= 1.0 / static_cast<double>(near.size());
  double xx = 0, xy = 0, yy = 0;
  for (const cv::Point2d& p : near) {
    const cv::Point2d q = p - mean;
    xx += q.x * q.x, xy += q.x * q.y, yy += q.y * q.y;
  }
  // Principal axis of the ink near the end, and how much longer than wide it is.
  const double trace = xx + yy, det = xx * yy - xy * xy;
  const double gap = std::sqrt(std::max(0.0, trace * trace / 4 - det));
  const double major = trace / 2 + gap, minor = trace / 2 - gap;
  if (major < 4 * std::max(minor, 1e-9)) return End::kRound;  // a dot
  const double angle = 0.5 * std::atan2(2 * xy, xx - yy);
  const cv::Point2d axis(std::cos(angle), std::sin(angle));
  const bool along = std::abs(axis.dot(direction)) >= std::cos(35 * M_PI / 180) && mean.dot(direction) < 0;
  return along ? End::kAlong : End::kNot;
}

// Is the gap from `a` to `b` drawn over in faint ink (`faint`: nonzero at ink and faint ink) nearly all the way: a
// stroke that lightened where the pencil lifted, not paper?
bool FaintAlong(const cv::Mat& faint, cv::Point a, cv::Point b) {
  const int steps = std::max(1, static_cast<int>(std::ceil(cv::norm(b - a))));
  const int misses_allowed = (steps + 1) / 10;
  int misses = 0;
  for (int k = 0; k <= steps && misses <= misses_allowed; ++k) {
    const cv::Point p = a + (b - a) * (static_cast<double>(k) / steps);
    bool near = false;
    for (int dy = -1; dy <= 1 && !near; ++dy) {
      for (int dx = -1; dx <= 1 && !near; ++dx) {
        const int x = p.x + dx, y = p.y + dy;
        near = x >= 0 && y >= 0 && x < faint.cols && y < faint.rows && faint.at<unsigned char>(y, x) != 0;
      }
    }
    misses += !near;
  }
  return misses <= misses_allowed;
}

// How far bridges reach: the stroke's width, the longest plain gap, the longest gap drawn over in faint ink.
struct Reach {
  double width, plain, longest;
};

struct Candidate {
  double gap = std::numeric_limits<double>::max();
  cv::Point a, b;
};

// The pixels of `piece` within `roi` in raster order (as DIST_LABEL_PIXEL numbers them, from 1), page coordinates.
std::vector<cv::Point> PiecePixels(const cv::Mat& local, const cv::Rect& roi, int piece) {
  std::vector<cv::Point> pixels;
  for (int y = 0; y < local.rows; ++y) {
    const int* l = local.ptr<int>(y);
    for (int x = 0; x < local.cols; ++x) {
      if (l[x] == piece) pixels.emplace_back(roi.x + x, roi.y + y);
    }
  }
  return pixels;
}

// The shortest gap from `piece` to another piece, shorter than `shorter_than`, whose two ends line up (a line's
// end meets a line or a dot); none (gap at its maximum) when there is no such gap.
Candidate GapFrom(const cv::Mat& labels, const cv::Mat& stats, int piece, const Reach& reach, const cv::Mat& faint,
                  double shorter_than) {
  // Only pixels within the longest gap of the piece's box can close a gap to it.
  const int reach_px = static_cast<int>(std::ceil(reach.longest)) + 2;
  const cv::Rect box(stats.at<int>(piece, cv::CC_STAT_LEFT), stats.at<int>(piece, cv::CC_STAT_TOP),
                     stats.at<int>(piece, cv::CC_STAT_WIDTH), stats.at<int>(piece, cv::CC_STAT_HEIGHT));
  const cv::Rect roi =
      cv::Rect(box.x - reach_px, box.y - reach_px, box.width + 2 * reach_px, box.height + 2 * reach_px) &
      cv::Rect(0, 0, labels.cols, labels.rows);
  const cv::Mat local = labels(roi);
  // Every pixel's distance to this piece, and which of its pixels is nearest.
  const cv::Mat not_piece = local != piece;
  cv::Mat distance, nearest;
  cv::distanceTransform(not_piece, distance, nearest, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  const std::vector<cv::Point> piece_pixels = PiecePixels(local, roi, piece);
  // Other pieces' pixels near this one, nearest first; the nearest that is a gap's end wins. Each pair of pieces
  // is looked at from both sides: a pixel's nearest partner may be a dot beside the stroke that it continues.
  // Each is one number that orders them by gap and then by place: the gap's bits (a distance is not negative, so
  // its bits order as an unsigned integer does) above the pixel's index in `labels`.
  std::vector<uint64_t> near;
  for (int y = 0; y < local.rows; ++y) {
    const int* l = local.ptr<int>(y);
    const float* d = distance.ptr<float>(y);
    for (int x = 0; x < local.cols; ++x) {
      if (l[x] > 0 && l[x] != piece && d[x] <= reach.longest && d[x] < shorter_than) {
        uint32_t bits;
        std::memcpy(&bits, &d[x], sizeof bits);
        near.push_back(static_cast<uint64_t>(bits) << 32 |
                       static_cast<uint32_t>((roi.y + y) * labels.cols + roi.x + x));
      }
    }
  }
  // At most 512 tries a piece, nearest first: a figure's pieces meet at a handful of gaps, and each try looks at
  // the ink around both ends, so the tries bound the work on any page (4000 once took 15 s on a fuzzed 6000 × 800
  // page under the sanitizers). So only the nearest few thousand are ever looked at, of what may be a quarter of a
  // million pixels (a long line beside another): they are picked out in batches, each batch then sorted.
  constexpr size_t kBatch = 8192;
  int tries = 0, faint_looks = 0;
  for (size_t i = 0, sorted = 0; i < near.size(); ++i) {
    if (i == sorted) {
      const auto first = near.begin() + static_cast<std::ptrdiff_t>(i);
      const auto last = near.begin() + static_cast<std::ptrdiff_t>(std::min(near.size(), i + kBatch));
      std::nth_element(first, last - 1, near.end());
      std::sort(first, last);
      sorted = static_cast<size_t>(last - near.begin());
    }
    float gap;
    const auto bits = static_cast<uint32_t>(near[i] >> 32), index = static_cast<uint32_t>(near[i]);
    std::memcpy(&gap, &bits, sizeof bits);
    const cv::Point a(static_cast<int>(index % static_cast<uint32_t>(labels.cols)),
                      static_cast<int>(index / static_cast<uint32_t>(labels.cols)));
    const int k = nearest.at<int>(a - roi.tl()) - 1;
    if (k < 0 || k >= static_cast<int>(piece_pixels.size())) continue;
    const cv::Point b = piece_pixels[k];
    // A gap longer than a plain one is looked at only where faint ink runs along it; the test is cheaper than
    // the ends', and keeps the tries for the gaps that may be strokes. At most 4096 such looks a piece.
    if (gap > reach.plain) {
      if (++faint_looks > 4096) break;
      if (!FaintAlong(faint, a, b)) continue;
    }
    if (++tries > 512) break;
    const cv::Point2d along = cv::Point2d(b - a) * (1.0 / std::max(1e-9, cv::norm(b - a)));
    // The ink near each end tells its direction; past eight widths it would take in the next bone too.
    const double ends = std::max(3 * reach.width, std::min(8 * reach.width, static_cast<double>(gap)));
    // Two dots apart are two joints, not a faded stroke.
    const End at_a = EndKind(labels, labels.at<int>(a), a, along, ends), at_b = EndKind(labels, piece, b, -along, ends);
    if (at_a == End::kNot || at_b == End::kNot || (at_a == End::kRound && at_b == End::kRound)) continue;
    return {gap, a, b};
  }
  return {};
}

}  // namespace

std::vector<Bridge> BridgeGaps(cv::Mat* ink, double max_gap_px, const cv::Mat& faint, double max_faded_px) {
  std::vector<Bridge> bridges;
  Reach reach;
  reach.width = StrokeWidth(*ink);
  reach.plain = std::min(max_gap_px, 8 * reach.width);
  // Faded gaps are bounded by stroke widths too: the work grows with the reach, and a stroke does not lighten for
  // more than a few dozen of its widths.
  reach.longest = faint.empty() ? reach.plain : std::max(reach.plain, std::min(max_faded_px, 32 * reach.width));
  for (int round = 0; round < 32; ++round) {
    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats(*ink, labels, stats, centroids, 8, CV_32S);
    // Background and one piece: done. Dozens of pieces are not a stroke that skipped but scattered ink (noise,
    // hatching): left as they are, and bounded work for any page.
    if (count <= 2 || count > 25) break;
    Candidate best;  // the shortest gap over all pieces
    for (int piece = 1; piece < count; ++piece) {
      const Candidate c = GapFrom(labels, stats, piece, reach, faint, best.gap);
      if (c.gap < best.gap) best = c;
    }
    if (best.gap == std::numeric_limits<double>::max()) break;
    cv::line(*ink, best.a, best.b, 255, std::max(1, static_cast<int>(std::lround(reach.width / 2))), cv::LINE_8);
    bridges.push_back({cv::Point2d(best.a), cv::Point2d(best.b)});
  }
  return bridges;
}

cv::Mat WithBridges(const cv::Mat& ink, const std::vector<Bridge>& bridges, double width_px) {
  if (bridges.empty()) return ink;
  cv::Mat out = ink.clone();
  const int thickness = std::max(1, static_cast<int>(std::lround(width_px)));
  for (const Bridge& b : bridges) cv::line(out, b.from, b.to, 255, thickness, cv::LINE_8);
  return out;
}

}  // namespace keysketch::scan::internal
