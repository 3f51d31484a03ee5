// Reading one group of ink as a figure (scan_internal.h, ReadGroup): gaps closed, joints by their dots or, without
// dots, from the lines against the template, then the bones between them.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "keysketch/label/figure_difference.h"
#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

using Found = FoundFigure;

// Drawn dots spread 1.1–1.4 on the shared pages and under 1.5 on 95% of the second generator's figures (its dots
// lumpy and oval); 1.8 and more where the deepest ink is lines: handwriting, and the real pencil figure drawn
// without dots (char4, 44), whose thickest ink is where lines cross or the pencil pressed. The limit lies between.
constexpr double kMaxDotSpread = 1.6;
// How far a peak of the ink's depth must stand above its saddle, in line half-widths, on a second reading: a dot
// 2.5 times as wide as its lines (the thinnest the sketchbook draws) stands 1.5 above them, where three lines meet
// at equal angles the ink stands 0.15 above them.
constexpr double kStandingPeak = 0.5;

// A figure at the page's edge is whole when all its ink on the edge belongs to joint dots (a dot drawn over the
// edge); a line running into the edge means the figure goes on beyond it. Empty when whole, else where it runs off.
std::string RunsOffThePage(const cv::Mat& ink, const cv::Rect& box, const JointRegions& regions, cv::Size page) {
  for (int y = 0; y < box.height; ++y) {
    const unsigned char* row = ink.ptr<unsigned char>(y);
    const bool edge_row = box.y + y == 0 || box.y + y == page.height - 1;
    for (int x = 0; x < box.width; ++x) {
      if (!row[x] || !(edge_row || box.x + x == 0 || box.x + x == page.width - 1)) continue;
      bool in_dot = false;
      for (size_t j = 0; j < regions.centres_px.size() && !in_dot; ++j) {
        // The dot's radius as drawn, with room for a lopsided dot and for its part past the edge.
        const double reach = 1.5 * regions.radii_px[j] + 3;
        in_dot = cv::norm(cv::Point2d(x, y) - regions.centres_px[j]) <= reach;
      }
      if (!in_dot) return "(x " + std::to_string(box.x + x) + ", y " + std::to_string(box.y + y) + " px)";
    }
  }
  return "";
}

// The pieces of `ink` that hold some of `strokes`.
cv::Mat JoinedTo(const cv::Mat& ink, const cv::Mat& strokes) {
  cv::Mat labels;
  const int n = cv::connectedComponents(ink, labels, 8, CV_32S);
  std::vector<unsigned char> keep(static_cast<size_t>(n), 0);
  for (int y = 0; y < ink.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const unsigned char* s = strokes.ptr<unsigned char>(y);
    for (int x = 0; x < ink.cols; ++x) {
      if (s[x] && l[x] > 0) keep[l[x]] = kInk;
    }
  }
  return PaintPieces(labels, keep);
}

// `strokes` (the figure's full ink without specks, in `pieces` pieces) with its gaps bridged, and with `dashes` to
// bridge across when given: the dashes no bridge joined to a stroke are dropped again, with the bridges between
// them.
ClosedInk Bridged(const cv::Mat& strokes, int pieces, const cv::Mat& dashes, const InkGroup& drawn) {
  ClosedInk out;
  out.ink = dashes.empty() ? strokes.clone() : (strokes | dashes);
  cv::Mat labels;
  out.pieces = out.pieces_as_drawn = pieces;
  const double size = std::max(drawn.box.width, drawn.box.height);
  out.max_gap_px = 0.03 * size;
  out.max_faded_px = 0.12 * size;
  if (out.pieces > 1) {
    out.bridges = BridgeGaps(&out.ink, out.max_gap_px, drawn.ink != 0, out.max_faded_px);
    if (!dashes.empty()) {
      out.ink = JoinedTo(out.ink, strokes);
      std::erase_if(out.bridges,
                    [&](const Bridge& b) { return out.ink.at<unsigned char>(cv::Point((b.from + b.to) * 0.5)) == 0; });
    }
    out.pieces = cv::connectedComponents(out.ink, labels, 8, CV_32S) - 1;
  }
  return out;
}

// The figure is read from its full ink; faint ink (docs/scanning.md) is the evidence that a longer gap is a stroke
// that lightened. A stroke that fades or skips for a few pixels is closed where its pieces line up: gaps up to 3% of
// the figure's size, 12% (and 32 stroke widths) where faint ink runs along the gap. A figure still in pieces is
// tried again with the dashes in its box: a ballpoint that skipped twice close together leaves a dash between the
// skips too short to be told from a speck by its size.
ClosedInk CloseGaps(const InkGroup& drawn) {
  int pieces = 0;
  const cv::Mat strokes = WithoutSpecks(drawn.ink == kInk, &pieces);
  ClosedInk out = Bridged(strokes, pieces, cv::Mat(), drawn);
  if (out.pieces > 1 && !drawn.dashes.empty()) {
    // Only the dashes within a gap's reach of the strokes: printed ruling's remains elsewhere in the box would
    // be pieces for the bridges to try for nothing.
    cv::Mat paper_distance;
    cv::distanceTransform(strokes == 0, paper_distance, cv::DIST_L2, cv::DIST_MASK_3);
    const cv::Mat dashes = JoinedTo(drawn.dashes, drawn.dashes & (paper_distance <= out.max_gap_px));
    ClosedInk with_dashes = Bridged(strokes, pieces, dashes, drawn);
    if (with_dashes.pieces < out.pieces) out = std::move(with_dashes);
  }
  return out;
}

// The figure's ink where it is at least half as dark as its strokes' cores (the 90th percentile of its darkness):
// a stroke's edge as a blurred stroke's is, half as dark as its core.
cv::Mat StrokeCores(const InkGroup& drawn, const cv::Mat& ink) {
  std::vector<unsigned char> values;
  for (int y = 0; y < ink.rows; ++y) {
    const unsigned char* in = ink.ptr<unsigned char>(y);
    const unsigned char* d = drawn.darkness.ptr<unsigned char>(y);
    for (int x = 0; x < ink.cols; ++x) {
      if (in[x] == kInk) values.push_back(d[x]);
    }
  }
  if (values.empty()) return ink;
  const auto core = values.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(values.size()));
  std::nth_element(values.begin(), core, values.end());
  cv::Mat half;
  cv::compare(drawn.darkness, 0.5 * *core, half, cv::CMP_GE);
  return ink & half;
}

// Whether two of the dots found are one blob of ink: deep ink (three quarters of the shallower dot's depth) all the
// way between their centres. A line between two dots is far shallower (a dot is at least 2.5 times as wide as
// its lines, docs/scanning.md), but a lumpy dot's core can come apart in two.
bool DotsRunTogether(const cv::Mat& ink, const std::vector<cv::Point2d>& centres) {
  cv::Mat padded;
  cv::copyMakeBorder(ink, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  const cv::Mat dist = DistanceToPaper(padded);
  auto depth = [&](cv::Point2d p) {
    const int x = std::clamp(static_cast<int>(std::lround(p.x)) + 1, 0, dist.cols - 1);
    const int y = std::clamp(static_cast<int>(std::lround(p.y)) + 1, 0, dist.rows - 1);
    return static_cast<double>(dist.at<float>(y, x));
  };
  for (size_t i = 0; i < centres.size(); ++i) {
    for (size_t j = i + 1; j < centres.size(); ++j) {
      const double shallower = std::min(depth(centres[i]), depth(centres[j]));
      const double apart = cv::norm(centres[i] - centres[j]);
      if (apart < 1) return true;  // one place
      if (shallower <= 0 || apart > 8 * shallower) continue;
      bool deep = true;
      for (double t = 0; t <= apart && deep; t += 0.5)
        deep = depth(centres[i] + (centres[j] - centres[i]) * (t / apart)) >= 0.75 * shallower;
      if (deep) return true;
    }
  }
  return false;
}

// The joint dots, from the figure's ink (gaps closed). The page's threshold may lie far below the figure's
// strokes (ruling or a light page drew it down to its own darkness), and then every stroke is read with its soft
// edge, twice as wide, and a dot no wider than the lines beside it: when the dots are not found in the ink, they
// are looked for again in the strokes' cores. The bones are still read from all the ink. The depths, on a page of
// text most of its reading, are made once in `prepared` for every reading of the group.
JointRegions FindJoints(PreparedGroup* prepared, int joint_count, double prominence) {
  const InkGroup& drawn = prepared->group;
  const ClosedInk& closed = prepared->closed;
  if (!prepared->depth) prepared->depth.emplace(closed.ink);
  JointRegions regions = prepared->depth->Regions(joint_count, prominence);
  if ((regions.ok && regions.spread <= kMaxDotSpread) || drawn.darkness.empty()) return regions;
  if (!prepared->cores_looked_at) {
    const cv::Mat cores = StrokeCores(drawn, closed.ink);
    // Every stroke dark to its edge: the cores are the ink.
    if (cv::countNonZero(cores) != cv::countNonZero(closed.ink)) prepared->cores_depth.emplace(cores);
    prepared->cores_looked_at = true;  // only once made: a reading that threw leaves it for the next template
  }
  if (!prepared->cores_depth) return regions;
  JointRegions cored = prepared->cores_depth->Regions(joint_count, prominence);
  const bool dotted = cored.ok && cored.spread <= kMaxDotSpread && !DotsRunTogether(closed.ink, cored.centres_px);
  cored.stroke_width_px = regions.stroke_width_px;  // the lines are read from all the ink
  return dotted ? cored : regions;
}

// The bones between the joints found, into `fig` and `figure`; empty when they are the drawing's and make the
// template's tree, else why not.
std::string ReadBones(const InkGroup& drawn, const ClosedInk& closed, const JointRegions& regions,
                      const ScanOptions& options, Found* fig, Figure* figure) {
  const cv::Rect& box = drawn.box;
  const double width = regions.stroke_width_px;
  const cv::Mat bone_ink = WithBridges(closed.ink, closed.bridges, width);
  // Gaps along a bone are closed only in a figure whose strokes were seen to break: an unbroken drawing keeps the
  // strict test, where joints drawn close together (a hand by the hip) are never joined across paper. A gap the
  // bridges did not close because the figure's ink was one piece without it (a forearm crossing the body joins the
  // elbow to the rest) is closed along the bone as a bridge would have closed it: faint ink or dashes along it
  // (kept aside as specks) are the stroke's, as far as a faded gap reaches.
  BoneGaps gaps;
  if (closed.pieces_as_drawn > 1) {
    gaps.plain = closed.max_gap_px;
    gaps.traced = std::min(closed.max_faded_px, 32 * width);
    gaps.traces = drawn.ink != 0;
    if (!drawn.dashes.empty()) gaps.traces |= drawn.dashes;
    gaps.trace_half_width = 2;  // a line drawn straight from dot to dot keeps within a pixel or two of it
  }
  fig->bones = FindBones(bone_ink, regions.centres_px, regions.radii_px, std::max(3.0, regions.threshold_px), gaps);
  for (const cv::Point2d& p : fig->joints) figure->joints_px.emplace_back(p.x, p.y);
  figure->bones = fig->bones;
  if (figure->bones.size() + 1 != figure->joints_px.size()) {
    return "the bones found (" + std::to_string(figure->bones.size()) + ") do not join all " +
           std::to_string(figure->joints_px.size()) + " joints into one figure";
  }
  // Every stroke drawn must be a bone found: ink that no bone explains means a bone was missed and another taken
  // in its place (a hand drawn by the hip joined to it), a wrong figure. Lines bow and dots are lopsided, so ink
  // within two stroke widths of a bone's segment or a dot is explained; what is left must be a stretch of line
  // six widths long to count.
  if (const auto at = UnexplainedInk(bone_ink, regions.centres_px, regions.radii_px, fig->bones,
                                     std::max(regions.threshold_px, 2 * width), 6 * width * width)) {
    return "a line at (x " + std::to_string(box.x + at->x) + ", y " + std::to_string(box.y + at->y) +
           " px) joins no two joints found; every bone must run from dot to dot";
  }
  // The reason alone: the place in a figure file means nothing on a page; the caller puts the figure's box first.
  if (const std::optional<FigureProblem> problem = FindFigureProblem(*figure)) return problem->reason;
  // A figure whose tree is not the template's cannot be posed: a dot too many or too few that the count hid.
  if (options.label_with) {
    if (const std::vector<FigureDifference> differ = CompareWithTemplate(*options.label_with, *figure);
        !differ.empty()) {
      return differ.front().message;
    }
  }
  return "";
}

constexpr const char* kNotTried = "not tried";

// A figure drawn without dots, read from its lines against the template (the dotted reading is the first choice:
// a dot says where the joint is, a bend only roughly); `width` is its lines' (StrokeWidth of `closed.ink`). Empty
// when read into `fig` and `figure`; kNotTried when
// there is no template to read against, the ink is in pieces or at the page's edge, or it is a dotted figure after
// all; else why not.
std::string ReadWithoutDots(const InkGroup& drawn, const ClosedInk& closed, double width, const ScanOptions& options,
                            Found* fig, Figure* figure) {
  if (!options.label_with || closed.pieces != 1 || drawn.touches_edge) return kNotTried;
  const cv::Mat ink = WithBridges(closed.ink, closed.bridges, width);
  const DotlessFigure read = ReadDotless(ink, closed.ink, *options.label_with, width, drawn.box.tl());
  if (!read.why.empty()) return read.why;
  // Its joints are found as bends and line ends, a dot's centre only roughly: the dotted reading's reason stands.
  if (read.dotted) return kNotTried;
  fig->joints.clear();
  for (const cv::Point2d& p : read.joints) {
    fig->joints.push_back(p + cv::Point2d(drawn.box.tl()));
    figure->joints_px.emplace_back(fig->joints.back().x, fig->joints.back().y);
  }
  fig->bones = figure->bones = read.bones;
  if (!ValidateFigure(*figure, "")) return "two of its joints fall on one place";
  if (const std::vector<FigureDifference> differ = CompareWithTemplate(*options.label_with, *figure); !differ.empty()) {
    return differ.front().message;
  }
  fig->ok = true;
  return "";
}

// The pieces of `closed` (its ink, gaps closed) as groups of their own, in page pixels.
std::vector<InkGroup> PiecesAsGroups(const InkGroup& drawn, const ClosedInk& closed, cv::Size page) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(closed.ink, labels, stats, centroids, 8, CV_32S);
  std::vector<InkGroup> parts;
  for (int i = 1; i < n; ++i) {
    const cv::Rect crop(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                        stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    InkGroup part;
    part.box = crop + drawn.box.tl();
    part.touches_edge = TouchesEdge(part.box, page);
    part.ink = cv::Mat::zeros(crop.size(), CV_8U);
    part.ink.setTo(kInk, labels(crop) == i);
    if (!drawn.darkness.empty()) part.darkness = drawn.darkness(crop);
    parts.push_back(std::move(part));
  }
  return parts;
}

// Reads one group of ink, its gaps closed, as a figure into `fig` (for the debug picture) and `figure`: its joints
// by their dots or, without dots, from its lines against the template, and the bones between them. The reason the
// group does not read without dots does not depend on the dots found: made once in `without_dots`. Empty when it
// worked, else why not.
std::string ReadGroup(PreparedGroup* prepared, cv::Size page, const ScanOptions& options, double prominence,
                      std::optional<std::string>* without_dots, Found* fig, Figure* figure) {
  const InkGroup& drawn = prepared->group;
  const ClosedInk& closed = prepared->closed;
  fig->box = drawn.box;
  for (const Bridge& b : closed.bridges) {
    fig->bridges.push_back({b.from + cv::Point2d(drawn.box.tl()), b.to + cv::Point2d(drawn.box.tl())});
  }
  const JointRegions regions = FindJoints(prepared, options.joint_count, prominence);
  for (const cv::Point2d& c : regions.centres_px) fig->joints.push_back(c + cv::Point2d(drawn.box.tl()));
  fig->dotted = 2 * regions.count >= options.joint_count && regions.spread <= kMaxDotSpread;
  // Checked first: without dots, every other message would be a consequence of it.
  // Without dots: the thickest ink is line, or too few dots stand out to be a dotted figure.
  const bool lines_only = regions.count >= 2 && regions.spread > kMaxDotSpread;
  if (lines_only || !fig->dotted) {
    if (!*without_dots) *without_dots = ReadWithoutDots(drawn, closed, regions.stroke_width_px, options, fig, figure);
    const std::string why = **without_dots;
    if (why.empty()) return "";
    const std::string without = why == kNotTried ? "" : "; read as a figure without dots, " + why;
    if (lines_only) {
      return "no joint dots found (the thickest ink is stretches of line, not round dots; docs/scanning.md asks "
             "for a filled dot at each joint, three times as wide as the lines)" +
             without;
    }
    if (!without.empty()) {
      return "found " + std::to_string(regions.count) + " joint regions, template `" + options.template_name +
             "` has " + std::to_string(options.joint_count) + without;
    }
  }
  // Ink still in pieces once the gaps are bridged is read only when its bones join the dots anyway, closing a
  // gap along a bone through the traces on its line (ReadBones); else that is the reason.
  std::string broken;
  if (closed.pieces > 1) {
    broken = "the figure is in " + std::to_string(closed.pieces) +
             " pieces of ink; every bone must be one unbroken line" +
             (fig->bridges.empty()       ? std::string()
              : fig->bridges.size() == 1 ? " (1 short gap was closed)"
                                         : " (" + std::to_string(fig->bridges.size()) + " short gaps were closed)");
  }
  const auto refused = [&](const std::string& why) { return broken.empty() ? why : broken; };
  if (!regions.ok) {
    return refused("found " + std::to_string(regions.count) + " joint regions, template `" + options.template_name +
                   "` has " + std::to_string(options.joint_count));
  }
  if (drawn.touches_edge) {
    if (const std::string where = RunsOffThePage(closed.ink, drawn.box, regions, page); !where.empty()) {
      return refused("a line runs into the page's edge at " + where + ": the figure is cut off");
    }
  }
  if (std::string why = ReadBones(drawn, closed, regions, options, fig, figure); !why.empty()) return refused(why);
  fig->ok = true;
  return "";
}

GroupReading Read(PreparedGroup* prepared, cv::Size page, const ScanOptions& options) {
  GroupReading read;
  std::optional<std::string> without_dots;
  read.why = ReadGroup(prepared, page, options, 0, &without_dots, &read.fig, &read.figure);
  // Every peak of the ink's depth counted as a region, the count wanted can be a level where lines meeting beside a
  // dot, or a lump on one, stand as a region of their own while a smaller dot is still under the threshold. Read
  // again counting only the peaks that stand out; when that fails too, the first reading's reason stands.
  if (!read.why.empty()) {
    Found fig;
    Figure figure;
    if (ReadGroup(prepared, page, options, kStandingPeak, &without_dots, &fig, &figure).empty()) {
      read.fig = std::move(fig);
      read.figure = std::move(figure);
      read.why.clear();
    }
  }
  read.group = prepared->group;
  return read;
}

}  // namespace

std::vector<PreparedGroup> PrepareGroups(std::vector<InkGroup> groups) {
  std::vector<PreparedGroup> prepared(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    prepared[g].closed = CloseGaps(groups[g]);
    prepared[g].group = std::move(groups[g]);
  }
  return prepared;
}

std::vector<GroupReading> ReadGroups(std::vector<PreparedGroup>* groups, cv::Size page, const ScanOptions& options) {
  std::vector<GroupReading> out;
  for (PreparedGroup& group : *groups) {
    GroupReading whole = Read(&group, page, options);
    std::vector<GroupReading> parts;
    if (!whole.why.empty() && group.closed.pieces > 1) {
      if (!group.pieces_made) {
        group.pieces = PrepareGroups(PiecesAsGroups(group.group, group.closed, page));
        group.pieces_made = true;
      }
      for (PreparedGroup& part : group.pieces) {
        parts.push_back(Read(&part, page, options));
        if (!parts.back().why.empty()) break;  // one piece is not a figure: the group is one broken figure
      }
    }
    if (!parts.empty() && parts.back().why.empty()) {
      for (GroupReading& part : parts) out.push_back(std::move(part));
    } else {
      out.push_back(std::move(whole));
    }
  }
  return InReadingOrder(std::move(out), [](const GroupReading& r) { return r.group.box; });
}

}  // namespace keysketch::scan::internal
