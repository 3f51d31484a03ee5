// Test pages for the scan reader: stick figures drawn the way a pen on paper draws them — dots of varying size and
// roundness at the joints, wobbly, slightly overshooting lines of uneven width, textured paper, uneven light, a
// shadow, a few degrees of rotation, blur and JPEG artefacts — with the true joint positions.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::testing {

enum class PageInk { kPencil, kBallpoint, kRed };
// Printed notebook paper under the drawing: light-blue lines 7-8 mm apart (ruled, with a red margin line) or a 5 mm
// grid (squared), across the whole sheet and turned with it.
enum class PagePaper { kPlain, kRuled, kSquared };

struct PageStyle {
  int width_px = 2480;  // A4 at 300 dpi; a phone photo is 3024 × 4032
  int height_px = 3508;
  double dot_radius_px = 17;  // mean joint dot radius; each dot varies ±25%
  double line_width_px = 5;   // mean line width; varies ±30% along a line
  PageInk ink = PageInk::kBallpoint;
  PagePaper paper = PagePaper::kPlain;
  bool effects = true;             // paper texture, light, shadow, rotation, blur, wobble; false: clean drawing
  bool sketch_underneath = false;  // a pencil sketch under the figure (for coloured ink)
  bool jpeg = true;                // encode as JPEG (quality 70–92), else PNG
  std::string lossless = ".png";   // when not JPEG: ".png", ".tif" or ".bmp"
  // A phone photo taken at an angle: > 0 shows the page in perspective on a dark table, filling about 80% of the
  // frame, each corner moved by up to this fraction of the page's size.
  double tilt = 0;
};

struct DrawnPage {
  std::string encoded;             // the image file's bytes
  std::vector<Figure> truth;       // per figure, reading order: joints in template order, page pixels; template bones
  std::vector<Figure> truth_flat;  // with tilt: the same joints on the page before the perspective, else empty
};

// Draws `figures` (page pixels, template order, e.g. from Draw) on one page. The page's rotation is applied to
// the truth too, so the truth is where the dots' centres end up.
DrawnPage DrawPage(const std::vector<Figure>& figures, const PageStyle& style, std::uint32_t seed);

// A stick figure as people draw one by habit (arms from the neck, both legs from one pelvis point), standing, in
// `stick`'s joint order and bones: its left on the image's right, centred on an A4 page at 300 dpi, 5 px to the
// drawing's 1.
Figure HabitualStickFigureOnA4(const Skeleton& stick);

// The same kind of figure with its elbows and knees bent by 30° or more, so that drawn without dots (PageStyle's
// dot radius half the line width) its joints show: centred on an A4 page at 300 dpi, `stick`'s joint order.
Figure BentStickFigureOnA4(const Skeleton& stick);

// True when a figure can be drawn readably with dots of `dot_radius_px`: joints at least 3 radii apart, each joint
// at least 1.6 radii from every bone not its own.
bool Drawable(const Figure& figure, double dot_radius_px);

// A figure of `human` from a 3D pose (template units, Y up) seen at `azimuth_rad`, scaled to `height_px` tall and
// centred at `centre_px`.
Figure PlaceFigure(const Skeleton& human, const std::vector<Eigen::Vector3d>& pose, double azimuth_rad,
                   double height_px, const Eigen::Vector2d& centre_px);

// A random standing figure of `human` (RandomStandingHuman, seen at 0.2 rad) `height_px` tall, centred at
// `centre_px`, drawable with 20 px dots: poses that are not are drawn again from `random`.
Figure DrawableStanding(const Skeleton& human, double height_px, const Eigen::Vector2d& centre_px,
                        std::mt19937* random);

}  // namespace keysketch::testing
