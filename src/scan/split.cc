// Page ink → one group per figure, in reading order.
#include <algorithm>
#include <array>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {

std::vector<InkGroup> SplitInk(const cv::Mat& ink, std::vector<cv::Rect>* borders) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(ink, labels, stats, centroids, 8, CV_32S);
  auto box_of = [&](int i) {
    return cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                    stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
  };
  auto touches_edge = [&](const cv::Rect& r) {
    return r.x == 0 || r.y == 0 || r.x + r.width == ink.cols || r.y + r.height == ink.rows;
  };
  // Ink covering half of one of the image's edges is the page's or the scanner's border, a table's edge or a
  // shadow's rim: never a figure (one touches the edge at a few places), and it would swallow the figures near it.
  std::vector<std::array<int, 4>> on_edge(n, {0, 0, 0, 0});  // pixels on the top, bottom, left, right edge
  for (int x = 0; x < ink.cols; ++x) ++on_edge[labels.at<int>(0, x)][0], ++on_edge[labels.at<int>(ink.rows - 1, x)][1];
  for (int y = 0; y < ink.rows; ++y) ++on_edge[labels.at<int>(y, 0)][2], ++on_edge[labels.at<int>(y, ink.cols - 1)][3];
  auto along_edge = [&](int i) {
    const auto& e = on_edge[i];
    return 2 * std::max(e[0], e[1]) >= ink.cols || 2 * std::max(e[2], e[3]) >= ink.rows;
  };
  int largest = 0;
  for (int i = 1; i < n; ++i) {
    if (!along_edge(i)) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  }
  std::vector<int> kept;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < std::max(12.0, 0.02 * largest)) continue;  // a speck
    if (along_edge(i)) {
      if (borders) borders->push_back(box_of(i));
    } else {
      kept.push_back(i);
    }
  }
  auto grown = [](cv::Rect r) {
    const int g = std::max(2, std::max(r.width, r.height) / 10);
    return cv::Rect(r.x - g, r.y - g, r.width + 2 * g, r.height + 2 * g);
  };
  // Union pieces whose grown boxes touch.
  std::vector<int> parent(kept.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t a = 0; a < kept.size(); ++a) {
    for (size_t b = a + 1; b < kept.size(); ++b) {
      // Ink at the edge (a shadow's rim, a cut-off figure) joins a figure only when their boxes overlap as drawn.
      const cv::Rect ra = box_of(kept[a]), rb = box_of(kept[b]);
      const bool near =
          touches_edge(ra) || touches_edge(rb) ? (ra & rb).area() > 0 : (grown(ra) & grown(rb)).area() > 0;
      if (near) parent[find(a)] = find(b);
    }
  }
  std::vector<InkGroup> groups;
  std::vector<int> group_of_root(kept.size(), -1);
  std::vector<std::vector<int>> members;
  for (size_t a = 0; a < kept.size(); ++a) {
    const int root = find(static_cast<int>(a));
    if (group_of_root[root] < 0) {
      group_of_root[root] = static_cast<int>(groups.size());
      groups.push_back({box_of(kept[a]), {}, 0, false});
      members.emplace_back();
    }
    InkGroup& g = groups[group_of_root[root]];
    g.box |= box_of(kept[a]);
    ++g.pieces;
    members[group_of_root[root]].push_back(kept[a]);
  }
  // Groups under 2% of the page's longer side (70 px at A4 300 dpi) are specks too: no figure that small has
  // dots a reader can tell apart.
  const int smallest = std::max(ink.cols, ink.rows) / 50;
  for (size_t g = groups.size(); g-- > 0;) {
    if (std::max(groups[g].box.width, groups[g].box.height) < smallest) {
      groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(g));
      members.erase(members.begin() + static_cast<std::ptrdiff_t>(g));
    }
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    const cv::Rect box = groups[g].box;
    groups[g].touches_edge = touches_edge(box);
    groups[g].ink = cv::Mat::zeros(box.size(), CV_8U);
    for (int y = 0; y < box.height; ++y) {
      const int* l = labels.ptr<int>(box.y + y) + box.x;
      unsigned char* out = groups[g].ink.ptr<unsigned char>(y);
      for (int x = 0; x < box.width; ++x) {
        if (l[x] != 0 && std::find(members[g].begin(), members[g].end(), l[x]) != members[g].end()) out[x] = 255;
      }
    }
  }
  // Reading order: a figure starts a new row unless it overlaps the current row's vertical span by half its height.
  std::sort(groups.begin(), groups.end(), [](const InkGroup& a, const InkGroup& b) { return a.box.y < b.box.y; });
  std::vector<std::vector<InkGroup>> rows;
  int row_top = 0, row_bottom = -1;
  for (InkGroup& g : groups) {
    const int overlap = std::min(row_bottom, g.box.y + g.box.height) - std::max(row_top, g.box.y);
    if (rows.empty() || overlap < g.box.height / 2) {
      rows.emplace_back();
      row_top = g.box.y;
      row_bottom = g.box.y + g.box.height;
    } else {
      row_bottom = std::max(row_bottom, g.box.y + g.box.height);
    }
    rows.back().push_back(std::move(g));
  }
  std::vector<InkGroup> ordered;
  for (auto& row : rows) {
    std::sort(row.begin(), row.end(), [](const InkGroup& a, const InkGroup& b) { return a.box.x < b.box.x; });
    for (InkGroup& g : row) ordered.push_back(std::move(g));
  }
  return ordered;
}

}  // namespace keysketch::scan::internal
