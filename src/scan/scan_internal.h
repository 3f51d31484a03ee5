// The scan reader's stages on OpenCV images, for the library's own use, its tests and the benchmark. Not a public
// header: OpenCV stays behind include/keysketch/scan/scan.h.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/scan/scan.h"

namespace keysketch::scan::internal {

enum class ImageFormat { kUnknown, kPng, kJpeg, kTiff, kBmp };

// What an image file's first bytes say, read without decoding it.
struct ImageHeader {
  ImageFormat format = ImageFormat::kUnknown;
  std::uint64_t width = 0, height = 0;  // 0: not found in the header
  bool truncated = false;  // PNG without IEND, JPEG without its end marker after the last scan, BMP short of its rows
  std::string malformed;   // why the header cannot be trusted (a TIFF tag listed twice), one line; empty when fine
  int pages = 1;           // a TIFF's pages (directories); the decoder reads the first
};

// The format by its magic number, the size from PNG's IHDR, JPEG's frame header, the largest page of a TIFF's
// directories (classic or BigTIFF) or BMP's info header. Never reads past `bytes`.
ImageHeader ReadImageHeader(std::string_view bytes);

// std::lround's value (halves away from zero) for |x| < 2^31, inline. x minus its truncation is exact.
inline int RoundHalfAway(double x) {
  const int whole = static_cast<int>(x);
  const double fraction = x - whole;
  return fraction >= 0.5 ? whole + 1 : fraction <= -0.5 ? whole - 1 : whole;
}

// Ink mask values: full ink, fainter ink joined to it (a pencil stroke where it lightens), paper.
constexpr unsigned char kInk = 255, kFaintInk = 128;

// Ink mask of a BGR page: kInk, kFaintInk or 0 paper. The background (paper shade, uneven light, shadows) is estimated by a
// large grey-level opening of the ink darkness on a reduced copy and divided out, then the flattened darkness is
// thresholded (Otsu, never below six robust noise deviations of the paper); pixels a quarter as dark within a
// stroke's width of ink above the threshold are faint ink. With a hue, the darkness is the
// saturation of pixels near that hue, so a pencil sketch under coloured ink is ignored.
// `flattened`, when given, receives the flattened darkness (0 paper .. 255) the mask was thresholded from.
cv::Mat BinarizeInk(const cv::Mat& bgr, std::optional<double> ink_hue_deg, cv::Mat* flattened = nullptr);

// Otsu's threshold of an 8-bit image from its histogram (counts of each level): the level cv::threshold's
// THRESH_OTSU gives, 0 for an empty histogram.
double OtsuLevel(const std::array<std::int64_t, 256>& histogram);

// Takes the printed lines of ruled, squared or margined paper out of `ink` (nonzero ink): straight lines within 6° of
// the page's axes, thin (at most 0.5% of the page's shorter side), with ink along at least 60% of the page and
// running into one of its edges (within 3% of it). Only
// their own runs are removed — as thin as the line and no darker than it (in `darkness`, BinarizeInk's flattened
// darkness, same size) — so a stroke crossing one, or drawn along it, is kept. Returns the number of lines removed.
int RemovePrintedLines(cv::Mat* ink, const cv::Mat& darkness);

// One group of ink: the pixel box on the page and its mask (kInk, kFaintInk, 0), cropped to the box.
struct InkGroup {
  cv::Rect box;
  cv::Mat ink;
  bool touches_edge = false;  // the box reaches the image's edge: the figure may be cut off, or not be a figure
  cv::Mat darkness;           // BinarizeInk's flattened darkness under the box (a view of the page's), or empty
  // Specks within the box that may be a stroke's dashes (straight pieces of line, two strokes' widths long or more):
  // kInk, or empty when there are none. Not part of `ink`: only a figure its bridges leave broken tries them.
  cv::Mat dashes;
};

// Splits the page's ink (nonzero) into figures: 8-connected pieces smaller than 2% of the largest and thinner than a
// dot (their deepest point under three quarters of the strokes' width) are specks and dropped, and so are pieces
// of faint ink alone;
// pieces covering half of one of the image's edges are the page's or scanner's border
// and set aside (their boxes go to `borders`); pieces whose boxes (grown by 10%) touch form one group. Groups come
// in reading order: rows top to bottom, by x within a row.
std::vector<InkGroup> SplitInk(const cv::Mat& ink, std::vector<cv::Rect>* borders = nullptr);

// Whether box `r` reaches the edge of an image of size `page`.
bool TouchesEdge(const cv::Rect& r, cv::Size page);

// The order in which to read figures with these boxes (indices into `boxes`): a figure starts a new row unless it
// overlaps the current row's vertical span by half its height; left to right within a row.
std::vector<size_t> ReadingOrder(const std::vector<cv::Rect>& boxes);

// `items` in reading order, each placed by the box `box_of` gives it.
template <typename T, typename BoxOf>
std::vector<T> InReadingOrder(std::vector<T> items, BoxOf box_of) {
  std::vector<cv::Rect> boxes;
  for (const T& item : items) boxes.push_back(box_of(item));
  std::vector<T> ordered;
  for (const size_t i : ReadingOrder(boxes)) ordered.push_back(std::move(items[i]));
  return ordered;
}

// `ink` (nonzero ink) as kInk without its specks: pieces under 2% of its largest and thinner than a dot. Within a figure's full ink, the
// grain of a stroke that lightened, which the faint ink around it joined to the figure. `pieces`, when given,
// receives the number of 8-connected pieces kept.
cv::Mat WithoutSpecks(const cv::Mat& ink, int* pieces = nullptr);

// The 8-connected pieces of `mask` (nonzero): OpenCV's labels into `labels` (CV_32S), and each piece's box, area
// and whether it holds full ink (kInk), counted in one pass over them (index 0, the background, left empty).
// OpenCV's own statistics add centroids, doubles per pixel, that cost four times the labelling and are not read.
struct PieceBox {
  cv::Rect box;
  int area = 0;
  bool full = false;  // some of it is kInk, not faint ink only
};
std::vector<PieceBox> LabelPieces(const cv::Mat& mask, cv::Mat* labels);

// Each pixel of `labels` (CV_32S pieces, as connectedComponents numbers them) as `value` of its piece.
cv::Mat PaintPieces(const cv::Mat& labels, const std::vector<unsigned char>& value);

// A gap closed between two pieces of one figure's ink: page pixels (or crop pixels, as the caller's ink is).
struct Bridge {
  cv::Point2d from, to;
};

// Closes the gaps where a pencil or ballpoint stroke fades or skips: repeatedly joins the two pieces of `ink`
// (255 ink) with the shortest gap that is at most `max_gap_px` and at most eight stroke widths long, when both ends
// point along the gap (each piece's ink near its end runs within 35° of the gap's direction and lies behind the
// end, not beside it; a round dot may be met from any side, by a line's end: two dots are never joined). The gap is
// drawn in at half the stroke's width: where a bridge as wide as the stroke overlaps the stroke's ends sideways, it
// made ink as deep as a dot, read as a joint (WithBridges draws them full width for the bones). Returns the
// bridges made, in crop pixels; `ink` keeps its other pieces apart. Ink in more than 24 pieces is scattered ink, not
// a broken stroke, and is left as it is.
// Longer gaps, up to `max_faded_px` and 32 stroke widths, are closed the same way when `faint` (nonzero at ink and at faint ink, same
// size) covers nine tenths of the gap: the pencil lightened there, it did not lift.
std::vector<Bridge> BridgeGaps(cv::Mat* ink, double max_gap_px, const cv::Mat& faint = {}, double max_faded_px = 0);

// `ink` with the bridges drawn in at `width_px`, as wide as the strokes they join: what the bones are traced in.
cv::Mat WithBridges(const cv::Mat& ink, const std::vector<Bridge>& bridges, double width_px);

// Joint dots of one figure's ink.
struct JointRegions {
  std::vector<cv::Point2d> centres_px;  // region centroids, crop pixels
  std::vector<double> radii_px;         // each region's deepest distance to paper: the dot's radius as drawn
  // Largest area of a dot as drawn over that of a round dot as deep, π R²: about 1 for drawn dots, more for
  // stretches of line (a figure drawn without dots, whose thickest places are where lines cross or the pencil
  // pressed; lines of handwriting).
  double spread = 0;
  double threshold_px = 0;  // distance-transform threshold that gave them
  int count = 0;            // regions found (== the wanted count on success)
  bool ok = false;
  // StrokeWidth of the ink they were found in, read from the same distance transform: one figure's transform
  // is a tenth of reading a page, and reading its bones needs the width too.
  double stroke_width_px = 1;
};

// Each pixel's Euclidean distance to the nearest paper (0) pixel, exact, as CV_32F. Pixels past the image are not
// paper: callers pad the mask. cv::distanceTransform (DIST_MASK_PRECISE) up to 4096 columns; wider, our own, since
// OpenCV 4.6's is wrong there.
cv::Mat DistanceToPaper(const cv::Mat& ink);

// The width of the ink's lines, at least 1 px: the dots are a small share of a figure's or a page's ink.
double StrokeWidth(const cv::Mat& ink);
// The same from `padded` (the ink with a border of paper) and its DistanceToPaper, made already: four times the
// median depth of its ink.
double StrokeWidthFromDepth(const cv::Mat& padded, const cv::Mat& depth);

// Thresholds the ink's distance transform (computed once) at the level where the number of regions equals
// `joint_count`: all levels are evaluated in one union-find pass over the ink pixels sorted by distance, and the
// middle of the longest run of levels with the right count is used, when that run is at least a quarter as long as
// the longest run of any count (a stable reading, not a level where one dot splits). Otherwise ok is false and
// count is that of the longest run of two or more regions, with its regions. Each centroid is that of the dot as an opening of the ink
// by the threshold restores it, so the lines' stubs do not pull it. With `prominence` above 0, only the regions
// whose depth stands that many of the lines' half-widths above where they run into a deeper region are counted
// (a lump on a dot, or the ink where lines meet beside a dot, is none).
JointRegions FindJointsByDistance(const cv::Mat& ink, int joint_count, double prominence = 0);

// FindJointsByDistance's work done once for one ink: its distance transform and the peaks of it, each with the
// depth where it runs into a deeper region, then read at any prominence.
class InkDepth {
 public:
  // One region of the ink's depth: born at its deepest pixel `pixel` (depth `top`), it lasts as its own region of
  // {dist > t} for thresholds from `saddle`, where it runs into a deeper region, up to `top` (0-dimensional
  // persistence, the elder rule: of two regions that meet, the shallower one ends).
  struct Peak {
    float top, saddle;  // saddle 0: it never runs into deeper ink (ink is at least 1 deep)
    int pixel;          // in the ink with a border of one pixel
  };

  explicit InkDepth(const cv::Mat& ink);
  JointRegions Regions(int joint_count, double prominence) const;

 private:
  cv::Mat padded_, dist_;  // the ink with a border of paper, its distance to paper
  double stroke_width_px_ = 1;
  std::vector<Peak> peaks_;
};

// The paper's method, for comparison: erodes the ink with a 3×3 disc step by step, counting 8-connected regions
// each time, until there are `joint_count`; centroids of the eroded regions.
JointRegions FindJointsByErosion(const cv::Mat& ink, int joint_count);

// The gaps a bone's line may have (a pencil fading, a ballpoint skipping): up to `plain` pixels of paper, and up to
// `traced` pixels where `traces` (nonzero at faint ink and dashes, crop pixels) run along the gap within
// `trace_half_width` of the line from dot to dot, leaving no more than `plain` of paper. None by default: an
// unbroken drawing keeps the strict test.
struct BoneGaps {
  double plain = 0, traced = 0;
  cv::Mat traces;
  double trace_half_width = 1;
};

// Bones between joint centres (crop pixels): a pair is joined when the band of half-width `band_half_px` from one
// centre to the other holds one 8-connected piece of ink joining them, its `gaps` closed (together under a quarter
// of its length), and the band runs through no other joint's dot (radius `radii_px`); then the longest edge of
// every cycle is removed (a minimum spanning forest).
std::vector<std::pair<int, int>> FindBones(const cv::Mat& ink, const std::vector<cv::Point2d>& centres_px,
                                           const std::vector<double>& radii_px, double band_half_px,
                                           const BoneGaps& gaps = {});

// The centre lines of a figure's ink as a graph: nodes where lines end or branch, edges the lines between them.
struct CentreLines {
  struct Edge {
    int a = -1, b = -1;           // the nodes it joins (a == b round a loop)
    std::vector<cv::Point> path;  // pixels from a's side to b's
  };
  std::vector<cv::Point2d> nodes;  // crop pixels
  std::vector<Edge> edges;

  static double Length(const Edge& edge);
  int Degree(int node) const;      // a loop counts twice
  void Merge(int keep, int drop);  // `drop`'s edges go to `keep`, which moves halfway to it; `drop` is left unused
  std::vector<int> DropUnused();   // nodes on no edge are removed, the others renumbered: old → new index (-1)
};

// Thins `ink` (nonzero) to lines one pixel wide (Zhang and Suen) and traces them. What thinning makes of a stroke's
// width (`width_px`) is taken out: spurs under 3 widths from a branch to an end (a stroke's end or corner), lines
// under 1.5 widths between two branches (one branch point thinned apart), and nodes on two lines only.
CentreLines TraceCentreLines(const cv::Mat& ink, double width_px);

// A template's tree as chains: its joints with other than two bones (ends and branch points), and between two of
// them, the joints along the limb joining them.
struct TemplateChains {
  struct Link {
    int a = -1, b = -1;  // chain nodes
    int between = 0;     // joints between them
  };
  std::vector<int> joints;  // the template joints the chain nodes stand for
  std::vector<Link> links;
};
TemplateChains ChainsOf(const Skeleton& skeleton);

// Every way of mapping the drawing's nodes onto the template's chain nodes that keeps ends, branch points and the
// lines between them, and a loop drawn for the head (`head_node`, or -1) on the template's head (`head_link_node`,
// or -1); for each, the number of joints along each of the drawing's lines. Distinct answers only; none when the
// drawing's tree is not the template's.
std::set<std::vector<int>> JointsAlongLines(const CentreLines& lines, const TemplateChains& chains, int head_node,
                                            int head_link_node);
// The chain node of the template's joint named "head", or -1.
int HeadLinkNode(const Skeleton& skeleton, const TemplateChains& chains);
// Where the drawing's tree differs from the template's, counted in line ends and branch points, in a person's words.
std::string TreeMismatch(const CentreLines& lines, const TemplateChains& chains, const std::string& template_name);

// The `count` bends of the line `points` that best fit it as count + 1 straight pieces (its ends fixed): an exact
// dynamic programme over the points, then each bend moved to where the lines fitted to its two pieces meet (when
// within 2 stroke widths of `width`). Empty when the line has too few points.
std::vector<cv::Point2d> Bends(const std::vector<cv::Point2d>& points, int count, double width);
// Does the line turn by 25° or more at each bend (or by 10° with the bend 2 stroke widths off the line between its
// neighbours), with pieces 3 stroke widths long or longer?
bool ClearBends(const std::vector<cv::Point2d>& line, const std::vector<cv::Point2d>& bends, double width);

// A figure drawn without dots, read against the template `skeleton`'s tree: its joints are where the centre
// lines end and branch, the centre of a round loop (the head), and along each line the dots drawn on it and its
// clear bends (each turning by 25° or more), as many as the template has joints along that limb: a line straight
// where the template has a joint is refused, since where it would bend is not drawn. `why` is empty when read,
// else the reason in a person's words, places in page pixels (crop pixels + `origin`).
struct DotlessFigure {
  std::vector<cv::Point2d> joints;  // crop pixels
  std::vector<std::pair<int, int>> bones;
  std::string why;
  bool dotted = false;  // half its limbs or more end in dots: a dotted figure, better read as one
};
// `ink` is what the lines are traced in (bridges as wide as the strokes), `dot_ink` what dots are measured in (the
// same ink with bridges half as wide: one as wide, overlapping a stroke's end sideways, is as deep as a dot).
DotlessFigure ReadDotless(const cv::Mat& ink, const cv::Mat& dot_ink, const Skeleton& skeleton, double width_px,
                          cv::Point origin);

// Ink that no bone and no joint explains: the largest 8-connected stretch of `ink` lying farther than
// `reach_px` from every bone's segment and from every joint's dot (radius `radii_px`, plus `reach_px`), when it is
// over `min_area_px` pixels; its centre (crop pixels), or nothing. A line drawn where no bone was found means the
// bones are not the ones drawn.
std::optional<cv::Point> UnexplainedInk(const cv::Mat& ink, const std::vector<cv::Point2d>& centres_px,
                                        const std::vector<double>& radii_px,
                                        const std::vector<std::pair<int, int>>& bones, double reach_px,
                                        double min_area_px);

// A page seen in perspective: its corners in the photo (top-left, top-right, bottom-right, bottom-left) and the
// size of the rectangle it is mapped to (the mean lengths of opposite sides; taken as √2, A4's, when within 12% of it).
struct PageQuad {
  std::array<cv::Point2d, 4> corners;
  cv::Size size;
};

// The page of a phone photo, on a copy 1000 px across: when the middle's paper (90th percentile) is at least 60
// grey levels brighter than the photo's rim, the largest region brighter than 15% of the way from rim to
// paper (ink closed over) whose convex outline is a quadrilateral of 20–97% of the photo, wholly inside it;
// corners where lines fitted to the outline's sides meet. None for scans and for pages filling the photo.
std::optional<PageQuad> FindPage(const cv::Mat& bgr);

// The page mapped to its upright rectangle (cv::warpPerspective).
cv::Mat RectifyPage(const cv::Mat& bgr, const PageQuad& page);

// What was read of one figure, for the debug picture.
struct FoundFigure {
  cv::Rect box;
  std::vector<cv::Point2d> joints;  // page pixels
  std::vector<std::pair<int, int>> bones;
  std::vector<Bridge> bridges;  // page pixels: gaps closed in its ink (drawn in orange)
  bool ok = false;              // read as a figure; else drawn in red
  bool dotted = false;          // ink with round dots at least half of the template's joints: a figure as drawn
  int number = -1;              // its place among the page's figures, from 0, as the warnings number it; -1: no figure
};

// A figure's ink as it is read: specks dropped and short gaps closed.
struct ClosedInk {
  cv::Mat ink;                  // crop pixels; bridges drawn in half a stroke wide
  std::vector<Bridge> bridges;  // crop pixels
  int pieces_as_drawn = 0, pieces = 0;
  double max_gap_px = 0;    // the longest gap of paper a stroke may skip
  double max_faded_px = 0;  // and the longest where faint ink runs along it
};

// One group of ink with the work on it that does not depend on the template: its gaps closed and, made when first
// needed, the depth of its ink and of its strokes' cores, and its pieces as groups of their own. A scan::Page keeps
// it between readings for different templates.
struct PreparedGroup {
  InkGroup group;
  ClosedInk closed;
  std::optional<InkDepth> depth, cores_depth;
  bool cores_looked_at = false;
  bool pieces_made = false;
  std::vector<PreparedGroup> pieces;
};

// The groups with their gaps closed (SplitInk's, each a figure or figures drawn close together).
std::vector<PreparedGroup> PrepareGroups(std::vector<InkGroup> groups);

// One group of ink read: the figure, or why it is not one (a sentence for after the figure's place on the page).
struct GroupReading {
  InkGroup group;
  FoundFigure fig;  // what was read, for the debug picture
  Figure figure;    // when `why` is empty
  std::string why;
};

// Reads each group as a figure: its gaps closed, its joints by their dots or, without dots, from its lines against
// the template, and the bones between them. Figures drawn so close that their boxes touch come from SplitInk as one
// group; when a group does not read as a figure and its ink, gaps closed, is in pieces that each read as a whole
// figure, those pieces are the figures (the pieces of one figure whose strokes broke are never each a whole figure).
// In reading order. What does not depend on the template is made in `groups` when first needed and kept there.
std::vector<GroupReading> ReadGroups(std::vector<PreparedGroup>* groups, cv::Size page, const ScanOptions& options);

// The page in `bytes`, of `format` by its header, as 8-bit BGR (image_codec.cc): PNG with libpng (transparency over
// white), JPEG with libjpeg-turbo (EXIF orientation applied), TIFF, BMP and CMYK JPEG with OpenCV's codecs, loaded
// on first use. An error names what is damaged; empty when OpenCV reads no image; throws cv::Exception as
// cv::imdecode does. `damage`, when given, is set to libjpeg's warning when a JPEG's data was damaged in places (the
// decoder fills them with grey), else left empty.
Result<cv::Mat> DecodeImage(std::string_view bytes, ImageFormat format, std::string* damage = nullptr);
// A PNG as 8-bit BGR, as OpenCV's IMREAD_COLOR reads it, but with transparent pixels over white (png_codec.cc).
Result<cv::Mat> DecodePng(std::string_view bytes);
// A JPEG as 8-bit BGR turned upright by its EXIF orientation, as OpenCV's imdecode reads it (jpeg_codec.cc);
// empty for a CMYK or YCCK JPEG, left to OpenCV. `damage` as for DecodeImage.
Result<cv::Mat> DecodeJpeg(std::string_view bytes, std::string* damage = nullptr);
// `image` (8-bit grey or BGR) as PNG bytes at zlib's `compression` (0 fastest .. 9 smallest).
Result<std::string> EncodePng(const cv::Mat& image, int compression);

// The debug picture as PNG bytes: the page greyed, lightened and reduced to at most 1600 px a side, the ink that
// was read in pale green, each figure's box and number, bones, joints and `labels` (per figure, per joint), and
// `message` (an error) at the top.
Result<std::string> DebugPicturePng(const cv::Mat& page, const cv::Mat& ink, const std::vector<FoundFigure>& found,
                                    const std::vector<std::vector<std::string>>& labels, const std::string& message);

}  // namespace keysketch::scan::internal
