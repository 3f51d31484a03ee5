// The residuals of the keyframe optimization (paper §4, eqs. 4–8), one functor per term, for Ceres' automatic
// differentiation (AutoDiffCostFunction, DynamicAutoDiffCostFunction) or numeric differentiation. Private to
// src/solve.
//
// The unknowns, per keyframe f (template units, Y up, Z towards the viewer):
//   (X_j, Y_j)  each joint's place in the image plane                            — a block of 2 per joint;
//   z_j         each non-root joint's depth relative to its parent joint,
//               z_j = Z_j − Z_parent(j): the depth offset of the bone ending at j — a block of 1 per non-root joint;
//   c_f         the keyframe's depth placement: the root's depth, Z_root = c_f   — a block of 1 per keyframe.
// A joint's depth in the scene is then Z_j = c_f + Σ z_i over the joints i on the path from the root to j. This is
// the paper's unknown p_jf = (X, Y, Z) under a linear change of variables, so the objective is the paper's; it
// makes the soft motions — a whole keyframe, or a limb below one bone, moving in depth — single variables, which
// Levenberg–Marquardt's per-variable damping otherwise slows to a crawl.
//
// Every residual is in template units and carries its weight as sqrt(2·w), so that Ceres' cost ½·Σ r² equals the
// paper's objective Σ w_i·E_i (eq. 9) term by term. Eq. 8's weight depends on the squashiness; BoneTerms applies it
// through a pointer the optimizer can change without rebuilding the problem, so LengthTerm carries only the sqrt(2).
#pragma once

#include <cmath>
#include <vector>

namespace keysketch::optimization {

// sqrt(2·w): the factor that makes ½·r² = w·e².
inline double ResidualScale(double weight) { return std::sqrt(2 * weight); }

// Eq. 4, fidelity to the drawing. With q = (u, v) the drawn joint (pixels, y down) and s the keyframe's scale
// (pixels per template unit), the camera maps p to s·(X, −Y), so
//   r = k · (q − s·(X, −Y)) / s = k · (u/s − X, v/s + Y),        k = sqrt(2·w4)
// i.e. the paper's ‖q − s·[I₂ 0]·p‖² divided by s²: measured in template units like every other term, so the
// weights of table 1 compare like with like whatever the drawing's pixel scale (with s = 1, as in the paper's
// setting of lengths measured on the drawings, it is eq. 4 exactly). Residuals: 2. Blocks: the joint's (X, Y).
struct FidelityTerm {
  FidelityTerm(double u_px, double v_px, double scale, double k) : x(u_px / scale), y(-v_px / scale), k(k) {}
  template <typename T>
  bool operator()(const T* xy, T* r) const {
    r[0] = k * (T(x) - xy[0]);
    r[1] = k * (T(y) - xy[1]);
    return true;
  }
  double x, y;  // the drawn joint in world units: (u/s, −v/s)
  double k;
};

// The difference of two scene depths, Z_a − Z_b, as a signed sum of 1-parameter blocks (relative depths z and
// placements c): Z_a − Z_b = Σ_i sign_i · x_i. Blocks shared by both paths (common ancestors in one keyframe)
// cancel and are left out, as Ceres takes each block once. The three depth-comparing terms below are this with
// their own weights; each is a DynamicAutoDiffCostFunction with one 1-parameter block per sign.
struct DepthDifference {
  DepthDifference(std::vector<double> signs, double k) : signs(std::move(signs)), k(k) {}
  template <typename T>
  T Difference(T const* const* x) const {
    T d(0);
    for (size_t i = 0; i < signs.size(); ++i) d += T(signs[i]) * x[i][0];
    return d;
  }
  std::vector<double> signs;  // +1 for blocks on the path to a, −1 for those on the path to b
  double k;
};

// Eq. 5, depth coherence of joint j between neighbouring keyframes f and f+1:
//   r = k · (Z_jf − Z_j,f+1),        k = sqrt(2·w5),    Z_jf = c_f + Σ_path z
// Residuals: 1. Blocks: c_f and the z on j's path in f (+1), c_f+1 and the z on j's path in f+1 (−1).
struct DepthCoherenceTerm : DepthDifference {
  using DepthDifference::DepthDifference;
  template <typename T>
  bool operator()(T const* const* x, T* r) const {
    r[0] = k * Difference(x);
    return true;
  }
};

// Eq. 6, coincidence within one keyframe: joints j ≠ k drawn within ε of each other (hands that touch) share a
// depth:
//   r = k · (Z_jf − Z_kf),        k = sqrt(2·w6)
// Residuals: 1. Blocks: the z on the tree path from k to j (+1 on j's side below their common ancestor, −1 on k's).
struct CoincidenceTerm : DepthDifference {
  using DepthDifference::DepthDifference;
  template <typename T>
  bool operator()(T const* const* x, T* r) const {
    r[0] = k * Difference(x);
    return true;
  }
};

// Eq. 6, coincidence across keyframes: a joint drawn within ε of its place in the next keyframe (a planted foot)
// keeps its depth:
//   r = k · (Z_jf − Z_j,f+1),        k = sqrt(2·w6)
// Eq. 5's formula with eq. 6's weight. Residuals: 1. Blocks: as DepthCoherenceTerm.
struct StationaryTerm : DepthDifference {
  using DepthDifference::DepthDifference;
  template <typename T>
  bool operator()(T const* const* x, T* r) const {
    r[0] = k * Difference(x);
    return true;
  }
};

// Eq. 7, each bone keeps the towards/away direction the user chose. With σ = +1 when the chosen pose has the
// child joint nearer the viewer, −1 otherwise, z the bone's depth offset Z_child − Z_parent, τ ≥ 0 a margin, the
// shortfall x = τ − σ·z and δ = τ/4 a rounding width:
//   r = k · h(x),   h(x) = 0 for x ≤ −δ,  (x + δ)²/(4δ) for |x| < δ,  x for x ≥ δ,        k = sqrt(2·w7)
// a max(0, x) with its corner rounded by a parabola (h and h' continuous), so that Gauss–Newton does not bounce
// across the kink; it is exactly max(0, x) outside ±δ. The paper writes max(0, (Z'_j − Z_k)·sign(Z'_k − Z'_j)),
// comparing the new child depth with the parent's depth in the chosen pose Z'; comparing with the parent's new
// depth keeps the term's meaning ("dZ keeps its sign") when the keyframe or a limb moves in depth, which eqs. 5–6
// make it do. The margin keeps the soft penalty's equilibrium on the chosen side of zero rather than just past it.
// Residuals: 1. Blocks: the child joint's z (1).
struct DirectionTerm {
  DirectionTerm(bool toward, double margin, double k)
      : sign(toward ? 1.0 : -1.0), margin(margin), width(margin / 4), k(k) {}
  template <typename T>
  bool operator()(const T* z, T* r) const {
    const T x = T(margin) - T(sign) * z[0];
    const T d(width);
    if (x <= -d) {
      r[0] = T(0);
    } else if (x < d) {
      r[0] = k * (x + d) * (x + d) / (T(4) * d);
    } else {
      r[0] = k * x;
    }
    return true;
  }
  double sign, margin, width, k;
};

// Eq. 8, bone length (l_b − ‖d‖)², d = p_child − p_parent = (X_c − X_p, Y_c − Y_p, z_c), l_b the bone's template
// length (template units), as a 3-vector along the bone:
//   r = sqrt(2) · (1 − l_b/‖d‖) · d,        so  ½‖r‖² = (‖d‖ − l_b)²  exactly: the paper's term.
// This is the lifted form p_child − p_parent − l_b·u (u a unit vector) with u eliminated in closed form (u = d/‖d‖,
// its minimiser). Unlike the scalar residual l_b − ‖d‖, whose Jacobian sees only the change of length, the vector's
// Jacobian also sees the bone turning (factor 1 − l_b/‖d‖ across it), which keeps Gauss–Newton from crawling along
// the curved valley of a bone trading its depth for its drawn extent — without the extra unknowns u.
// ‖d‖ is taken as sqrt(‖d‖² + 1e-24) so that a bone of zero extent (direction undefined) gives a finite residual. The weight w8 (from the
// squashiness) is applied by the optimizer's loss function. Residuals: 3. Blocks: the parent's (X, Y) (2), the
// child's (X, Y) (2), the child's z (1).
struct LengthTerm {
  explicit LengthTerm(double length) : length(length) {}
  template <typename T>
  bool operator()(const T* parent_xy, const T* child_xy, const T* child_z, T* r) const {
    using std::sqrt;
    const T dx = child_xy[0] - parent_xy[0], dy = child_xy[1] - parent_xy[1], dz = child_z[0];
    const T norm = sqrt(dx * dx + dy * dy + dz * dz + T(1e-24));
    const T scale = T(M_SQRT2) * (T(1) - T(length) / norm);
    r[0] = scale * dx;
    r[1] = scale * dy;
    r[2] = scale * dz;
    return true;
  }
  double length;
};

// Eqs. 4, 7 and 8 of one bone, on the blocks they share, as one residual block: the fidelity of the bone's child
// joint (eq. 4), its direction (eq. 7, when it has one) and its length (eq. 8, times sqrt(w8)):
//   r = (FidelityTerm(child_xy) [2],  DirectionTerm(child_z) [1; 0 for a bone without one],
//        sqrt(w8) · LengthTerm(parent_xy, child_xy, child_z) [3])
// The residuals are the three functors' own, so the objective is their sum; one block instead of three is a third
// of the blocks Ceres visits per evaluation (its per-block work dominated the Jacobians' time). sqrt(w8) is read
// through `length_scale` at every evaluation: the slider changes eq. 8's weight without rebuilding the problem.
// Residuals: 6. Blocks: the parent's (X, Y) (2), the child's (X, Y) (2), the child's z (1).
struct BoneTerms {
  static constexpr int kResiduals = 6, kFidelity = 0, kDirection = 2, kLength = 3;
  FidelityTerm fidelity;
  DirectionTerm direction;
  bool has_direction;
  LengthTerm length;
  const double* length_scale;  // sqrt(w8)
  template <typename T>
  bool operator()(const T* parent_xy, const T* child_xy, const T* child_z, T* r) const {
    fidelity(child_xy, r + kFidelity);
    if (has_direction) {
      direction(child_z, r + kDirection);
    } else {
      r[kDirection] = T(0);
    }
    length(parent_xy, child_xy, child_z, r + kLength);
    for (int i = kLength; i < kLength + 3; ++i) r[i] *= *length_scale;
    return true;
  }
};

}  // namespace keysketch::optimization
