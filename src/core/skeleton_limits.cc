// The joint limits of a template (swing, hinge, twist, angle), checked and turned into the Skeleton's
// JointLimits; part of BuildSkeleton (skeleton_builder_internal.h).
#include "skeleton_builder_internal.h"

namespace keysketch::internal {

bool SkeletonBuilder::Range(const std::array<double, 2>& r, const std::string& place, double lo, double hi) {
  if (!std::isfinite(r[0]) || !std::isfinite(r[1])) return Fail(place, "not a finite number");
  if (r[0] >= r[1]) return Fail(place, "min must be less than max");
  if (r[0] < lo || r[1] > hi) {
    return Fail(place, "must lie within [" + std::to_string(static_cast<int>(lo)) + ", " +
                           std::to_string(static_cast<int>(hi)) + "] degrees");
  }
  return true;
}

bool SkeletonBuilder::Preferred(const std::optional<double>& p, const std::array<double, 2>& range,
                                const std::string& place, double* out) {
  double deg = p ? *p : 0.5 * (range[0] + range[1]);
  if (!std::isfinite(deg) || deg < range[0] || deg > range[1]) return Fail(place, "must lie within the range");
  *out = deg * kDegree;
  return true;
}

bool SkeletonBuilder::Angles(const RawLimit& rl, const std::string& place, const std::string& range_place, double lo,
                             double hi, double* min, double* max, double* preferred) {
  if (!Range(rl.range, place + range_place, lo, hi)) return false;
  *min = rl.range[0] * kDegree;
  *max = rl.range[1] * kDegree;
  return Preferred(rl.preferred, rl.range, place + "/preferred", preferred);
}

bool SkeletonBuilder::Limits() {
  for (size_t l = 0; l < raw_.limits.size(); ++l) {
    const RawLimit& rl = raw_.limits[l];
    const std::string place = "/limits/" + std::to_string(l);
    if (rl.type == "twist") {
      if (!TwistOf(rl, place)) return false;
      continue;
    }
    if (rl.type == "angle") {
      if (!AngleOf(rl, place)) return false;
      continue;
    }
    if (rl.type != "swing" && rl.type != "hinge") {
      return Fail(place + "/type", "unknown limit type '" + rl.type + "' (swing, hinge, twist or angle)");
    }
    if (rl.bones.empty()) return Fail(place + "/bones", "a " + rl.type + " limit needs at least one bone");
    for (size_t i = 0; i < rl.bones.size(); ++i) {
      int bone = s_.FindBone(rl.bones[i]);
      const std::string bone_place = place + "/bones/" + std::to_string(i);
      if (bone < 0) return Fail(bone_place, "unknown bone '" + rl.bones[i] + "'");
      bool ok = rl.type == "swing" ? SwingOf(rl, place, bone) : HingeOf(rl, place, bone, bone_place);
      if (!ok) return false;
    }
  }
  return true;
}

bool SkeletonBuilder::SwingOf(const RawLimit& rl, const std::string& place, int bone) {
  JointLimit limit{LimitType::kSwing, s_.bones[bone].name + " " + rl.joint + " swing", {}, {}, {}, {}};
  SwingLimit& sw = limit.swing;
  sw.bone = bone;
  if (!FrameOf(rl.frame, place + "/frame", &sw.frame)) return false;
  sw.mirrored = s_.joint_side[s_.bones[bone].child_joint] == Side::kRight;
  Eigen::Vector3d pole, zero, toward;
  if (!Direction(rl.pole, place + "/pole", &pole) || !Direction(rl.zero, place + "/zero", &zero) ||
      !Direction(rl.toward, place + "/toward", &toward)) {
    return false;
  }
  zero -= zero.dot(pole) * pole;
  if (zero.norm() < 1e-6) return Fail(place + "/zero", "must not be parallel to the pole");
  zero.normalize();
  toward -= toward.dot(pole) * pole + toward.dot(zero) * zero;
  if (toward.norm() < 1e-6) return Fail(place + "/toward", "must not lie in the plane of pole and zero");
  toward.normalize();
  sw.cone_from_frame.row(0) = zero;
  sw.cone_from_frame.row(1) = toward;
  sw.cone_from_frame.row(2) = pole;
  if (rl.ranges.empty()) return Fail(place + "/ranges", "a swing needs at least one row");
  for (size_t i = 0; i < rl.ranges.size(); ++i) {
    const auto& row = rl.ranges[i];
    const std::string row_place = place + "/ranges/" + std::to_string(i);
    if (!std::isfinite(row[0]) || !std::isfinite(row[1]) || !std::isfinite(row[2])) {
      return Fail(row_place, "not a finite number");
    }
    if (row[0] < 0 || row[0] > 180) return Fail(row_place + "/0", "a polar angle lies within [0, 180]");
    if (i > 0 && row[0] <= rl.ranges[i - 1][0]) return Fail(row_place + "/0", "rows must be sorted by polar angle");
    if (row[1] > row[2] || row[2] - row[1] > 360) {
      return Fail(row_place, "azimuth min must not exceed max, and they may span at most 360 degrees");
    }
    sw.rows.push_back({row[0] * kDegree, row[1] * kDegree, row[2] * kDegree});
  }
  double polar, azimuth;
  if (rl.preferred_swing) {
    polar = (*rl.preferred_swing)[0];
    azimuth = (*rl.preferred_swing)[1];
    if (!std::isfinite(polar) || !std::isfinite(azimuth)) return Fail(place + "/preferred", "not a finite number");
  } else {
    polar = 0.5 * (rl.ranges.front()[0] + rl.ranges.back()[0]);
    const auto& mid = rl.ranges[rl.ranges.size() / 2];
    azimuth = 0.5 * (mid[1] + mid[2]);
  }
  const double p = polar * kDegree, a = azimuth * kDegree;
  sw.preferred = sw.cone_from_frame.transpose() *
                 Eigen::Vector3d(std::sin(p) * std::cos(a), std::sin(p) * std::sin(a), std::cos(p));
  s_.limits.push_back(limit);
  return true;
}

bool SkeletonBuilder::HingeOf(const RawLimit& rl, const std::string& place, int bone, const std::string& bone_place) {
  JointLimit limit{LimitType::kHinge, s_.bones[bone].name + " " + rl.joint + " hinge", {}, {}, {}, {}};
  HingeLimit& h = limit.hinge;
  h.bone = bone;
  if (s_.bones[bone].parent_bone < 0) return Fail(bone_place, "a hinge needs a bone with a parent bone");
  if (!rl.frame.empty()) {
    if (!FrameOf(rl.frame, place + "/frame", &h.frame)) return false;
    if (!Direction(rl.axis, place + "/axis", &h.axis)) return false;
  }
  // Measured about an axis in a frame, flexion may be negative; between the two bones, it is not.
  if (!Angles(rl, place, "/flexion", rl.frame.empty() ? 0 : -180, 180, &h.min, &h.max, &h.preferred)) return false;
  s_.limits.push_back(limit);
  return true;
}

bool SkeletonBuilder::TwistOf(const RawLimit& rl, const std::string& place) {
  JointLimit limit{LimitType::kTwist, rl.joint + " twist", {}, {}, {}, {}};
  TwistLimit& t = limit.twist;
  if (!FrameOf(rl.frame, place + "/frame", &t.frame) || !FrameOf(rl.reference, place + "/reference", &t.reference)) {
    return false;
  }
  if (t.frame == t.reference) return Fail(place + "/reference", "must differ from frame");
  if (!Angles(rl, place, "/range", -180, 180, &t.min, &t.max, &t.preferred)) return false;
  s_.limits.push_back(limit);
  return true;
}

bool SkeletonBuilder::AngleOf(const RawLimit& rl, const std::string& place) {
  JointLimit limit{LimitType::kAngle, rl.joint + " angle", {}, {}, {}, {}};
  AngleLimit& a = limit.angle;
  if (!Vector(rl.a, place + "/a", &a.a) || !Vector(rl.b, place + "/b", &a.b)) return false;
  if (!Angles(rl, place, "/range", 0, 180, &a.min, &a.max, &a.preferred)) return false;
  s_.limits.push_back(limit);
  return true;
}

}  // namespace keysketch::internal
