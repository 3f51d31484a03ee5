// Figures drawn without dots (scan_internal.h, ReadDotless): joints where the centre lines end, branch and bend,
// the head where they close a round loop, as the app reads pen strokes (app/figure_editing.h).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// A loop is a head when its area is at least this share of a circle's of the same perimeter (a circle 1, a square
// 0.79); an arm closing on the body makes a long thin loop.
constexpr double kMinHeadRoundness = 0.55;
// Ink this many times as deep as the lines' middle is a dot. Drawn dots are 2.5–4 times as wide as the lines, but
// at 150 dpi a 3.4 px dot on a 2.3 px line measures only 1.1–2 times as deep (the ink as read is wider than drawn,
// and pixels round both up); pencil pressing harder widens a line by 1.4 at most.
constexpr double kDotDepth = 1.5;

std::string At(cv::Point2d p, cv::Point origin) {
  return "(x " + std::to_string(std::lround(p.x + origin.x)) + ", y " + std::to_string(std::lround(p.y + origin.y)) +
         " px)";
}

struct Holes {
  cv::Mat filled;              // the ink with holes too small to be a head filled in
  std::vector<cv::Mat> loops;  // masks of the holes that are not (crop size)
};

Holes FindHoles(const cv::Mat& ink, double width) {
  cv::Mat paper;
  cv::copyMakeBorder(ink == 0, paper, 1, 1, 1, 1, cv::BORDER_CONSTANT, 255);
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(paper, labels, stats, centroids, 4, CV_32S);
  const int outside = labels.at<int>(0, 0);
  const double head_area = M_PI * (1.5 * width) * (1.5 * width);
  std::vector<int> loop_of(static_cast<size_t>(count), -1);  // label → index among the loops; -2: filled in
  Holes holes{ink != 0, {}};
  for (int k = 1; k < count; ++k) {
    if (k == outside) continue;
    if (stats.at<int>(k, cv::CC_STAT_AREA) < head_area) {
      loop_of[k] = -2;
    } else {
      loop_of[k] = static_cast<int>(holes.loops.size());
      holes.loops.push_back(cv::Mat::zeros(ink.size(), CV_8U));
    }
  }
  for (int y = 0; y < ink.rows; ++y) {
    const int* label = labels.ptr<int>(y + 1) + 1;
    for (int x = 0; x < ink.cols; ++x) {
      const int as = label[x] > 0 ? loop_of[label[x]] : -1;
      if (as == -2) holes.filled.at<unsigned char>(y, x) = 255;
      if (as >= 0) holes.loops[as].at<unsigned char>(y, x) = 255;
    }
  }
  return holes;
}

// Replaces the lines round `hole` by one node at its centre: a line reaching the loop ends there, and a branch
// point on the loop (the arms drawn from where the head sits) is joined to it. Empty when done, else why not.
std::string CollapseHead(CentreLines* lines, const cv::Mat& hole, double width, cv::Point origin, int* head_node) {
  std::vector<std::vector<cv::Point>> outline;
  cv::findContours(hole.clone(), outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const cv::Moments m = cv::moments(hole, true);
  const cv::Point2d centre(m.m10 / m.m00, m.m01 / m.m00);
  const double perimeter = outline.empty() ? 0 : cv::arcLength(outline[0], true);
  if (perimeter <= 0 || 4 * M_PI * m.m00 / (perimeter * perimeter) < kMinHeadRoundness) {
    return "its lines close a loop round " + At(centre, origin) + " that is not a round head";
  }
  cv::Mat distance;
  cv::distanceTransform(hole == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<int> ring_nodes;
  auto& edges = lines->edges;
  for (size_t k = 0; k < edges.size();) {
    const auto near = std::count_if(edges[k].path.begin(), edges[k].path.end(),
                                    [&](cv::Point p) { return distance.at<float>(p) <= width + 1.5; });
    if (10 * near < 8 * static_cast<long>(edges[k].path.size())) {
      ++k;
      continue;
    }
    ring_nodes.push_back(edges[k].a);
    ring_nodes.push_back(edges[k].b);
    edges.erase(edges.begin() + static_cast<long>(k));
  }
  if (ring_nodes.empty()) return "its lines close a loop round " + At(centre, origin) + " that could not be traced";
  const int head = static_cast<int>(lines->nodes.size());
  lines->nodes.push_back(centre);
  std::sort(ring_nodes.begin(), ring_nodes.end());
  ring_nodes.erase(std::unique(ring_nodes.begin(), ring_nodes.end()), ring_nodes.end());
  for (const int r : ring_nodes) {
    const int degree = lines->Degree(r);
    if (degree == 1) {
      lines->Merge(head, r);
      lines->nodes[head] = centre;
    } else if (degree >= 2) {
      edges.push_back({r, head, {cv::Point(lines->nodes[r]), cv::Point(centre)}});
    }
  }
  *head_node = lines->DropUnused()[head];
  return "";
}

// Each branch point moved to where the lines meeting there, as drawn a little way off it, cross (least squares):
// where two strokes meet at a small angle their ink runs together, and the thinned lines join only where it parts.
void PlaceBranchPoints(CentreLines* lines, double width) {
  for (size_t n = 0; n < lines->nodes.size(); ++n) {
    const int node = static_cast<int>(n);
    if (lines->Degree(node) < 3) continue;
    cv::Matx22d a = cv::Matx22d::zeros();
    cv::Vec2d b(0, 0);
    int fitted = 0;
    for (const CentreLines::Edge& edge : lines->edges) {
      if ((edge.a == node) == (edge.b == node)) continue;  // not at the node, or a loop
      std::vector<cv::Point> path = edge.path;
      if (edge.b == node) std::reverse(path.begin(), path.end());
      const double length = CentreLines::Length(edge);
      const double from = std::min(2 * width, length / 4), to = std::min(10 * width, 3 * length / 4);
      std::vector<cv::Point2f> near;
      double along = 0;
      for (size_t k = 1; k < path.size() && along <= to; ++k) {
        along += cv::norm(path[k] - path[k - 1]);
        if (along >= from) near.emplace_back(path[k]);
      }
      if (near.size() < 3) continue;
      cv::Vec4f line;
      cv::fitLine(near, line, cv::DIST_L2, 0, 0.01, 0.01);
      const cv::Matx22d across =
          cv::Matx22d::eye() - cv::Matx22d(line[0] * line[0], line[0] * line[1], line[0] * line[1], line[1] * line[1]);
      a += across;
      b += across * cv::Vec2d(line[2], line[3]);
      ++fitted;
    }
    if (fitted < 2 || std::abs(cv::determinant(a)) < 1e-3) continue;
    const cv::Vec2d x = a.inv() * b;
    if (cv::norm(cv::Point2d(x[0], x[1]) - lines->nodes[n]) <= 4 * width) lines->nodes[n] = {x[0], x[1]};
  }
}

// Branch points that PlaceBranchPoints brought within 2 stroke widths of each other, on one short line, are one:
// an arm drawn from just below the neck's end. Returns the old → new node indices.
std::vector<int> MergeCloseBranchPoints(CentreLines* lines, double width) {
  auto& edges = lines->edges;
  for (size_t k = 0; k < edges.size();) {
    const int a = edges[k].a, b = edges[k].b;
    const bool close = a != b && cv::norm(lines->nodes[a] - lines->nodes[b]) < 2 * width && lines->Degree(a) >= 3 &&
                       lines->Degree(b) >= 3;
    if (!close) {
      ++k;
      continue;
    }
    edges.erase(edges.begin() + static_cast<long>(k));
    lines->Merge(a, b);
    k = 0;
  }
  return lines->DropUnused();
}

// The joints found along one line of the drawing, or why there are none.
struct LimbJoints {
  std::vector<cv::Point2d> joints;  // from the line's start to its end
  std::string why;
};

// The arc length along the line of its point nearest `p`.
double ArcAt(const std::vector<cv::Point2d>& line, cv::Point2d p) {
  double arc = 0, best_arc = 0, best = cv::norm(line[0] - p);
  for (size_t k = 1; k < line.size(); ++k) {
    arc += cv::norm(line[k] - line[k - 1]);
    if (cv::norm(line[k] - p) < best) best = cv::norm(line[k] - p), best_arc = arc;
  }
  return best_arc;
}

// The joints along a line with `count` joints between its ends in the template: the dots drawn on it and its
// clear bends (a bend at a dot is that dot), as many as the template's. A line straight where the template has a
// joint and no dot there is refused: where a straight limb would bend is not in the drawing.
LimbJoints JointsAlong(const std::vector<cv::Point2d>& line, const std::vector<cv::Point2d>& dots, int count,
                       double width, const std::string& where, const std::string& template_name) {
  std::vector<cv::Point2d> bends;
  for (int n = count + 1; n >= 1 && bends.empty(); --n) {
    std::vector<cv::Point2d> tried = Bends(line, n, width);
    if (static_cast<int>(tried.size()) == n && ClearBends(line, tried, width)) bends = std::move(tried);
  }
  LimbJoints limb{dots, ""};
  for (const cv::Point2d& b : bends) {
    const bool at_dot =
        std::any_of(dots.begin(), dots.end(), [&](cv::Point2d d) { return cv::norm(d - b) < 3 * width; });
    if (!at_dot) limb.joints.push_back(b);
  }
  std::sort(limb.joints.begin(), limb.joints.end(),
            [&](cv::Point2d p, cv::Point2d q) { return ArcAt(line, p) < ArcAt(line, q); });
  const int found = static_cast<int>(limb.joints.size());
  const auto joints = [](int n) { return std::to_string(n) + (n == 1 ? " joint" : " joints"); };
  if (found > count) {
    limb.why = "the line " + where + " bends in more places than the " + joints(count) + " template `" + template_name +
               "` has along it";
  } else if (found < count) {
    limb.why = "the line " + where + " runs straight where template `" + template_name + "` has " +
               joints(count - found) + ": bend it there or draw a dot at the joint";
  }
  return limb;
}

// The median depth of the path's points from arc length `from` to `to`, or 0 when there are none.
double MedianDepth(const std::vector<cv::Point>& path, const std::vector<double>& arc, const cv::Mat& depth,
                   double from, double to) {
  std::vector<float> d;
  for (size_t k = 0; k < path.size(); ++k) {
    if (arc[k] >= from && arc[k] <= to) d.push_back(depth.at<float>(path[k]));
  }
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// The dots drawn on a line: the deepest points of its ink (in `depth`, the distance to paper) kDotDepth times as
// deep as the lines' middle (`line_depth`) and as the line just beside them on both sides (a line the pen pressed
// harder along is as deep beside), 3 stroke widths or more from the line's ends (where lines meet, their ink runs
// together).
std::vector<cv::Point2d> DotsAlong(const CentreLines::Edge& edge, const cv::Mat& depth, double line_depth,
                                   double width) {
  std::vector<double> arc{0};
  for (size_t k = 1; k < edge.path.size(); ++k) arc.push_back(arc.back() + cv::norm(edge.path[k] - edge.path[k - 1]));
  std::vector<cv::Point2d> dots;
  for (size_t k = 0; k < edge.path.size(); ++k) {
    const double d = depth.at<float>(edge.path[k]);
    if (d < kDotDepth * line_depth || arc[k] < 3 * width || arc[k] > arc.back() - 3 * width) continue;
    // The deepest within its own depth along the line (the first of equals), so one dot gives one point.
    bool deepest = true;
    for (size_t j = k; j > 0 && arc[k] - arc[j - 1] <= d && deepest; --j)
      deepest = depth.at<float>(edge.path[j - 1]) < d;
    for (size_t j = k + 1; j < edge.path.size() && arc[j] - arc[k] <= d && deepest; ++j) {
      deepest = depth.at<float>(edge.path[j]) <= d;
    }
    const double reach = 2 * d + width;
    const double before = MedianDepth(edge.path, arc, depth, arc[k] - reach - width, arc[k] - reach);
    const double after = MedianDepth(edge.path, arc, depth, arc[k] + reach, arc[k] + reach + width);
    if (deepest && d >= kDotDepth * std::max(before, after)) dots.emplace_back(edge.path[k]);
  }
  return dots;
}

// The line of `edge` from node a to node b, the nodes' places at its ends, at most about 120 points.
std::vector<cv::Point2d> LinePoints(const CentreLines& lines, const CentreLines::Edge& edge) {
  const size_t step = std::max<size_t>(1, edge.path.size() / 120);
  std::vector<cv::Point2d> points{lines.nodes[edge.a]};
  for (size_t k = step; k + step / 2 + 1 < edge.path.size(); k += step) points.emplace_back(edge.path[k]);
  points.push_back(lines.nodes[edge.b]);
  return points;
}

// The joints and bones for one answer of JointsAlongLines, or why not (the first line that fails) and in how many
// lines not.
struct Reading {
  DotlessFigure figure;
  int lines_failed = 0;
};

Reading ReadLines(const CentreLines& lines, const std::vector<int>& along, const cv::Mat& depth, double line_depth,
                  double width, cv::Point origin, const std::string& template_name) {
  Reading reading{{lines.nodes, {}, ""}, 0};
  DotlessFigure& figure = reading.figure;
  for (size_t e = 0; e < lines.edges.size(); ++e) {
    const CentreLines::Edge& edge = lines.edges[e];
    const std::vector<cv::Point2d> line = LinePoints(lines, edge);
    const std::string where = "from " + At(line.front(), origin) + " to " + At(line.back(), origin);
    const LimbJoints limb =
        JointsAlong(line, DotsAlong(edge, depth, line_depth, width), along[e], width, where, template_name);
    if (!limb.why.empty()) {
      if (figure.why.empty()) figure.why = limb.why;
      ++reading.lines_failed;
      continue;
    }
    int previous = edge.a;
    for (const cv::Point2d& joint : limb.joints) {
      figure.joints.push_back(joint);
      figure.bones.emplace_back(previous, static_cast<int>(figure.joints.size()) - 1);
      previous = static_cast<int>(figure.joints.size()) - 1;
    }
    figure.bones.emplace_back(previous, edge.b);
  }
  return reading;
}

// The median depth of the centre lines in `depth` (the ink's distance to paper): half the lines' width.
double LineDepth(const CentreLines& lines, const cv::Mat& depth) {
  std::vector<float> centre_depths;
  for (const CentreLines::Edge& edge : lines.edges) {
    for (const cv::Point& p : edge.path) centre_depths.push_back(depth.at<float>(p));
  }
  if (centre_depths.empty()) return 1;
  std::nth_element(centre_depths.begin(), centre_depths.begin() + centre_depths.size() / 2, centre_depths.end());
  return centre_depths[centre_depths.size() / 2];
}

// A line that ends in a dot ends at the dot's centre: its deepest point within 4 stroke widths of the end, when it
// is a dot (kDotDepth times as deep as the lines). Past it is a stub: the pen's run-out, or a printed line's remains.
void EndAtDots(CentreLines* lines, const cv::Mat& depth, double line_depth, double width) {
  for (CentreLines::Edge& edge : lines->edges) {
    for (const bool at_b : {false, true}) {
      if (lines->Degree(at_b ? edge.b : edge.a) != 1) continue;
      if (at_b) std::reverse(edge.path.begin(), edge.path.end());
      size_t deepest = 0;
      double along = 0;
      for (size_t k = 1; k < edge.path.size() && along <= 4 * width; ++k) {
        along += cv::norm(edge.path[k] - edge.path[k - 1]);
        if (depth.at<float>(edge.path[k]) > depth.at<float>(edge.path[deepest])) deepest = k;
      }
      if (deepest > 0 && depth.at<float>(edge.path[deepest]) >= kDotDepth * line_depth) {
        edge.path.erase(edge.path.begin(), edge.path.begin() + static_cast<long>(deepest));
        lines->nodes[at_b ? edge.b : edge.a] = edge.path.front();
      }
      if (at_b) std::reverse(edge.path.begin(), edge.path.end());
    }
  }
}

// Does the figure end its limbs in dots? A plain line's end, round as the pen, is no deeper than the line; a dot
// at 150 dpi, 2.5–3 times as wide as the line, measures only 1.1–1.6 times as deep, so two ends 1.3 times as deep
// as the lines (`line_depth`) or deeper make it a dotted figure. The head's loop is no end.
bool EndsInDots(const CentreLines& lines, int head_node, const cv::Mat& depth, double line_depth, double width) {
  int dotted = 0;
  const int r = static_cast<int>(std::ceil(1.5 * width));
  for (size_t n = 0; n < lines.nodes.size(); ++n) {
    if (static_cast<int>(n) == head_node || lines.Degree(static_cast<int>(n)) != 1) continue;
    const cv::Rect near = cv::Rect(cv::Point(lines.nodes[n]) - cv::Point(r, r), cv::Size(2 * r + 1, 2 * r + 1)) &
                          cv::Rect(0, 0, depth.cols, depth.rows);
    double deepest = 0;
    if (near.area() > 0) cv::minMaxLoc(depth(near), nullptr, &deepest);
    dotted += deepest >= 1.3 * line_depth;
  }
  return dotted >= 2;
}

DotlessFigure Refused(std::string why) {
  DotlessFigure figure;
  figure.why = std::move(why);
  return figure;
}

}  // namespace

DotlessFigure ReadDotless(const cv::Mat& ink, const cv::Mat& dot_ink, const Skeleton& skeleton, double width_px,
                          cv::Point origin) {
  const Holes holes = FindHoles(ink, width_px);
  if (holes.loops.size() > 1) {
    return Refused("its lines close " + std::to_string(holes.loops.size()) +
                   " loops (where lines cross or touch); only the head may be one");
  }
  CentreLines lines = TraceCentreLines(holes.filled, width_px);
  int head_node = -1;
  if (!holes.loops.empty()) {
    if (std::string why = CollapseHead(&lines, holes.loops[0], width_px, origin, &head_node); !why.empty()) {
      return Refused(why);
    }
  }
  PlaceBranchPoints(&lines, width_px);
  const std::vector<int> renumbered = MergeCloseBranchPoints(&lines, width_px);
  if (head_node >= 0) head_node = renumbered[head_node];
  const TemplateChains chains = ChainsOf(skeleton);
  const std::set<std::vector<int>> answers = JointsAlongLines(lines, chains, head_node, HeadLinkNode(skeleton, chains));
  if (answers.empty()) return Refused(TreeMismatch(lines, chains, skeleton.name));
  cv::Mat padded;
  cv::copyMakeBorder(dot_ink | (holes.filled & ~ink), padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  const cv::Mat depth = DistanceToPaper(padded)(cv::Rect(1, 1, ink.cols, ink.rows));
  const double line_depth = LineDepth(lines, depth);
  EndAtDots(&lines, depth, line_depth, width_px);
  // Each answer the tree allows is tried (without a head loop, a head and a hand both end a line from the neck); a
  // drawing that reads more than one way is not guessed at. Refused, the reason is that of the answer nearest to
  // reading.
  std::vector<DotlessFigure> read;
  Reading nearest{{}, std::numeric_limits<int>::max()};
  for (const std::vector<int>& along : answers) {
    Reading reading = ReadLines(lines, along, depth, line_depth, width_px, origin, skeleton.name);
    if (reading.lines_failed == 0) {
      read.push_back(std::move(reading.figure));
    } else if (reading.lines_failed < nearest.lines_failed) {
      nearest = std::move(reading);
    }
  }
  if (read.size() == 1) {
    read[0].dotted = EndsInDots(lines, head_node, depth, line_depth, width_px);
    return read[0];
  }
  if (read.empty()) return Refused(nearest.figure.why);
  return Refused("its lines fit template `" + skeleton.name + "` in " + std::to_string(read.size()) + " ways");
}

}  // namespace keysketch::scan::internal
