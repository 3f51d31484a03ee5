#include "keysketch/core/direction_prior.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "keysketch/core/joint_limits.h"

namespace keysketch {

namespace {

// atan(a) for a in [0, 1], within 1.7e-6 radians (a polynomial; checked on 2 million points).
double AtanOfUnit(double a) {
  const double s = a * a;
  return a *
         (0.99997726 + s * (-0.33262347 + s * (0.19354346 + s * (-0.11643287 + s * (0.05265332 + s * -0.01172120)))));
}

// atan2(y, x) within the same error, for y and x not both zero.
double RoughAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  double r = ay <= ax ? AtanOfUnit(ay / ax) : M_PI / 2 - AtanOfUnit(ax / ay);
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}

// The bin of value v (in bins) when the rough angle it was made from cannot have crossed a bin's edge: the rough
// angle is within 1e-5 radians of the exact one, `slack` is that in bins. Else −1.
int SureBin(double v, double slack) {
  const double bin = std::floor(v);
  return v - bin > slack && bin + 1 - v > slack ? static_cast<int>(bin) : -1;
}

}  // namespace

int SphericalDensity::Cell(const Eigen::Vector3d& d) const {
  // The search looks up every pose's bone directions: the bins are read from rough angles, and the exact
  // angles (two atan2 calls, a tenth of choosing a keyframe's labeling) are computed only near a bin's edge.
  constexpr double kRoughError = 1e-5;  // radians, six times the polynomial's
  if (const double across = std::sqrt(d.x() * d.x() + d.z() * d.z()); across > 0) {
    const double rough_polar = RoughAtan2(across, d.y());
    double rough_azimuth = RoughAtan2(d.x(), d.z());
    if (rough_azimuth < 0) rough_azimuth += 2 * M_PI;
    const int p = SureBin(rough_polar / M_PI * polar_bins, kRoughError / M_PI * polar_bins);
    const int a = SureBin(rough_azimuth / (2 * M_PI) * azimuth_bins, kRoughError / (2 * M_PI) * azimuth_bins);
    if (p >= 0 && a >= 0 && p < polar_bins && a < azimuth_bins) return p * azimuth_bins + a;
  }
  return ExactCell(d);
}

int SphericalDensity::ExactCell(const Eigen::Vector3d& d) const {
  const double polar = std::atan2(std::hypot(d.x(), d.z()), d.y());  // [0, π]
  double azimuth = std::atan2(d.x(), d.z());                         // (−π, π]
  if (azimuth < 0) azimuth += 2 * M_PI;
  const int p = std::min(polar_bins - 1, static_cast<int>(polar / M_PI * polar_bins));
  const int a = std::min(azimuth_bins - 1, static_cast<int>(azimuth / (2 * M_PI) * azimuth_bins));
  return p * azimuth_bins + a;
}

Eigen::Vector3d SphericalDensity::CellCentre(int cell) const {
  const int polar_row = cell / azimuth_bins, azimuth_column = cell % azimuth_bins;  // cells are row-major
  const double polar = (polar_row + 0.5) * M_PI / polar_bins;
  const double azimuth = (azimuth_column + 0.5) * 2 * M_PI / azimuth_bins;
  return {std::sin(polar) * std::sin(azimuth), std::cos(polar), std::sin(polar) * std::cos(azimuth)};
}

double SphericalDensity::LogDensity(const Eigen::Vector3d& d) const {
  if (log_density.empty()) return 0;
  return log_density[Cell(d)];
}

double SphericalDensity::MaxLogDensity() const {
  if (log_density.empty()) return 0;
  // Eight running maxima, not std::max_element's one: every keyframe's model reads every density's peak, and one
  // chain of comparisons waits on each before it (the compiler turns the eight into one vector instruction).
  std::array<float, 8> peak;
  peak.fill(log_density[0]);
  size_t i = 0;
  for (; i + 8 <= log_density.size(); i += 8) {
    for (size_t k = 0; k < 8; ++k) peak[k] = log_density[i + k] > peak[k] ? log_density[i + k] : peak[k];
  }
  for (; i < log_density.size(); ++i) peak[0] = log_density[i] > peak[0] ? log_density[i] : peak[0];
  return *std::max_element(peak.begin(), peak.end());
}

namespace {

// The body frame a bone's direction is best read in: its own swing limit's or the frame whose lateral axis it
// lies on, else the nearest ancestor's by the same rule (a stick figure's shin reads the frame across the knees
// its thigh spans), else the first.
int BodyFrameOf(const Skeleton& s, int bone) {
  for (int b = bone; b >= 0; b = s.bones[b].parent_bone) {
    for (const JointLimit& l : s.limits) {
      if (l.type == LimitType::kSwing && l.swing.bone == b) return l.swing.frame;
    }
    for (size_t f = 0; f < s.frames.size(); ++f) {
      for (const auto& step : s.frames[f].lateral.path) {
        if (step.bone == b) return static_cast<int>(f);
      }
    }
  }
  return s.frames.empty() ? -1 : 0;
}

bool HasSwing(const Skeleton& s, int bone) {
  return std::any_of(s.limits.begin(), s.limits.end(),
                     [&](const JointLimit& l) { return l.type == LimitType::kSwing && l.swing.bone == bone; });
}

bool IsFrameUp(const Skeleton& s, int bone, int* frame) {
  for (size_t f = 0; f < s.frames.size(); ++f) {
    if (s.frames[f].up.path.size() == 1 && s.frames[f].up.path[0].bone == bone) {
      *frame = static_cast<int>(f);
      return true;
    }
  }
  return false;
}

bool OnFrameLateral(const Skeleton& s, int bone) {
  for (const BodyFrame& f : s.frames) {
    for (const auto& step : f.lateral.path) {
      if (step.bone == bone) return true;
    }
  }
  return false;
}

Eigen::Vector3d InFrame(const Eigen::Vector3d& y_axis, const Eigen::Vector3d& lateral, const Eigen::Vector3d& v,
                        bool mirrored) {
  if (y_axis.norm() < 1e-12 || v.norm() < 1e-12) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d y = y_axis.normalized();
  Eigen::Vector3d x = lateral - lateral.dot(y) * y;
  if (x.norm() < 1e-6 * std::max(1.0, lateral.norm())) return Eigen::Vector3d::Zero();
  x.normalize();
  const Eigen::Vector3d z = x.cross(y);
  const Eigen::Vector3d d = v.normalized();
  return {mirrored ? -d.dot(x) : d.dot(x), d.dot(y), d.dot(z)};
}

}  // namespace

DirectionPrior CarryPrior(const DirectionPrior& prior, const Skeleton& skeleton) {
  DirectionPrior carried = PriorLayout(skeleton);
  for (size_t d = 0; d < carried.densities.size(); ++d) {
    const auto it = std::find(prior.density_names.begin(), prior.density_names.end(), carried.density_names[d]);
    SphericalDensity& density = carried.densities[d];
    if (it != prior.density_names.end()) {
      density = prior.densities[it - prior.density_names.begin()];
    } else {  // uniform over the sphere
      density.log_density.assign(static_cast<size_t>(density.polar_bins) * density.azimuth_bins,
                                 static_cast<float>(-std::log(4 * M_PI)));
    }
  }
  return carried;
}

DirectionPrior PriorLayout(const Skeleton& s) {
  DirectionPrior prior;
  if (s.frames.empty()) return prior;
  std::map<int, int> density_of_bone;  // left (or centre) bone → density
  for (int b = 0; b < s.bone_count(); ++b) {
    DirectionPriorTerm term;
    term.bone = b;
    const int child = s.bones[b].child_joint;
    term.mirrored = s.joint_side[child] == Side::kRight;
    int frame = -1;
    if (IsFrameUp(s, b, &frame)) {
      term.kind = PriorFrame::kWorldUp;
      term.frame = frame;
    } else if (HasSwing(s, b) || OnFrameLateral(s, b) || s.bones[b].parent_bone < 0) {
      term.kind = PriorFrame::kBody;
      term.frame = BodyFrameOf(s, b);
    } else {
      term.kind = PriorFrame::kParent;
      term.frame = BodyFrameOf(s, b);
    }
    // Left and right bones share a density: the bone whose child joint is the left of a pair names it.
    int key = b;
    if (term.mirrored) {
      const int left_child = s.mirror_joint[child];
      if (s.bone_into_joint[left_child] >= 0) key = s.bone_into_joint[left_child];
    }
    auto it = density_of_bone.find(key);
    if (it == density_of_bone.end()) {
      it = density_of_bone.emplace(key, static_cast<int>(prior.densities.size())).first;
      prior.densities.emplace_back();
      prior.density_names.push_back(s.bones[key].name);
    }
    term.density = it->second;
    prior.terms.push_back(term);
  }
  return prior;
}

Eigen::Vector3d PriorDirection(const Skeleton& s, const DirectionPriorTerm& term,
                               const std::vector<Eigen::Vector3d>& bv) {
  const BodyFrame& frame = s.frames[term.frame];
  const Eigen::Vector3d lateral = VectorOf(frame.lateral, bv);
  switch (term.kind) {
    case PriorFrame::kBody: return InFrame(VectorOf(frame.up, bv), lateral, bv[term.bone], term.mirrored);
    case PriorFrame::kParent: return InFrame(bv[s.bones[term.bone].parent_bone], lateral, bv[term.bone], term.mirrored);
    case PriorFrame::kWorldUp: return InFrame(Eigen::Vector3d::UnitY(), lateral, bv[term.bone], term.mirrored);
  }
  return Eigen::Vector3d::Zero();
}

std::vector<int> PriorScope(const Skeleton& s, const DirectionPriorTerm& term) {
  std::vector<int> scope{term.bone};
  const BodyFrame& frame = s.frames[term.frame];
  for (const auto& step : frame.lateral.path) scope.push_back(step.bone);
  if (term.kind == PriorFrame::kBody) {
    for (const auto& step : frame.up.path) scope.push_back(step.bone);
  }
  if (term.kind == PriorFrame::kParent) scope.push_back(s.bones[term.bone].parent_bone);
  std::sort(scope.begin(), scope.end());
  scope.erase(std::unique(scope.begin(), scope.end()), scope.end());
  return scope;
}

}  // namespace keysketch
