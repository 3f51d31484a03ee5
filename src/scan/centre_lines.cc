// The ink's centre lines as a graph (scan_internal.h, TraceCentreLines): thinned, traced, and cleaned of what
// thinning makes of a stroke's width.
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// The eight neighbours, clockwise from north: Zhang and Suen's P2 … P9.
const std::array<cv::Point, 8> kAround = {cv::Point{0, -1}, {1, -1}, {1, 0},  {1, 1},
                                          {0, 1},           {-1, 1}, {-1, 0}, {-1, -1}};

// Zhang–Suen thinning ("A fast parallel algorithm for thinning digital patterns", CACM 1984) of a 0/1 image with a
// border of zeros. OpenCV has it only in the contrib modules, whose Debian headers package brings 38 others.
void Thin(cv::Mat* bits) {
  std::vector<cv::Point> on;
  cv::findNonZero(*bits, on);
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<cv::Point> off, kept;
      for (const cv::Point& p : on) {
        std::array<int, 8> n{};
        int count = 0;
        for (int k = 0; k < 8; ++k) count += n[k] = bits->at<unsigned char>(p + kAround[k]);
        int rises = 0;
        for (int k = 0; k < 8; ++k) rises += n[k] == 0 && n[(k + 1) % 8] == 1;
        const bool side = pass == 0 ? n[0] * n[2] * n[4] == 0 && n[2] * n[4] * n[6] == 0
                                    : n[0] * n[2] * n[6] == 0 && n[0] * n[4] * n[6] == 0;
        (count >= 2 && count <= 6 && rises == 1 && side ? off : kept).push_back(p);
      }
      for (const cv::Point& p : off) bits->at<unsigned char>(p) = 0;
      changed = changed || !off.empty();
      on = std::move(kept);
    }
  }
}

int Neighbours(const cv::Mat& bits, cv::Point p) {
  int count = 0;
  for (const cv::Point& d : kAround) count += bits.at<unsigned char>(p + d);
  return count;
}

// Follows a centre line from `first` (a line pixel next to node pixel `from`) to the next node pixel. `visited`
// marks line pixels already traced.
CentreLines::Edge Follow(const cv::Mat& bits, const cv::Mat& cluster, cv::Mat* visited, cv::Point from,
                         cv::Point first) {
  CentreLines::Edge edge{cluster.at<int>(from), -1, {from, first}};
  visited->at<unsigned char>(first) = 1;
  for (cv::Point at = first;;) {
    int next_node = -1;
    cv::Point next(-1, -1);
    for (const cv::Point& d : kAround) {
      const cv::Point q = at + d;
      if (!bits.at<unsigned char>(q) || q == edge.path[edge.path.size() - 2]) continue;
      const int c = cluster.at<int>(q);
      // The node left from is reached again only round a loop, not beside the line's first pixels.
      if (c >= 0 && (c != edge.a || edge.path.size() > 4)) next_node = c, next = q;
      if (c < 0 && !visited->at<unsigned char>(q) && next_node < 0 && next.x < 0) next = q;
    }
    if (next.x < 0) return edge;  // ran into a line traced already: dropped by the caller
    edge.path.push_back(next);
    if (next_node >= 0) {
      edge.b = next_node;
      return edge;
    }
    visited->at<unsigned char>(next) = 1;
    at = next;
  }
}

// Nodes are the pixels with other than two neighbours, clustered by 8-connection; edges the lines between them.
CentreLines Trace(const cv::Mat& bits) {
  cv::Mat node_pixels = cv::Mat::zeros(bits.size(), CV_8U);
  std::vector<cv::Point> on;
  cv::findNonZero(bits, on);
  for (const cv::Point& p : on) node_pixels.at<unsigned char>(p) = Neighbours(bits, p) != 2;
  cv::Mat cluster, stats, centroids;
  const int clusters = cv::connectedComponentsWithStats(node_pixels, cluster, stats, centroids, 8, CV_32S);
  cluster -= 1;  // -1: not a node pixel
  CentreLines lines;
  for (int c = 1; c < clusters; ++c) {
    lines.nodes.push_back({centroids.at<double>(c, 0), centroids.at<double>(c, 1)});
  }
  cv::Mat visited = cv::Mat::zeros(bits.size(), CV_8U);
  for (const cv::Point& p : on) {
    if (cluster.at<int>(p) < 0) continue;
    for (const cv::Point& d : kAround) {
      const cv::Point q = p + d;
      if (!bits.at<unsigned char>(q) || cluster.at<int>(q) >= 0 || visited.at<unsigned char>(q)) continue;
      CentreLines::Edge edge = Follow(bits, cluster, &visited, p, q);
      if (edge.b >= 0) lines.edges.push_back(std::move(edge));
    }
  }
  return lines;
}

}  // namespace

double CentreLines::Length(const Edge& edge) {
  double length = 0;
  for (size_t k = 1; k < edge.path.size(); ++k) length += cv::norm(edge.path[k] - edge.path[k - 1]);
  return length;
}

int CentreLines::Degree(int node) const {
  int degree = 0;
  for (const Edge& e : edges) degree += (e.a == node) + (e.b == node);
  return degree;
}

void CentreLines::Merge(int keep, int drop) {
  nodes[keep] = 0.5 * (nodes[keep] + nodes[drop]);
  for (Edge& e : edges) {
    e.a = e.a == drop ? keep : e.a;
    e.b = e.b == drop ? keep : e.b;
  }
}

std::vector<int> CentreLines::DropUnused() {
  std::vector<int> used(nodes.size(), 0), index(nodes.size(), -1);
  for (const Edge& e : edges) used[e.a] = used[e.b] = 1;
  std::vector<cv::Point2d> kept;
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (!used[n]) continue;
    index[n] = static_cast<int>(kept.size());
    kept.push_back(nodes[n]);
  }
  nodes = std::move(kept);
  for (Edge& e : edges) e.a = index[e.a], e.b = index[e.b];
  return index;
}

namespace {

// One pass of cleaning; true when something changed. A spur (a short line from a branch to an end) is the stroke's
// end or corner as thinning leaves it; a short line between two branches is one branch point thinned apart; a node
// on two lines only is no joint of the graph, so its two lines become one.
bool CleanOnce(CentreLines* lines, double width) {
  auto& edges = lines->edges;
  for (size_t k = 0; k < edges.size(); ++k) {
    const CentreLines::Edge& e = edges[k];
    if (e.a == e.b) continue;
    const int da = lines->Degree(e.a), db = lines->Degree(e.b);
    const double length = CentreLines::Length(e);
    const bool spur = length < 3 * width && std::min(da, db) == 1 && std::max(da, db) >= 3;
    const bool split_branch = length < 1.5 * width && std::min(da, db) >= 3;
    if (!spur && !split_branch) continue;
    const int a = e.a, b = e.b;
    edges.erase(edges.begin() + static_cast<long>(k));
    if (split_branch) lines->Merge(a, b);
    return true;
  }
  for (size_t n = 0; n < lines->nodes.size(); ++n) {
    const int node = static_cast<int>(n);
    std::vector<size_t> at;
    for (size_t k = 0; k < edges.size(); ++k) {
      if (edges[k].a == node || edges[k].b == node) at.push_back(k);
    }
    if (at.size() != 2 || lines->Degree(node) != 2) continue;
    CentreLines::Edge first = edges[at[0]], second = edges[at[1]];
    if (first.b != node) std::swap(first.a, first.b), std::reverse(first.path.begin(), first.path.end());
    if (second.a != node) std::swap(second.a, second.b), std::reverse(second.path.begin(), second.path.end());
    first.path.insert(first.path.end(), second.path.begin() + 1, second.path.end());
    first.b = second.b;
    edges.erase(edges.begin() + static_cast<long>(at[1]));
    edges[at[0]] = std::move(first);
    return true;
  }
  return false;
}

}  // namespace

CentreLines TraceCentreLines(const cv::Mat& ink, double width) {
  cv::Mat bits;
  cv::copyMakeBorder(ink != 0, bits, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  bits /= 255;
  Thin(&bits);
  CentreLines lines = Trace(bits);
  while (CleanOnce(&lines, width)) {
  }
  lines.DropUnused();
  const cv::Point2d border(1, 1);
  for (cv::Point2d& p : lines.nodes) p -= border;
  for (CentreLines::Edge& e : lines.edges) {
    for (cv::Point& p : e.path) p -= cv::Point(1, 1);
  }
  return lines;
}

}  // namespace keysketch::scan::internal
