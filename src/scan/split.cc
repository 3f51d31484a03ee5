// Page ink → one group per figure, in reading order.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

// Union-find over piece indices.
struct Unions {
  explicit Unions(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void Join(int a, int b) { parent[Find(a)] = Find(b); }
  std::vector<int> parent;
};

// Which of a mask's 8-connected pieces are specks: grain, dust, a pencil's crumb. A piece under 2% of the largest
// (and any under 12 px) is one, unless it is thick: a joint dot set apart from its figure is small beside a whole
// figure that faint ink joined into one piece, but deeper than any stroke. On the shared pages the pieces dropped
// as specks are at most 3.6 px deep (a construction sketch's strokes, ballpoint blots) and a lone ankle dot 8.9,
// for strokes 8 px wide: three quarters of a stroke's width lies between.
class Specks {
 public:
  // `labels` the pieces of `ink` (kInk full ink, kFaintInk faint); `largest` the label of the largest piece
  // (0 when there is none), whose full ink gives the strokes' width.
  Specks(const cv::Mat& ink, const cv::Mat& labels, int largest, const cv::Rect& largest_box, int largest_area)
      : ink_(ink),
        labels_(labels),
        largest_(largest),
        largest_box_(largest_box),
        area_(static_cast<int>(std::ceil(std::max(12.0, 0.02 * largest_area)))) {}

  bool IsSpeck(int label, const cv::Rect& box, int area) {
    if (area >= area_) return false;
    if (area < 12 || largest_ == 0) return true;
    const double dot_depth = 0.75 * StrokeWidthOfLargest();
    if (std::min(box.width, box.height) < 2 * dot_depth) return true;
    return Depth(label, box) < dot_depth;
  }

  // A stroke's dash between two skips of the pen close together (a speck by size): a straight piece of line, its
  // ink's spread along it three times that across it or more (a grain's or a dust speck's is round), and its
  // length (√12 times the spread along) twice the strokes' width or more.
  bool IsDash(int label, const cv::Rect& box, int area) {
    // A box 64 times its ink is a line 128 widths long, or no line: such a piece is never a dash, and its moments
    // would cost a pass over the box (a page of long thin scratches).
    if (area < 12 || largest_ == 0 || box.area() > 64.0 * area) return false;
    const cv::Moments m = cv::moments(labels_(box) == label, true);
    const double a = m.mu20 / m.m00, b = m.mu02 / m.m00, c = m.mu11 / m.m00;
    const double root = std::sqrt(std::max(0.0, (a - b) * (a - b) / 4 + c * c));
    const double along = (a + b) / 2 + root, across = (a + b) / 2 - root;  // variances
    return along >= 9 * std::max(across, 1e-9) && std::sqrt(12 * along) >= 2 * StrokeWidthOfLargest();
  }

 private:
  // Measured when first needed: a page without small pieces (a clean drawing) never pays for it.
  double StrokeWidthOfLargest() {
    if (stroke_width_ == 0) {
      stroke_width_ = StrokeWidth((labels_(largest_box_) == largest_) & (ink_(largest_box_) == kInk));
    }
    return stroke_width_;
  }

  // The deepest point of piece `label`: its ink's distance to paper.
  double Depth(int label, const cv::Rect& box) const {
    cv::Mat padded;
    cv::copyMakeBorder(labels_(box) == label, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    double deepest = 0;
    cv::minMaxLoc(DistanceToPaper(padded), nullptr, &deepest);
    return deepest;
  }

  const cv::Mat& ink_;
  const cv::Mat& labels_;
  int largest_;
  cv::Rect largest_box_;
  int area_;
  double stroke_width_ = 0;
};

// The page's pieces of ink: 8-connected components, without specks and border ink.
struct Pieces {
  cv::Mat labels;    // CV_32S, 0 paper; covers the ink's box on the page, not the whole page
  cv::Point origin;  // the page position of labels' first pixel (the box's top left)
  // The labels from page position (x, y) along its row.
  const int* Labels(int x, int y) const { return labels.ptr<int>(y - origin.y) + (x - origin.x); }
  std::vector<int> kept;      // labels of the pieces that may be figures
  std::vector<int> dashes;    // labels of the specks that may be a stroke's dashes (Specks::IsDash)
  std::vector<cv::Rect> box;  // by label
  std::vector<int> area;      // by label
};

Pieces FindPieces(const cv::Mat& ink, std::vector<cv::Rect>* borders) {
  Pieces p;
  // Labeled inside the ink's box: labeling costs by the pixel, and the page round a figure is paper. The pieces
  // and their order (raster order of each one's first pixel) are those of labeling the whole page.
  cv::Rect inked = cv::boundingRect(ink);
  if (inked.empty()) inked = cv::Rect({}, ink.size());
  const cv::Mat ink_inked = ink(inked);
  const std::vector<PieceBox> pieces = LabelPieces(ink_inked, &p.labels);
  const int n = static_cast<int>(pieces.size());
  p.origin = inked.tl();
  const cv::Mat& labels = p.labels;
  for (const PieceBox& piece : pieces) {
    p.box.push_back(piece.box.empty() ? cv::Rect() : piece.box + p.origin);
    p.area.push_back(piece.area);
  }
  // Ink covering half of one of the image's edges is the page's or the scanner's border, a table's edge or a
  // shadow's rim: never a figure (one touches the edge at a few places), and it would swallow the figures near it.
  std::vector<std::array<int, 4>> on_edge(n, {0, 0, 0, 0});  // pixels on the top, bottom, left, right edge
  const int last_row = labels.rows - 1, last_column = labels.cols - 1;
  for (int x = 0; x < labels.cols; ++x) {
    if (inked.y == 0) ++on_edge[labels.at<int>(0, x)][0];
    if (inked.y + inked.height == ink.rows) ++on_edge[labels.at<int>(last_row, x)][1];
  }
  for (int y = 0; y < labels.rows; ++y) {
    if (inked.x == 0) ++on_edge[labels.at<int>(y, 0)][2];
    if (inked.x + inked.width == ink.cols) ++on_edge[labels.at<int>(y, last_column)][3];
  }
  auto along_edge = [&](int i) {
    const auto& e = on_edge[i];
    return 2 * std::max(e[0], e[1]) >= ink.cols || 2 * std::max(e[2], e[3]) >= ink.rows;
  };
  int largest = 0;  // 0 (paper) when there is no ink
  for (int i = 1; i < n; ++i) {
    if (!along_edge(i) && (largest == 0 || p.area[i] > p.area[largest])) largest = i;
  }
  // Specks reads the pieces in the labels' own coordinates.
  Specks specks(ink_inked, labels, largest, p.box[largest] - p.origin, largest > 0 ? p.area[largest] : 0);
  for (int i = 1; i < n; ++i) {
    if (!pieces[i].full) continue;  // faint ink alone
    if (specks.IsSpeck(i, p.box[i] - p.origin, p.area[i])) {
      if (specks.IsDash(i, p.box[i] - p.origin, p.area[i])) p.dashes.push_back(i);
      continue;
    }
    if (along_edge(i)) {
      if (borders) borders->push_back(p.box[i]);
    } else {
      p.kept.push_back(i);
    }
  }
  return p;
}

// The box of a group's pieces.
cv::Rect BoxOf(const Pieces& p, const std::vector<int>& members) {
  cv::Rect box = p.box[members[0]];
  for (int m : members) box |= p.box[m];
  return box;
}

// The distance between two boxes, 0 when they touch.
double BoxGap(const cv::Rect& a, const cv::Rect& b) {
  const int dx = std::max({0, a.x - (b.x + b.width), b.x - (a.x + a.width)});
  const int dy = std::max({0, a.y - (b.y + b.height), b.y - (a.y + a.height)});
  return std::hypot(dx, dy);
}

// The groups of pieces whose boxes, grown by 10%, touch (ink at the edge joins only boxes it overlaps as drawn, so a
// shadow's rim or a cut-off figure does not swallow a figure): for each group, its pieces' labels.
std::vector<std::vector<int>> GroupByBoxes(const Pieces& p, cv::Size page) {
  auto grown = [](cv::Rect r) {
    const int g = std::max(2, std::max(r.width, r.height) / 10);
    return cv::Rect(r.x - g, r.y - g, r.width + 2 * g, r.height + 2 * g);
  };
  Unions unions(p.kept.size());
  for (size_t a = 0; a < p.kept.size(); ++a) {
    for (size_t b = a + 1; b < p.kept.size(); ++b) {
      const cv::Rect ra = p.box[p.kept[a]], rb = p.box[p.kept[b]];
      const bool near =
          TouchesEdge(ra, page) || TouchesEdge(rb, page) ? (ra & rb).area() > 0 : (grown(ra) & grown(rb)).area() > 0;
      if (near) unions.Join(static_cast<int>(a), static_cast<int>(b));
    }
  }
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of_root(p.kept.size(), -1);
  for (size_t a = 0; a < p.kept.size(); ++a) {
    const int root = unions.Find(static_cast<int>(a));
    if (group_of_root[root] < 0) {
      group_of_root[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[group_of_root[root]].push_back(p.kept[a]);
  }
  return groups;
}

// A piece of a figure whose stroke faded or skipped for longer than the boxes' growth is a group of its own: a
// raised forearm cut from its elbow, on a sheet read as a figure and refused. A group this much smaller than the
// tallest (both sides under kFragmentShare of its height) that holds a dot (its deepest ink kFragmentDot times
// as deep as its median: a wrist's dot on a forearm, not a remnant of ruling) joins the group whose pieces' boxes
// come nearest, when they come within kFragmentReach of that group's height (the reach a faded stroke is bridged
// over).
constexpr double kFragmentShare = 0.35;
constexpr double kFragmentReach = 0.12;
constexpr double kFragmentDot = 3;

bool HoldsADot(const Pieces& p, const std::vector<int>& members, const cv::Rect& box) {
  std::vector<unsigned char> value(p.area.size(), 0);
  for (int m : members) value[m] = kInk;
  cv::Mat mask;
  cv::copyMakeBorder(PaintPieces(p.labels(box - p.origin), value), mask, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  const cv::Mat depth = DistanceToPaper(mask);
  double deepest = 0;
  cv::minMaxLoc(depth, nullptr, &deepest, nullptr, nullptr, mask);
  return deepest >= kFragmentDot / 4 * StrokeWidthFromDepth(mask, depth);  // the width is 4 median depths
}

std::vector<std::vector<int>> JoinFragments(const Pieces& p, std::vector<std::vector<int>> groups, cv::Size page) {
  std::vector<cv::Rect> boxes;
  int tallest = 0;
  for (const std::vector<int>& g : groups) {
    boxes.push_back(BoxOf(p, g));
    tallest = std::max(tallest, boxes.back().height);
  }
  auto fragment = [&](size_t g) { return std::max(boxes[g].width, boxes[g].height) < kFragmentShare * tallest; };
  std::vector<int> into(groups.size(), -1);  // the group each fragment joins, or −1
  for (size_t f = 0; f < groups.size(); ++f) {
    // Ink at the page's edge is left alone, as GroupByBoxes leaves it: a shadow's rim is no figure's.
    if (!fragment(f) || TouchesEdge(boxes[f], page) || !HoldsADot(p, groups[f], boxes[f])) continue;
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < groups.size(); ++g) {
      if (fragment(g)) continue;
      for (int a : groups[f]) {
        for (int b : groups[g]) {
          const double d = BoxGap(p.box[a], p.box[b]);
          if (d <= kFragmentReach * boxes[g].height && d < nearest) nearest = d, into[f] = static_cast<int>(g);
        }
      }
    }
  }
  std::vector<std::vector<int>> joined;
  for (size_t g = 0; g < groups.size(); ++g) {
    if (into[g] >= 0) groups[into[g]].insert(groups[into[g]].end(), groups[g].begin(), groups[g].end());
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    if (into[g] < 0) joined.push_back(std::move(groups[g]));
  }
  return joined;
}

struct Cluster {
  std::vector<int> members;  // piece labels
  cv::Rect box;
  int area = 0;
};

// The group's pieces in clusters: pieces whose inks come within `reach` of each other are one cluster. Each piece's
// ink grown by half the reach (a distance transform, on a copy about 600 px tall: the reach is tens of pixels),
// then the connected pieces of the grown ink.
std::vector<Cluster> ClustersByInk(const Pieces& p, const std::vector<int>& members, const cv::Rect& box,
                                   double reach) {
  std::vector<int> index_of(p.area.size(), -1);  // label → index in members
  for (size_t m = 0; m < members.size(); ++m) index_of[members[m]] = static_cast<int>(m);
  const int f = std::max(1, box.height / 600);
  cv::Mat paper(box.height / f + 1, box.width / f + 1, CV_8U, cv::Scalar(255));
  for (int y = 0; y < box.height; ++y) {
    const int* l = p.Labels(box.x, box.y + y);
    for (int x = 0; x < box.width; ++x) {
      if (index_of[l[x]] >= 0) paper.at<unsigned char>(y / f, x / f) = 0;
    }
  }
  cv::Mat distance, grown, clusters_of;
  cv::distanceTransform(paper, distance, cv::DIST_L2, cv::DIST_MASK_5);
  cv::compare(distance, reach / (2.0 * f), grown, cv::CMP_LE);
  const int count = cv::connectedComponents(grown, clusters_of, 8, CV_32S);
  std::vector<Cluster> by_label(count);
  std::vector<char> placed(members.size(), 0);
  for (int y = 0; y < box.height; ++y) {
    const int* l = p.Labels(box.x, box.y + y);
    for (int x = 0; x < box.width; ++x) {
      const int m = index_of[l[x]];
      if (m < 0 || placed[m]) continue;
      placed[m] = 1;
      Cluster& c = by_label[clusters_of.at<int>(y / f, x / f)];
      c.box = c.members.empty() ? p.box[l[x]] : c.box | p.box[l[x]];
      c.members.push_back(l[x]);
      c.area += p.area[l[x]];
    }
  }
  std::vector<Cluster> clusters;
  for (Cluster& c : by_label) {
    if (!c.members.empty()) clusters.push_back(std::move(c));
  }
  return clusters;
}

// A group of pieces whose boxes touch may still be a row of figures drawn close together on a sheet: their boxes
// overlap, their ink does not come near. Clusters of pieces whose ink comes within 4% of the group's height (more
// than the 3% a faded stroke is bridged over) are whole figures when each is at least 60% as tall as the group with
// a quarter of the largest one's ink, and no two overlap across by a tenth of the narrower; each other cluster
// joins the figure whose box is nearest. Otherwise the group is one: the pieces of a figure whose strokes broke
// are never two figures side by side, each nearly as tall as the whole.
std::vector<std::vector<int>> SeparateFigures(const Pieces& p, const std::vector<int>& members) {
  if (members.size() < 2) return {members};
  const cv::Rect box = BoxOf(p, members);
  const std::vector<Cluster> clusters = ClustersByInk(p, members, box, 0.04 * box.height);
  int largest = 0;
  for (const Cluster& c : clusters) largest = std::max(largest, c.area);
  std::vector<int> figures;
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (4 * clusters[c].area >= largest && clusters[c].box.height >= 0.6 * box.height) {
      figures.push_back(static_cast<int>(c));
    }
  }
  if (figures.size() < 2) return {members};
  for (size_t a = 0; a < figures.size(); ++a) {
    for (size_t b = a + 1; b < figures.size(); ++b) {
      const cv::Rect ra = clusters[figures[a]].box, rb = clusters[figures[b]].box;
      const int across = std::min(ra.x + ra.width, rb.x + rb.width) - std::max(ra.x, rb.x);
      if (10 * across > std::min(ra.width, rb.width)) return {members};
    }
  }
  std::vector<std::vector<int>> out;
  for (int f : figures) out.push_back(clusters[f].members);
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (std::find(figures.begin(), figures.end(), static_cast<int>(c)) != figures.end()) continue;
    size_t best = 0;
    for (size_t f = 1; f < figures.size(); ++f) {
      if (BoxGap(clusters[c].box, clusters[figures[f]].box) < BoxGap(clusters[c].box, clusters[figures[best]].box))
        best = f;
    }
    out[best].insert(out[best].end(), clusters[c].members.begin(), clusters[c].members.end());
  }
  return out;
}

// The group of `members`: its box, and its ink cropped to the box.
InkGroup MakeGroup(const Pieces& p, const cv::Mat& ink, const std::vector<int>& members) {
  InkGroup g;
  g.box = BoxOf(p, members);
  g.touches_edge = TouchesEdge(g.box, ink.size());
  // Each label's part in the group: 1 its ink, 2 a dash within its box (kept apart, for its reading to bridge; a
  // dash neither groups pieces nor widens the box, so ruling's remains beside a figure cannot), 0 none.
  std::vector<char> part(p.area.size(), 0);
  for (int d : p.dashes) part[d] = (p.box[d] & g.box) == p.box[d] ? 2 : 0;
  const bool dashes = std::find(part.begin(), part.end(), 2) != part.end();
  for (int m : members) part[m] = 1;
  g.ink = cv::Mat::zeros(g.box.size(), CV_8U);
  if (dashes) g.dashes = cv::Mat::zeros(g.box.size(), CV_8U);
  for (int y = 0; y < g.box.height; ++y) {
    const int* l = p.Labels(g.box.x, g.box.y + y);
    const unsigned char* in = ink.ptr<unsigned char>(g.box.y + y) + g.box.x;
    unsigned char* out = g.ink.ptr<unsigned char>(y);
    unsigned char* dash = dashes ? g.dashes.ptr<unsigned char>(y) : nullptr;
    for (int x = 0; x < g.box.width; ++x) {
      if (part[l[x]] == 1) out[x] = in[x];
      if (part[l[x]] == 2) dash[x] = kInk;
    }
  }
  return g;
}

}  // namespace

bool TouchesEdge(const cv::Rect& r, cv::Size page) {
  return r.x == 0 || r.y == 0 || r.x + r.width == page.width || r.y + r.height == page.height;
}

std::vector<PieceBox> LabelPieces(const cv::Mat& mask, cv::Mat* labels) {
  const int n = cv::connectedComponents(mask, *labels, 8, CV_32S);
  std::vector<cv::Point> low(static_cast<size_t>(n), {labels->cols, labels->rows}), high(static_cast<size_t>(n));
  std::vector<int> area(static_cast<size_t>(n), 0);
  std::vector<char> full(static_cast<size_t>(n), 0);
  for (int y = 0; y < labels->rows; ++y) {
    const int* l = labels->ptr<int>(y);
    const unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < labels->cols; ++x) {
      if (l[x] == 0) continue;
      const auto i = static_cast<size_t>(l[x]);
      low[i] = {std::min(low[i].x, x), std::min(low[i].y, y)};
      high[i] = {std::max(high[i].x, x), std::max(high[i].y, y)};
      ++area[i];
      if (m[x] == kInk) full[i] = 1;
    }
  }
  std::vector<PieceBox> pieces(static_cast<size_t>(n));
  for (size_t i = 1; i < pieces.size(); ++i) {
    pieces[i] = {cv::Rect(low[i], high[i] + cv::Point(1, 1)), area[i], full[i] != 0};
  }
  return pieces;
}

cv::Mat WithoutSpecks(const cv::Mat& ink, int* pieces) {
  cv::Mat labels;
  const std::vector<PieceBox> stats = LabelPieces(ink, &labels);
  const int n = static_cast<int>(stats.size());
  auto area = [&](int i) { return stats[static_cast<size_t>(i)].area; };
  auto box = [&](int i) { return stats[static_cast<size_t>(i)].box; };
  int largest = 0;  // 0 (paper) when there is no ink
  for (int i = 1; i < n; ++i) {
    if (largest == 0 || area(i) > area(largest)) largest = i;
  }
  Specks specks(ink, labels, largest, box(largest), largest > 0 ? area(largest) : 0);
  std::vector<unsigned char> keep(n, 0);
  for (int i = 1; i < n; ++i) keep[i] = specks.IsSpeck(i, box(i), area(i)) ? 0 : kInk;
  if (pieces) *pieces = static_cast<int>(std::count(keep.begin() + 1, keep.end(), kInk));
  return PaintPieces(labels, keep);
}

cv::Mat PaintPieces(const cv::Mat& labels, const std::vector<unsigned char>& value) {
  cv::Mat out(labels.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    unsigned char* o = out.ptr<unsigned char>(y);
    for (int x = 0; x < labels.cols; ++x) o[x] = value[l[x]];
  }
  return out;
}

std::vector<size_t> ReadingOrder(const std::vector<cv::Rect>& boxes) {
  std::vector<size_t> by_top(boxes.size());
  std::iota(by_top.begin(), by_top.end(), size_t{0});
  std::stable_sort(by_top.begin(), by_top.end(), [&](size_t a, size_t b) { return boxes[a].y < boxes[b].y; });
  std::vector<std::vector<size_t>> rows;
  int row_top = 0, row_bottom = -1;
  for (const size_t i : by_top) {
    const cv::Rect& box = boxes[i];
    const int overlap = std::min(row_bottom, box.y + box.height) - std::max(row_top, box.y);
    if (rows.empty() || overlap < box.height / 2) {
      rows.emplace_back();
      row_top = box.y;
      row_bottom = box.y + box.height;
    } else {
      row_bottom = std::max(row_bottom, box.y + box.height);
    }
    rows.back().push_back(i);
  }
  std::vector<size_t> ordered;
  for (std::vector<size_t>& row : rows) {
    std::stable_sort(row.begin(), row.end(), [&](size_t a, size_t b) { return boxes[a].x < boxes[b].x; });
    ordered.insert(ordered.end(), row.begin(), row.end());
  }
  return ordered;
}

std::vector<InkGroup> SplitInk(const cv::Mat& ink, std::vector<cv::Rect>* borders) {
  const Pieces pieces = FindPieces(ink, borders);
  // Groups under 2% of the page's longer side (70 px at A4 300 dpi) are specks too: no figure that small has
  // dots a reader can tell apart.
  const int smallest = std::max(ink.cols, ink.rows) / 50;
  std::vector<InkGroup> groups;
  for (const std::vector<int>& group : JoinFragments(pieces, GroupByBoxes(pieces, ink.size()), ink.size())) {
    for (const std::vector<int>& figure : SeparateFigures(pieces, group)) {
      InkGroup g = MakeGroup(pieces, ink, figure);
      if (std::max(g.box.width, g.box.height) >= smallest) groups.push_back(std::move(g));
    }
  }
  return InReadingOrder(std::move(groups), [](const InkGroup& g) { return g.box; });
}

}  // namespace keysketch::scan::internal
