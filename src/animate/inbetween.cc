#include "keysketch/animate/inbetween.h"
#include "keysketch/core/check.h"

#include <algorithm>

namespace keysketch::animate {

std::vector<Eigen::Vector3d> RootTangents(const Animation& a) {
  const int n = a.key_count();
  std::vector<Eigen::Vector3d> m(n, Eigen::Vector3d::Zero());
  if (n < 2) return m;
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(0, k - 1), hi = std::min(n - 1, k + 1);
    m[k] = (a.keys[hi].root_position - a.keys[lo].root_position) / double(a.key_frames[hi] - a.key_frames[lo]);
  }
  return m;
}

Eigen::Vector3d RootVelocity(const Animation& a, double frame) {
  const int n = a.key_count();
  if (n < 2 || frame < a.key_frames.front() || frame >= a.key_frames.back()) {
    if (n >= 2 && frame == a.key_frames.back() && a.root_path == RootPath::kSpline) return RootTangents(a).back();
    return Eigen::Vector3d::Zero();
  }
  const int k =
      static_cast<int>(std::upper_bound(a.key_frames.begin(), a.key_frames.end(), frame) - a.key_frames.begin()) - 1;
  const double span = a.key_frames[k + 1] - a.key_frames[k];
  const Eigen::Vector3d& p0 = a.keys[k].root_position;
  const Eigen::Vector3d& p1 = a.keys[k + 1].root_position;
  if (a.root_path == RootPath::kLinear) return (p1 - p0) / span;
  const std::vector<Eigen::Vector3d> m = RootTangents(a);
  const double t = (frame - a.key_frames[k]) / span, t2 = t * t;
  // d/dt of the Hermite basis, divided by the span for per-frame units.
  return ((6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * span * m[k] + (-6 * t2 + 6 * t) * p1 +
          (3 * t2 - 2 * t) * span * m[k + 1]) /
         span;
}

AnimationPose SampleAnimation(const Animation& a, double frame) {
  KS_CHECK(a.key_count() > 0, "an animation without keys");
  const int n = a.key_count();
  if (n == 1 || frame <= a.key_frames.front()) return a.keys.front();
  if (frame >= a.key_frames.back()) return a.keys.back();
  const int k =
      static_cast<int>(std::upper_bound(a.key_frames.begin(), a.key_frames.end(), frame) - a.key_frames.begin()) - 1;
  const double span = a.key_frames[k + 1] - a.key_frames[k];
  const double t = (frame - a.key_frames[k]) / span;
  if (t == 0) return a.keys[k];
  const AnimationPose& p0 = a.keys[k];
  const AnimationPose& p1 = a.keys[k + 1];
  AnimationPose out;
  out.root_rotation = p0.root_rotation.slerp(t, p1.root_rotation);
  out.bone_rotation.resize(p0.bone_rotation.size());
  out.bone_length.resize(p0.bone_length.size());
  for (size_t b = 0; b < p0.bone_rotation.size(); ++b) {
    out.bone_rotation[b] = p0.bone_rotation[b].slerp(t, p1.bone_rotation[b]);
    out.bone_length[b] = (1 - t) * p0.bone_length[b] + t * p1.bone_length[b];
  }
  if (a.root_path == RootPath::kLinear) {
    out.root_position = (1 - t) * p0.root_position + t * p1.root_position;
  } else {
    // Cubic Hermite basis, tangents scaled from per-frame to the span.
    const std::vector<Eigen::Vector3d> m = RootTangents(a);
    const double t2 = t * t, t3 = t2 * t;
    out.root_position = (2 * t3 - 3 * t2 + 1) * p0.root_position + (t3 - 2 * t2 + t) * span * m[k] +
                        (-2 * t3 + 3 * t2) * p1.root_position + (t3 - t2) * span * m[k + 1];
  }
  return out;
}

namespace {

// Each quaternion on the same side as the previous key's, as Animation keeps them.
void SameSide(const Eigen::Quaterniond& before, Eigen::Quaterniond* q) {
  if (before.dot(*q) < 0) q->coeffs() = -q->coeffs();
}

}  // namespace

Animation CutAnimation(const Animation& animation, int first, int last) {
  Animation cut = animation;  // the skeleton, fps, root path and rest lengths stay
  cut.key_frames.clear();
  cut.keys.clear();
  auto add = [&](int frame, AnimationPose pose) {
    if (!cut.keys.empty()) {
      const AnimationPose& before = cut.keys.back();
      SameSide(before.root_rotation, &pose.root_rotation);
      for (size_t b = 0; b < pose.bone_rotation.size(); ++b) SameSide(before.bone_rotation[b], &pose.bone_rotation[b]);
    }
    cut.key_frames.push_back(frame);
    cut.keys.push_back(std::move(pose));
  };
  add(first, SampleAnimation(animation, first));
  for (int k = 0; k < animation.key_count(); ++k) {
    const int frame = animation.key_frames[k];
    if (frame > first && frame < last) add(frame, animation.keys[k]);
  }
  if (last > first) add(last, SampleAnimation(animation, last));
  return cut;
}

}  // namespace keysketch::animate
