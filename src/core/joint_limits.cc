#include "keysketch/core/joint_limits.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace keysketch {
namespace {

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// 1 at distance 0, falling linearly to 0.5 at `half_range` and beyond.
double Closeness(double distance, double half_range) {
  if (half_range <= 0) return 1.0;
  return 1.0 - 0.5 * std::min(1.0, std::abs(distance) / half_range);
}

// Distance of x outside [lo, hi]; 0 inside.
double Outside(double x, double lo, double hi) { return x < lo ? lo - x : (x > hi ? x - hi : 0.0); }

void AddScope(const JointVector& v, std::vector<int>* scope) {
  for (const auto& step : v.path) scope->push_back(step.bone);
}

void AddScope(const BodyFrame& f, std::vector<int>* scope) {
  AddScope(f.up, scope);
  AddScope(f.lateral, scope);
}

std::vector<int> Sorted(std::vector<int> scope) {
  std::sort(scope.begin(), scope.end());
  scope.erase(std::unique(scope.begin(), scope.end()), scope.end());
  return scope;
}

double BoneUncertainty(int bone, const std::vector<Eigen::Vector3d>& bv, const LimitTolerance& tol) {
  return tol.bone_uncertainty ? (*tol.bone_uncertainty)[bone] : DirectionUncertainty(bv[bone], tol.drawing_error);
}

double VectorUncertainty(const JointVector& v, const std::vector<Eigen::Vector3d>& bv, const LimitTolerance& tol) {
  if (v.path.size() == 1) return BoneUncertainty(v.path[0].bone, bv, tol);
  if (tol.vector_uncertainty) {
    const double cached = tol.vector_uncertainty->Find(v, bv);
    if (cached >= 0) return cached;
  }
  return DirectionUncertainty(VectorOf(v, bv), tol.drawing_error);
}

// The margin of a limit whose vectors have these uncertainties: the fixed slack plus their root-sum-square
// (independent errors rarely all push the same way).
double Margin(const LimitTolerance& tol, std::initializer_list<double> uncertainties) {
  double sum = 0;
  for (double u : uncertainties) sum += u * u;
  return tol.margin + std::sqrt(sum);
}

// Azimuth distance outside [lo, hi] on the circle; 0 inside.
double AzimuthOutside(double azimuth, double lo, double hi) {
  const double span = hi - lo;
  const double from_lo = std::remainder(azimuth - lo - M_PI, 2 * M_PI) + M_PI;  // in [0, 2π)
  if (from_lo <= span) return 0;
  return std::min(from_lo - span, 2 * M_PI - from_lo);
}

LimitResult Swing(const Skeleton& s, const SwingLimit& sw, const std::vector<Eigen::Vector3d>& bv,
                  const LimitTolerance& tol) {
  const FrameAxes axes = FrameOf(s.frames[sw.frame], bv);
  if (!axes.valid || bv[sw.bone].norm() == 0) return {};
  Eigen::Vector3d d = axes.world_from_frame.transpose() * bv[sw.bone].normalized();
  if (sw.mirrored) d.x() = -d.x();
  const Eigen::Vector3d c = sw.cone_from_frame * d;
  const double polar = std::atan2(std::hypot(c.x(), c.y()), c.z());
  const double azimuth = std::atan2(c.y(), c.x());
  double outside;
  if (polar < sw.rows.front().polar) {
    outside = sw.rows.front().polar - polar;
  } else if (polar > sw.rows.back().polar) {
    outside = polar - sw.rows.back().polar;
  } else {
    size_t i = 0;
    while (i + 1 < sw.rows.size() && sw.rows[i + 1].polar < polar) ++i;
    const SwingLimit::Row& a = sw.rows[i];
    const SwingLimit::Row& b = sw.rows[std::min(i + 1, sw.rows.size() - 1)];
    const double t = b.polar > a.polar ? (polar - a.polar) / (b.polar - a.polar) : 0;
    // An azimuth gap is an arc of length gap·sin(polar) on the sphere.
    outside = std::sin(polar) * AzimuthOutside(azimuth, a.azimuth_min + t * (b.azimuth_min - a.azimuth_min),
                                               a.azimuth_max + t * (b.azimuth_max - a.azimuth_max));
  }
  const BodyFrame& frame = s.frames[sw.frame];
  const double margin = Margin(tol, {BoneUncertainty(sw.bone, bv, tol), VectorUncertainty(frame.up, bv, tol),
                                     VectorUncertainty(frame.lateral, bv, tol)});
  return {std::max(0.0, outside - margin), Closeness(AngleBetween(sw.preferred, d), M_PI / 2)};
}

LimitResult Hinge(const Skeleton& s, const HingeLimit& h, const std::vector<Eigen::Vector3d>& bv,
                  const LimitTolerance& tol) {
  const int parent = s.bones[h.bone].parent_bone;
  if (bv[h.bone].norm() == 0 || bv[parent].norm() == 0) return {};
  const Eigen::Vector3d p = bv[parent].normalized(), c = bv[h.bone].normalized();
  double flexion = AngleBetween(p, c);
  const double bone_u = BoneUncertainty(h.bone, bv, tol), parent_u = BoneUncertainty(parent, bv, tol);
  double margin = Margin(tol, {bone_u, parent_u});
  double lo = h.min, hi = h.max;
  if (h.frame >= 0) {
    const FrameAxes axes = FrameOf(s.frames[h.frame], bv);
    Eigen::Vector3d axis = axes.world_from_frame * h.axis;
    axis -= axis.dot(p) * p;
    // With the parent bone along the hinge axis the bend side is unknowable: check the amount only.
    if (axes.valid && axis.norm() > 0.2) {
      const Eigen::Vector3d bend = axis.normalized().cross(p);
      flexion = std::atan2(c.dot(bend), c.dot(p));
      const BodyFrame& frame = s.frames[h.frame];
      margin = Margin(
          tol, {bone_u, parent_u, VectorUncertainty(frame.up, bv, tol), VectorUncertainty(frame.lateral, bv, tol)});
    } else {
      lo = 0;
      hi = std::max(std::abs(h.min), std::abs(h.max));
    }
  }
  return {std::max(0.0, Outside(flexion, lo - margin, hi + margin)),
          Closeness(flexion - h.preferred, 0.5 * (h.max - h.min))};
}

LimitResult Twist(const Skeleton& s, const TwistLimit& t, const std::vector<Eigen::Vector3d>& bv,
                  const LimitTolerance& tol) {
  const FrameAxes a = FrameOf(s.frames[t.frame], bv), b = FrameOf(s.frames[t.reference], bv);
  if (!a.valid || !b.valid) return {};
  const Eigen::Vector3d ya = a.world_from_frame.col(1), xa = a.world_from_frame.col(0);
  Eigen::Vector3d xb = b.world_from_frame.col(0);
  xb -= xb.dot(ya) * ya;
  if (xb.norm() < 1e-6) return {};
  const double twist = std::atan2(ya.dot(xb.cross(xa)), xb.dot(xa));
  const BodyFrame& fa = s.frames[t.frame];
  const BodyFrame& fb = s.frames[t.reference];
  const double margin = Margin(tol, {VectorUncertainty(fa.up, bv, tol), VectorUncertainty(fa.lateral, bv, tol),
                                     VectorUncertainty(fb.lateral, bv, tol)});
  return {Outside(twist, t.min - margin, t.max + margin), Closeness(twist - t.preferred, 0.5 * (t.max - t.min))};
}

LimitResult Angle(const AngleLimit& al, const std::vector<Eigen::Vector3d>& bv, const LimitTolerance& tol) {
  const Eigen::Vector3d a = VectorOf(al.a, bv), b = VectorOf(al.b, bv);
  if (a.norm() == 0 || b.norm() == 0) return {};
  const double angle = AngleBetween(a, b);
  const double margin = Margin(tol, {VectorUncertainty(al.a, bv, tol), VectorUncertainty(al.b, bv, tol)});
  return {Outside(angle, al.min - margin, al.max + margin), Closeness(angle - al.preferred, 0.5 * (al.max - al.min))};
}

}  // namespace

VectorUncertaintyCache::VectorUncertaintyCache(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& toward,
                                               double drawing_error) {
  std::vector<const JointVector*> vectors;
  for (const BodyFrame& f : skeleton.frames) vectors.insert(vectors.end(), {&f.up, &f.lateral});
  for (const JointLimit& l : skeleton.limits) {
    if (l.type == LimitType::kAngle) vectors.insert(vectors.end(), {&l.angle.a, &l.angle.b});
  }
  for (const JointVector* v : vectors) {
    if (v->path.size() < 2 || v->path.size() > 8) continue;
    Entry entry{v, {}};
    for (uint32_t bits = 0; bits < (1u << v->path.size()); ++bits) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < v->path.size(); ++i) {
        Eigen::Vector3d b = toward[v->path[i].bone];
        if (!(bits >> i & 1)) b.z() = -b.z();
        sum += v->path[i].sign * b;
      }
      entry.by_signs.push_back(DirectionUncertainty(sum, drawing_error));
    }
    entries_.push_back(std::move(entry));
  }
}

double VectorUncertaintyCache::Find(const JointVector& v, const std::vector<Eigen::Vector3d>& bv) const {
  for (const Entry& e : entries_) {
    if (e.vector != &v) continue;
    uint32_t bits = 0;
    for (size_t i = 0; i < v.path.size(); ++i) bits |= static_cast<uint32_t>(bv[v.path[i].bone].z() > 0) << i;
    return e.by_signs[bits];
  }
  return -1;
}

Eigen::Vector3d VectorOf(const JointVector& v, const std::vector<Eigen::Vector3d>& bone_vectors) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& step : v.path) sum += step.sign * bone_vectors[step.bone];
  return sum;
}

FrameAxes FrameOf(const BodyFrame& frame, const std::vector<Eigen::Vector3d>& bone_vectors) {
  FrameAxes axes;
  const Eigen::Vector3d up = VectorOf(frame.up, bone_vectors);
  Eigen::Vector3d lateral = VectorOf(frame.lateral, bone_vectors);
  if (up.norm() < 1e-12) return axes;
  const Eigen::Vector3d y = up.normalized();
  lateral -= lateral.dot(y) * y;
  if (lateral.norm() < 1e-6 * std::max(1.0, up.norm())) return axes;
  const Eigen::Vector3d x = lateral.normalized();
  axes.world_from_frame.col(0) = x;
  axes.world_from_frame.col(1) = y;
  axes.world_from_frame.col(2) = x.cross(y);
  axes.valid = true;
  return axes;
}

double DirectionUncertainty(const Eigen::Vector3d& v, double drawing_error) {
  if (drawing_error <= 0) return 0;
  const double length = v.norm();
  const double drawn = v.head<2>().norm();
  if (length <= drawing_error) return M_PI / 2;
  // Out of the image plane: the drawn length may be off by the error, which moves the elevation acos(drawn/length).
  const double e = drawing_error;
  const double elevation = std::acos(std::min(1.0, drawn / length));
  const double lower = std::acos(std::min(1.0, (drawn + e) / length));
  const double upper = std::acos(std::max(0.0, std::min(1.0, (drawn - e) / length)));
  const double out_of_plane = std::max(elevation - lower, upper - elevation);
  // In the image plane: the ends may move sideways by the error.
  const double in_plane = std::atan2(e, std::max(drawn, e));
  return std::min(M_PI / 2, out_of_plane + in_plane);
}

LimitResult EvaluateLimit(const Skeleton& skeleton, const JointLimit& limit,
                          const std::vector<Eigen::Vector3d>& bone_vectors, const LimitTolerance& tolerance) {
  switch (limit.type) {
    case LimitType::kSwing: return Swing(skeleton, limit.swing, bone_vectors, tolerance);
    case LimitType::kHinge: return Hinge(skeleton, limit.hinge, bone_vectors, tolerance);
    case LimitType::kTwist: return Twist(skeleton, limit.twist, bone_vectors, tolerance);
    case LimitType::kAngle: return Angle(limit.angle, bone_vectors, tolerance);
  }
  return {};
}

double EvaluateBalance(const BalancePreference& balance, const std::vector<Eigen::Vector3d>& bone_vectors) {
  const Eigen::Vector3d lean = VectorOf(balance.lean, bone_vectors);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d forward = VectorOf(balance.lateral, bone_vectors).cross(up);
  if (forward.norm() < 1e-9 || lean.norm() < 1e-12) return 1.0;
  if (lean.dot(forward) >= 0) return 1.0;
  return Closeness(AngleBetween(lean, up), M_PI / 2);
}

std::vector<int> LimitScope(const Skeleton& skeleton, const JointLimit& limit) {
  std::vector<int> scope;
  switch (limit.type) {
    case LimitType::kSwing:
      scope.push_back(limit.swing.bone);
      AddScope(skeleton.frames[limit.swing.frame], &scope);
      break;
    case LimitType::kHinge:
      scope.push_back(limit.hinge.bone);
      scope.push_back(skeleton.bones[limit.hinge.bone].parent_bone);
      if (limit.hinge.frame >= 0) AddScope(skeleton.frames[limit.hinge.frame], &scope);
      break;
    case LimitType::kTwist:
      AddScope(skeleton.frames[limit.twist.frame], &scope);
      AddScope(skeleton.frames[limit.twist.reference], &scope);
      break;
    case LimitType::kAngle:
      AddScope(limit.angle.a, &scope);
      AddScope(limit.angle.b, &scope);
      break;
  }
  return Sorted(scope);
}

std::vector<int> BalanceScope(const BalancePreference& balance) {
  std::vector<int> scope;
  AddScope(balance.lean, &scope);
  AddScope(balance.lateral, &scope);
  return Sorted(scope);
}

}  // namespace keysketch
