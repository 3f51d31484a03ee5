#include "scan_pages.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "synthetic.h"

namespace keysketch::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

cv::Point Fixed(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kOne)), static_cast<int>(std::lround(p.y() * kOne))};
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// A filled blob: radius r(θ) = r·(1 + e·cos 2(θ − φ) + small wobble), centred at c, on the coverage mask.
void Dot(cv::Mat* coverage, const Eigen::Vector2d& c, double r, bool effects, std::mt19937* random) {
  std::uniform_real_distribution<double> u(0, 1);
  const double e = effects ? 0.12 * u(*random) : 0;
  const double phase = 2 * kPi * u(*random);
  double wobble[3] = {0, 0, 0}, wobble_phase[3];
  for (int k = 0; k < 3; ++k) {
    wobble[k] = effects ? 0.03 * u(*random) : 0;
    wobble_phase[k] = 2 * kPi * u(*random);
  }
  std::vector<cv::Point> outline;
  const int n = std::max(24, static_cast<int>(r * 2));
  for (int i = 0; i < n; ++i) {
    const double th = 2 * kPi * i / n;
    double rr = r * (1 + e * std::cos(2 * (th - phase)));
    for (int k = 0; k < 3; ++k) rr += r * wobble[k] * std::cos((k + 3) * th + wobble_phase[k]);
    outline.push_back(Fixed(c + rr * Eigen::Vector2d(std::cos(th), std::sin(th))));
  }
  cv::fillPoly(*coverage, std::vector<std::vector<cv::Point>>{outline}, cv::Scalar(255), cv::LINE_AA, kShift);
}

// A pen stroke from a to b: bowed and wobbling sideways, overshooting its ends a little, its width varying.
void Stroke(cv::Mat* coverage, Eigen::Vector2d a, Eigen::Vector2d b, double width, bool effects, std::mt19937* random) {
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
  if (effects) {  // start a little late or early, overshoot a little
    a -= d * (u(*random) * 3.0);
    b += d * (u(*random) * 4.0);
  }
  const double length = (b - a).norm();
  const double bow = effects ? (u(*random) - 0.5) * std::min(6.0, 0.02 * length) : 0;
  const double f1 = 1 + 3 * u(*random), p1 = 2 * kPi * u(*random);
  const double amp = effects ? 0.8 * u(*random) : 0;
  const double wf = 1 + 2 * u(*random), wp = 2 * kPi * u(*random);
  const double wamp = effects ? 0.3 : 0;
  const int steps = std::max(2, static_cast<int>(length * 2));
  std::vector<cv::Point> left, right;
  for (int i = 0; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    const double side = bow * std::sin(kPi * s) + amp * std::sin(2 * kPi * f1 * s + p1);
    const double w =
        width * (1 + wamp * std::sin(2 * kPi * wf * s + wp)) * (effects ? 0.75 + 0.25 * std::sin(kPi * s) : 1);
    const Eigen::Vector2d c = a + s * (b - a) + side * n;
    left.push_back(Fixed(c + 0.5 * w * n));
    right.push_back(Fixed(c - 0.5 * w * n));
  }
  std::reverse(right.begin(), right.end());
  left.insert(left.end(), right.begin(), right.end());
  cv::fillPoly(*coverage, std::vector<std::vector<cv::Point>>{left}, cv::Scalar(255), cv::LINE_AA, kShift);
}

// A page's working images, kept from page to page.
struct Canvases {
  cv::Mat coverage, image, light, texture, table, bytes;
};

}  // namespace

bool Drawable(const Figure& figure, double dot_radius_px) {
  const auto& p = figure.joints_px;
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j) {
      if ((p[i] - p[j]).norm() < 3.0 * dot_radius_px) return false;
    }
    for (const auto& [a, b] : figure.bones) {
      if (a == static_cast<int>(i) || b == static_cast<int>(i)) continue;
      if (DistanceToSegment(p[i], p[a], p[b]) < 1.6 * dot_radius_px) return false;
    }
  }
  return true;
}

Figure PlaceFigure(const Skeleton& human, const std::vector<Eigen::Vector3d>& pose, double azimuth_rad,
                   double height_px, const Eigen::Vector2d& centre_px) {
  const std::vector<Eigen::Vector3d> turned = RotateAboutY(pose, azimuth_rad);
  Figure unit = Draw(human, turned, 1.0, {0, 0});
  Eigen::Vector2d lo = unit.joints_px[0], hi = lo;
  for (const auto& q : unit.joints_px) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double scale = height_px / std::max(1e-9, hi.y() - lo.y());
  for (auto& q : unit.joints_px) q = centre_px + scale * (q - 0.5 * (lo + hi));
  return unit;
}

Figure DrawableStanding(const Skeleton& human, double height_px, const Eigen::Vector2d& centre_px,
                        std::mt19937* random) {
  // Bounded: at a small height the dots (20 px in radius) always touch, and the search would never end.
  for (int tries = 0; tries < 1000; ++tries) {
    Figure f = PlaceFigure(human, RandomStandingHuman(human, random, 0.6), 0.2, height_px, centre_px);
    if (Drawable(f, 20)) return f;
  }
  throw std::runtime_error("no standing figure " + std::to_string(height_px) +
                           " px tall keeps its 20 px dots apart in 1000 tries");
}

DrawnPage DrawPage(const std::vector<Figure>& figures, const PageStyle& style, std::uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const cv::Size size(style.width_px, style.height_px);
  DrawnPage page;
  // Rotation of the sheet about its centre by up to 3 degrees, applied to the coordinates before drawing.
  const double angle = style.effects ? (u(random) - 0.5) * 6.0 * kPi / 180 : 0;
  const Eigen::Vector2d centre(0.5 * size.width, 0.5 * size.height);
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(angle).toRotationMatrix();
  // Every page of a run has the same size: drawn on the thread's own canvases, reused, the pages cost no fresh
  // memory (a 300 dpi A4 page in floats is 100 MB, and the kernel zeroes each new page of it).
  thread_local Canvases canvas;
  cv::Mat& coverage = canvas.coverage;
  coverage.create(size, CV_8U);
  coverage.setTo(0);
  for (Figure f : figures) {
    for (auto& q : f.joints_px) q = centre + turn * (q - centre);
    for (const auto& [a, b] : f.bones) {
      Stroke(&coverage, f.joints_px[a], f.joints_px[b],
             style.line_width_px * (style.effects ? 0.8 + 0.4 * u(random) : 1), style.effects, &random);
    }
    for (const auto& q : f.joints_px) {
      Dot(&coverage, q, style.dot_radius_px * (style.effects ? 0.8 + 0.45 * u(random) : 1), style.effects, &random);
    }
    page.truth.push_back(std::move(f));
  }
  // Paper: white, grey or cream, with fibre texture.
  cv::Vec3d paper(245, 245, 245);
  if (style.effects) {
    const int kind = static_cast<int>(u(random) * 3);
    paper = kind == 0 ? cv::Vec3d(240, 242, 244) : kind == 1 ? cv::Vec3d(205, 205, 205) : cv::Vec3d(200, 232, 245);
  }
  cv::Mat& image = canvas.image;
  image.create(size, CV_32FC3);
  image.setTo(cv::Scalar(paper[0], paper[1], paper[2]));
  cv::Mat& light = canvas.light;
  if (style.effects) {
    cv::Mat& texture = canvas.texture;
    texture.create(size, CV_32F);
    cv::randn(texture, 0, 6);
    cv::GaussianBlur(texture, texture, {0, 0}, 1.0);
    for (int y = 0; y < size.height; ++y) {
      const float* t = texture.ptr<float>(y);
      cv::Vec3f* px = image.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x) px[x] += cv::Vec3f(t[x], t[x], t[x]);
    }
    // Uneven light: a gradient across the page and a soft shadow (a hand or the phone) over one side.
    const double gx = (u(random) - 0.5) * 0.4, gy = (u(random) - 0.5) * 0.4;
    const double sx = u(random), sy = u(random), sa = 2 * kPi * u(random);
    const double shadow_depth = 0.25 + 0.2 * u(random), shadow_soft = 0.04 * size.width;
    // Computed on a copy an eighth the size and enlarged: light varies slowly.
    cv::Mat small(size.height / 8 + 1, size.width / 8 + 1, CV_32F);
    for (int y = 0; y < small.rows; ++y) {
      float* l = small.ptr<float>(y);
      for (int x = 0; x < small.cols; ++x) {
        const double px = 8.0 * x, py = 8.0 * y;
        const double nx = px / size.width - 0.5, ny = py / size.height - 0.5;
        double v = 1.0 + gx * nx + gy * ny - 0.15 * (nx * nx + ny * ny);
        const double along = (px - sx * size.width) * std::cos(sa) + (py - sy * size.height) * std::sin(sa);
        v *= 1.0 - shadow_depth / (1.0 + std::exp(-along / shadow_soft));
        l[x] = static_cast<float>(v);
      }
    }
    cv::resize(small, light, size, 0, 0, cv::INTER_LINEAR);
  }
  auto lay = [&](const cv::Mat& cover, cv::Vec3d ink_colour, double strength) {
    for (int y = 0; y < size.height; ++y) {
      const unsigned char* c = cover.ptr<unsigned char>(y);
      cv::Vec3f* px = image.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x) {
        if (c[x] == 0) continue;
        const double a = strength * c[x] / 255.0;
        for (int k = 0; k < 3; ++k) px[x][k] = static_cast<float>((1 - a) * px[x][k] + a * ink_colour[k]);
      }
    }
  };
  if (style.paper != PagePaper::kPlain) {  // printed under everything drawn, turned with the sheet
    const double mm = size.width / 210.0;  // the sheet is A4 wide
    const double spacing = style.paper == PagePaper::kRuled ? (7 + u(random)) * mm : 5 * mm;
    const int thick = 2 + static_cast<int>(2 * u(random));
    cv::Mat lines = cv::Mat::zeros(size, CV_8U), margin = cv::Mat::zeros(size, CV_8U);
    const double reach = std::hypot(size.width, size.height);
    auto line = [&](cv::Mat* on, Eigen::Vector2d a, Eigen::Vector2d b) {
      a = centre + turn * (a - centre), b = centre + turn * (b - centre);
      cv::line(*on, Fixed(a), Fixed(b), 255, thick, cv::LINE_AA, 4);
    };
    for (double y = -reach; y < reach; y += spacing) line(&lines, {-reach, y}, {reach, y});
    for (double x = -reach; style.paper == PagePaper::kSquared && x < reach; x += spacing) {
      line(&lines, {x, -reach}, {x, reach});
    }
    if (style.paper == PagePaper::kRuled) line(&margin, {25 * mm, -reach}, {25 * mm, reach});
    lay(lines, {225, 190, 150}, 0.55 + 0.25 * u(random));
    lay(margin, {120, 120, 235}, 0.7);
  }
  if (style.sketch_underneath) {  // loose pencil strokes near the figure, as the drawing the artist inked over
    cv::Mat sketch = cv::Mat::zeros(size, CV_8U);
    for (const Figure& f : page.truth) {
      for (const auto& [a, b] : f.bones) {
        const Eigen::Vector2d off(12 * (u(random) - 0.5), 12 * (u(random) - 0.5));
        Stroke(&sketch, f.joints_px[a] + off, f.joints_px[b] - off, 2.5 * style.line_width_px, true, &random);
      }
      for (const auto& q : f.joints_px)
        Dot(&sketch, q + Eigen::Vector2d(8, -6), 1.3 * style.dot_radius_px, true, &random);
    }
    lay(sketch, {90, 90, 95}, 0.75);
  }
  cv::Vec3d ink(30, 30, 30);
  double strength = 0.95;
  if (style.ink == PageInk::kPencil) {
    ink = {80, 80, 85};
    strength = 0.8;
  } else if (style.ink == PageInk::kBallpoint) {
    ink = {150, 60, 25};
  } else {
    ink = {40, 40, 200};
  }
  lay(coverage, ink, strength);
  if (style.effects) {  // else the light is even
    for (int y = 0; y < size.height; ++y) {
      const float* l = light.ptr<float>(y);
      cv::Vec3f* px = image.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x) px[x] *= l[x];
    }
  }
  if (style.tilt > 0) {
    const float w = static_cast<float>(size.width), h = static_cast<float>(size.height);
    const std::vector<cv::Point2f> flat = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    std::vector<cv::Point2f> seen;
    for (const cv::Point2f& c : flat) {
      const cv::Point2f jitter(static_cast<float>((2 * u(random) - 1) * style.tilt * w),
                               static_cast<float>((2 * u(random) - 1) * style.tilt * h));
      seen.push_back(cv::Point2f(0.5f * w, 0.5f * h) + 0.8f * (c - cv::Point2f(0.5f * w, 0.5f * h)) + jitter);
    }
    const cv::Mat homography = cv::getPerspectiveTransform(flat, seen);
    cv::Mat& table = canvas.table;
    cv::Mat& grain = canvas.texture;
    table.create(size, CV_32FC3);
    grain.create(size, CV_32F);
    cv::randn(grain, 0, 10);
    cv::GaussianBlur(grain, grain, {0, 0}, 2.0);
    for (int y = 0; y < size.height; ++y) {
      const float* g = grain.ptr<float>(y);
      cv::Vec3f* px = table.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x) px[x] = cv::Vec3f(70 + g[x], 85 + g[x], 100 + g[x]);
    }
    cv::warpPerspective(image, table, homography, size, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    std::swap(image, table);
    page.truth_flat = page.truth;
    for (Figure& f : page.truth) {
      std::vector<cv::Point2d> in, out;
      for (const auto& q : f.joints_px) in.emplace_back(q.x(), q.y());
      cv::perspectiveTransform(in, out, homography);
      for (size_t j = 0; j < out.size(); ++j) f.joints_px[j] = Eigen::Vector2d(out[j].x, out[j].y);
    }
  }
  if (style.effects) cv::GaussianBlur(image, image, {0, 0}, 0.6 + 0.6 * u(random));
  cv::Mat& bytes8 = canvas.bytes;
  image.convertTo(bytes8, CV_8UC3);
  std::vector<unsigned char> encoded;
  if (style.jpeg) {
    cv::imencode(".jpg", bytes8, encoded, {cv::IMWRITE_JPEG_QUALITY, 70 + static_cast<int>(22 * u(random))});
  } else {
    cv::imencode(style.lossless, bytes8, encoded,
                 style.lossless == ".png" ? std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 1} : std::vector<int>{});
  }
  page.encoded.assign(encoded.begin(), encoded.end());
  return page;
}

Figure HabitualStickFigureOnA4(const Skeleton& stick) {
  // Pelvis, neck, head, then the arms and legs, left before right, as templates/stick.json lists its joints.
  const std::vector<Eigen::Vector2d> drawn = {{300, 230}, {300, 110}, {300, 50},  {352, 168}, {380, 232}, {248, 160},
                                              {214, 112}, {332, 322}, {338, 414}, {266, 320}, {248, 410}};
  Figure figure;
  for (const Eigen::Vector2d& p : drawn)
    figure.joints_px.emplace_back(1240 + 5 * (p.x() - 300), 1754 + 5 * (p.y() - 230));
  for (const Bone& bone : stick.bones) figure.bones.emplace_back(bone.parent_joint, bone.child_joint);
  return figure;
}

Figure BentStickFigureOnA4(const Skeleton& stick) {
  Figure figure;
  // Pelvis, neck, head, then the arms and legs, left before right, as templates/stick.json lists its joints.
  figure.joints_px = {{1240, 1900}, {1240, 1300}, {1240, 1080}, {1490, 1500}, {1440, 1750}, {990, 1500},
                      {1060, 1730}, {1390, 2300}, {1290, 2680}, {1090, 2300}, {1190, 2680}};
  for (const Bone& bone : stick.bones) figure.bones.emplace_back(bone.parent_joint, bone.child_joint);
  return figure;
}

}  // namespace keysketch::testing
