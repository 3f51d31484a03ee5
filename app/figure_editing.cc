#include "figure_editing.h"

#include "keysketch/core/check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

namespace keysketch::app {
namespace {

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

void KeepCorners(const std::vector<Eigen::Vector2d>& points, size_t first, size_t last, double tolerance,
                 std::vector<bool>* keep) {
  if (last <= first + 1) return;
  double worst = -1;
  size_t at = first;
  for (size_t i = first + 1; i < last; ++i) {
    const double d = SegmentDistance(points[i], points[first], points[last]);
    if (d > worst) worst = d, at = i;
  }
  if (worst <= tolerance) return;
  (*keep)[at] = true;
  KeepCorners(points, first, at, tolerance, keep);
  KeepCorners(points, at, last, tolerance, keep);
}

struct Loop {
  Eigen::Vector2d centre;
  double radius;
};

// A drawn circle: its ends meet, and it encloses a good share of the square on its extent (a stroke out and back
// meets itself too, but encloses nothing).
std::optional<Loop> AsLoop(const std::vector<Eigen::Vector2d>& points, const StrokeOptions& options) {
  if (points.size() < 8) return std::nullopt;
  Eigen::Vector2d low = points[0], high = points[0];
  for (const Eigen::Vector2d& p : points) low = low.cwiseMin(p), high = high.cwiseMax(p);
  const double extent = (high - low).norm();
  if (extent < 3 * options.min_bone_px) return std::nullopt;
  if ((points.front() - points.back()).norm() > std::max(options.snap_radius_px, 0.25 * extent)) return std::nullopt;
  double area = 0;  // shoelace, and the area's centroid
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& a = points[i];
    const Eigen::Vector2d& b = points[(i + 1) % points.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    area += cross / 2;
    centroid += (a + b) * cross / 6;
  }
  // A circle encloses 0.39 of the square on its bounding box's diagonal, a flattened ellipse (1 : 3) 0.2.
  if (std::abs(area) < 0.15 * extent * extent) return std::nullopt;
  return Loop{centroid / area, std::sqrt(std::abs(area) / M_PI)};
}

std::vector<int> BonesAt(const Figure& figure) {
  std::vector<int> count(figure.joints_px.size(), 0);
  for (auto [a, b] : figure.bones) ++count[a], ++count[b];
  return count;
}

// A head: a joint at the loop's centre, joined to the joint nearest its outline when one is near it.
int AddHead(io::ProjectKeyframe* keyframe, const Loop& loop, const StrokeOptions& options) {
  Figure& figure = keyframe->figure;
  if (NearestJoint(figure, loop.centre, kCoincidentJointPx) >= 0) return 0;
  int touched = -1;
  double best = options.snap_radius_px;
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    const double off_outline = std::abs((figure.joints_px[j] - loop.centre).norm() - loop.radius);
    if (off_outline <= best) best = off_outline, touched = static_cast<int>(j);
  }
  const int head = static_cast<int>(figure.joints_px.size());
  figure.joints_px.push_back(loop.centre);
  if (touched < 0) return 1;  // drawn before the body: a joint of its own until a stroke joins it
  int stroke = 0;
  for (int s : keyframe->bone_strokes) stroke = std::max(stroke, s + 1);
  figure.bones.emplace_back(touched, head);
  keyframe->bone_strokes.push_back(stroke);
  return 1;
}

}  // namespace

int SplitBone(io::ProjectKeyframe* keyframe, int bone, const Eigen::Vector2d& at) {
  Figure& figure = keyframe->figure;
  KS_CHECK(bone >= 0 && bone < static_cast<int>(figure.bones.size()), "a bone of the keyframe");
  const auto [a, b] = figure.bones[bone];
  const Eigen::Vector2d pa = figure.joints_px[a], ab = figure.joints_px[b] - pa;
  const double t = std::clamp((at - pa).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.1, 0.9);
  const int joint = static_cast<int>(figure.joints_px.size());
  figure.joints_px.push_back(pa + t * ab);
  figure.bones[bone] = {a, joint};
  figure.bones.emplace_back(joint, b);
  keyframe->bone_strokes.push_back(keyframe->bone_strokes[bone]);
  return joint;
}

bool MergeJoints(io::ProjectKeyframe* keyframe, int keep, int drop) {
  Figure& figure = keyframe->figure;
  const int n = static_cast<int>(figure.joints_px.size());
  if (keep == drop || keep < 0 || drop < 0 || keep >= n || drop >= n) return false;
  std::vector<std::pair<int, int>> bones;
  std::vector<int> strokes;
  std::set<std::pair<int, int>> seen;
  auto renumber = [&](int j) { return j == drop ? (keep > drop ? keep - 1 : keep) : (j > drop ? j - 1 : j); };
  for (size_t i = 0; i < figure.bones.size(); ++i) {
    const int a = renumber(figure.bones[i].first), c = renumber(figure.bones[i].second);
    if (a == c || !seen.insert(std::minmax(a, c)).second) continue;
    bones.emplace_back(a, c);
    strokes.push_back(keyframe->bone_strokes[i]);
  }
  figure.joints_px.erase(figure.joints_px.begin() + drop);
  figure.bones = std::move(bones);
  keyframe->bone_strokes = std::move(strokes);
  return true;
}

std::vector<Eigen::Vector2d> StrokeCorners(const std::vector<Eigen::Vector2d>& points, double tolerance_px) {
  if (points.size() < 2) return points;
  std::vector<bool> keep(points.size(), false);
  keep.front() = keep.back() = true;
  KeepCorners(points, 0, points.size() - 1, tolerance_px, &keep);
  std::vector<Eigen::Vector2d> corners;
  for (size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) corners.push_back(points[i]);
  }
  return corners;
}

int NearestJoint(const Figure& figure, const Eigen::Vector2d& point, double radius_px) {
  int best = -1;
  double best_d = radius_px;
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    const double d = (figure.joints_px[j] - point).norm();
    if (d <= best_d) best_d = d, best = static_cast<int>(j);
  }
  return best;
}

int NearestBone(const Figure& figure, const Eigen::Vector2d& point, double radius_px) {
  int best = -1;
  double best_d = radius_px;
  for (size_t b = 0; b < figure.bones.size(); ++b) {
    const auto [i, j] = figure.bones[b];
    const double d = SegmentDistance(point, figure.joints_px[i], figure.joints_px[j]);
    if (d <= best_d) best_d = d, best = static_cast<int>(b);
  }
  return best;
}

namespace {

// A stroke's corners as joints: an existing joint's index (>= 0), or -(i + 1) for the i-th corner in `fresh`, a
// joint made only when a bone needs it.
struct Chain {
  std::vector<int> joints;
  std::vector<Eigen::Vector2d> fresh;
  Eigen::Vector2d Position(const Figure& figure, int c) const { return c >= 0 ? figure.joints_px[c] : fresh[-c - 1]; }
};

// The joint a stroke's corner `i` snaps to, or -1: a joint nearby, a lone joint (a head) farther for the ends, or a
// bone's middle, split there, for the start.
int SnapCorner(io::ProjectKeyframe* keyframe, const std::vector<Eigen::Vector2d>& corners, size_t i,
               const std::vector<int>& bones_at, const StrokeOptions& options) {
  const Figure& figure = keyframe->figure;
  const Eigen::Vector2d& c = corners[i];
  // Snap within the radius, but never across more than 40% of the bone being drawn, so that a short bone (a
  // pelvis, a clavicle) can start at a joint and end just beside it.
  const Eigen::Vector2d& neighbour = corners[i == 0 ? std::min<size_t>(1, corners.size() - 1) : i - 1];
  const double radius = std::min(options.snap_radius_px, 0.4 * (c - neighbour).norm());
  int snapped = NearestJoint(figure, c, radius);
  const bool end = i == 0 || i + 1 == corners.size();
  if (snapped < 0 && end) {
    // A head drawn before the body is joined from as far as its outline would be.
    const int lone = NearestJoint(figure, c, 3 * options.snap_radius_px);
    if (lone >= 0 && lone < static_cast<int>(bones_at.size()) && bones_at[lone] == 0) snapped = lone;
  }
  if (snapped < 0 && i == 0) {
    // A start on a bone's middle: the limb starts there (arms drawn from the body line). Only the start: a limb
    // drawn out from the body may end beside another bone (a hand by the hip) without joining it.
    const int bone = NearestBone(figure, c, radius);
    if (bone >= 0) snapped = SplitBone(keyframe, bone, c);
  }
  return snapped;
}

Chain ChainOfStroke(io::ProjectKeyframe* keyframe, const std::vector<Eigen::Vector2d>& points,
                    const StrokeOptions& options) {
  const std::vector<int> bones_at = BonesAt(keyframe->figure);
  const std::vector<Eigen::Vector2d> corners = StrokeCorners(points, options.corner_tolerance_px);
  Chain chain;
  for (size_t i = 0; i < corners.size(); ++i) {
    const int snapped = SnapCorner(keyframe, corners, i, bones_at, options);
    if (snapped >= 0) {
      if (chain.joints.empty() || chain.joints.back() != snapped) chain.joints.push_back(snapped);
      continue;
    }
    // A new corner too close to the previous one is the same point: drop it.
    const Eigen::Vector2d& c = corners[i];
    if (!chain.joints.empty() &&
        (chain.Position(keyframe->figure, chain.joints.back()) - c).norm() < options.min_bone_px) {
      continue;
    }
    chain.fresh.push_back(c);
    chain.joints.push_back(-static_cast<int>(chain.fresh.size()));
  }
  return chain;
}

}  // namespace

int AddStroke(io::ProjectKeyframe* keyframe, const std::vector<Eigen::Vector2d>& points, const StrokeOptions& options) {
  if (std::optional<Loop> loop = AsLoop(points, options)) return AddHead(keyframe, *loop, options);
  const Chain chain = ChainOfStroke(keyframe, points, options);
  Figure& figure = keyframe->figure;
  int stroke = 0;
  for (int s : keyframe->bone_strokes) stroke = std::max(stroke, s + 1);
  std::set<std::pair<int, int>> existing;
  for (auto [a, b] : figure.bones) existing.insert(std::minmax(a, b));
  std::vector<int> made(chain.fresh.size(), -1);
  auto joint_of = [&](int c) {
    if (c >= 0) return c;
    int& j = made[-c - 1];
    if (j < 0) {
      j = static_cast<int>(figure.joints_px.size());
      figure.joints_px.push_back(chain.fresh[-c - 1]);
    }
    return j;
  };
  int added = 0;
  const std::vector<int>& joints = chain.joints;
  for (size_t i = 1; i < joints.size(); ++i) {
    if ((chain.Position(figure, joints[i]) - chain.Position(figure, joints[i - 1])).norm() < options.min_bone_px)
      continue;
    if (joints[i] >= 0 && joints[i - 1] >= 0 && existing.count(std::minmax(joints[i], joints[i - 1]))) continue;
    const int a = joint_of(joints[i - 1]), b = joint_of(joints[i]);
    // A stroke out to a new point and back to where it began would draw that bone twice (a file then refused).
    if (existing.count(std::minmax(a, b))) continue;
    figure.bones.emplace_back(a, b);
    existing.insert(std::minmax(a, b));
    keyframe->bone_strokes.push_back(stroke);
    ++added;
  }
  return added;
}

bool DeleteStroke(io::ProjectKeyframe* keyframe, int stroke) {
  Figure& figure = keyframe->figure;
  std::vector<std::pair<int, int>> bones;
  std::vector<int> strokes;
  for (size_t b = 0; b < figure.bones.size(); ++b) {
    if (keyframe->bone_strokes[b] == stroke) continue;
    bones.push_back(figure.bones[b]);
    strokes.push_back(keyframe->bone_strokes[b]);
  }
  if (bones.size() == figure.bones.size()) return false;
  std::vector<int> used(figure.joints_px.size(), 0);
  for (auto [a, b] : bones) used[a] = used[b] = 1;
  std::vector<int> remap(figure.joints_px.size(), -1);
  std::vector<Eigen::Vector2d> joints;
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    if (!used[j]) continue;
    remap[j] = static_cast<int>(joints.size());
    joints.push_back(figure.joints_px[j]);
  }
  for (auto& [a, b] : bones) a = remap[a], b = remap[b];
  figure.joints_px = std::move(joints);
  figure.bones = std::move(bones);
  keyframe->bone_strokes = std::move(strokes);
  return true;
}

}  // namespace keysketch::app
