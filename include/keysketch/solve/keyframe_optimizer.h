// Keyframe optimization (paper §4, eqs. 4–9): once a pose is chosen for every keyframe, move all joints of all
// keyframes at once to minimise Σ w_i·E_i —
//   eq. 4 fidelity to the drawn joints · eq. 5 depth coherence between neighbouring keyframes · eq. 6 coincidence
//   (joints drawn within ε share a depth, in one keyframe or across two) · eq. 7 each bone keeps its chosen
//   towards/away direction · eq. 8 bone length, weighted by the squashiness control —
// with Ceres Solver and automatic differentiation. docs/optimization.md has the terms, the weights, the squashiness
// mapping, the depth gauge and measured speed. This header is Ceres-free; Ceres is private to keysketch_optimize.
//
// Precompute once, solve many times: KeyframeOptimizer builds the problem once and re-solves from its last
// solution when only the squashiness changes (a slider that re-solves on every tick).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/sequence.h"

namespace keysketch {

// The objective's terms, in the paper's order.
enum class Term : int { kFidelity = 0, kCoherence, kCoincidence, kDirection, kLength };
inline constexpr int kTermCount = 5;
// "fidelity (eq. 4)", …
const char* TermName(Term term);

// The weights w_i of eq. 9 (paper, table 1). Every term is measured in template units (see docs/optimization.md).
struct OptimizerWeights {
  double fidelity = 200;  // eq. 4
  double coherence = 1;   // eq. 5
  // Eq. 6, two joints drawn touching within one keyframe (hands together). Table 1 gives 25 for both halves of
  // eq. 6; with 25 the touch is a weak pull against the six bones between two hands (drawn touching with 1% noise,
  // they ended up to 1.5% of the figure's height apart in depth), 250 holds them within 0.2%
  // (docs/optimization.md). Paired with a tighter touch_epsilon, which keeps it off joints merely drawn near.
  double touch = 250;
  double coincidence = 25;    // eq. 6, a joint drawn in one place in neighbouring keyframes (planted feet)
  double direction = 200;     // eq. 7
  double length_rigid = 1e4;  // eq. 8 at squashiness 0: bones hold their length 50× harder than joints their place
  double length_free = 1e-2;  // eq. 8 at squashiness 1: bones follow the drawing and the coherence of depth
};

// Eq. 8's weight for a squashiness in [0, 1]: log-linear from length_rigid (0) to length_free (1),
//   w8 = length_rigid · (length_free / length_rigid)^squashiness,
// so every tenth of the slider scales the weight by the same factor (10^0.6 with the defaults) and the default
// 0.3 lies near the balance with fidelity (w8 ≈ 158 against 200).
double LengthWeight(const OptimizerWeights& weights, double squashiness);

enum class LinearSolverChoice {
  kAuto,    // dense for up to OptimizerOptions::dense_max_keyframes keyframes, sparse beyond
  kDense,   // Ceres DENSE_NORMAL_CHOLESKY
  kSparse,  // Ceres SPARSE_NORMAL_CHOLESKY
};

struct OptimizerOptions {
  OptimizerWeights weights;
  double squashiness = 0.3;  // [0, 1]: 0 rigid bones, 1 follow the drawn lengths
  // Eq. 6's ε as a fraction of the figure's height (the median over keyframes of the drawn bounding-box height):
  // a joint drawn closer than this to its place in the next keyframe stays put in depth (planted feet).
  double coincidence_epsilon = 0.02;
  // Eq. 6's ε for two joints within one keyframe, the paper's "drawn as exactly coincident": closer than this
  // they touch (weights.touch). Half the other ε: on the real-motion test, 2% paired joints merely drawn near each
  // other (a hand passing the hip) and raised the 3D error on more clips (docs/optimization.md).
  double touch_epsilon = 0.01;
  // Eq. 7's margin τ as a fraction of the figure's height: a bone's depth offset is held at least
  // min(τ, half its chosen offset) on its chosen side. 0 is the paper's hinge at zero.
  double direction_margin = 0.005;
  int max_iterations = 200;  // Levenberg–Marquardt iterations per solve
  // A solve has converged when an iteration lowers the cost by less than this fraction of it (Ceres'
  // function_tolerance). Measured (docs/optimization.md): 1e-4 ends within 0.3% of the figure's height of a 1e-10
  // solve in a third of its iterations; the rest creeps along flat valleys.
  double function_tolerance = 1e-4;
  LinearSolverChoice linear_solver = LinearSolverChoice::kAuto;
  // kAuto: dense up to this many keyframes. Measured (docs/optimization.md), sparse wins from one keyframe up, so
  // kAuto is sparse unless this is raised.
  int dense_max_keyframes = 0;
  // Central finite differences instead of automatic differentiation: slower, the same answer; for comparison
  // (the paper used finite differences).
  bool numeric_derivatives = false;
  // Let Ceres' own log lines (glog warnings, such as one per non-finite residual evaluation: hundreds in a bad
  // solve) through to stderr, for `reconstruct --verbose`. Off, only a fatal error would print.
  bool library_logs = false;
  // Returns false and sets *error when the options make no sense.
  bool Validate(std::string* error) const;
};

using TermCosts = std::array<double, kTermCount>;  // w_i·E_i per term, template units²

// Sizes of the built problem, for reports.
struct ProblemSize {
  int keyframes = 0, joints = 0, parameters = 0, residual_blocks = 0;
  int coincident_in_frame = 0;  // eq. 6 pairs of joints within one keyframe
  int coincident_across = 0;    // eq. 6 joints that stay put between neighbouring keyframes
  double figure_height = 0;     // pixels
  std::string linear_solver;    // "DENSE_NORMAL_CHOLESKY" or "SPARSE_NORMAL_CHOLESKY"
};

struct OptimizationResult {
  // Per keyframe, J joints (template units): the optimized poses when `converged`, else the unoptimized ones.
  std::vector<std::vector<Eigen::Vector3d>> joints;
  bool converged = false;
  std::string message;      // why the solve failed or did not converge; empty when it converged
  std::string summary;      // Ceres' one-line report
  TermCosts cost_before{};  // at the start of this solve
  TermCosts cost_after{};   // at its end (equal to cost_before when it did not converge)
  int iterations = 0;
  double seconds = 0;           // wall time of the solve
  double jacobian_seconds = 0;  // of which evaluating Jacobians (where automatic and numeric derivatives differ)
  double squashiness = 0;       // the squashiness solved for
  ProblemSize size;             // of the problem solved
  // Σ over the terms of `costs`: the objective Σ w_i·E_i of eq. 9, template units².
  double Total(const TermCosts& costs) const;
};

class KeyframeOptimizer {
 public:
  // Builds the problem from chosen keyframes (their drawn joints, scales, chosen signs and poses; see
  // solve/sequence.h). Fails on invalid options, no keyframes, or keyframes of a different template.
  static Result<KeyframeOptimizer> Create(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                                          const OptimizerOptions& options);
  KeyframeOptimizer(KeyframeOptimizer&&) noexcept;
  KeyframeOptimizer& operator=(KeyframeOptimizer&&) noexcept;
  ~KeyframeOptimizer();

  // Solves with the squashiness of the options.
  OptimizationResult Solve();
  // Solves with a new squashiness in [0, 1] (clamped), starting from the last converged solution (the chosen
  // poses at first): only eq. 8's weight changes, nothing is rebuilt. A solve that fails or does not converge
  // returns the unoptimized poses and leaves the start of the next solve at the last converged solution.
  OptimizationResult Solve(double squashiness);
  // Forgets the last solution: the next solve starts from the chosen poses again.
  void Reset();

  const ProblemSize& size() const;

  // The objective Σ w_i·E_i (eq. 9, template units²) at `joints` — per keyframe J joints in the scene, the paper's
  // unknowns p = (X, Y, Z) — with eq. 8's weight for `squashiness`: what a solve minimises, as a plain function of p
  // (for baselines that differentiate it themselves). Leaves the start of the next solve as it was.
  double Objective(const std::vector<std::vector<Eigen::Vector3d>>& joints, double squashiness);

 private:
  struct Impl;
  explicit KeyframeOptimizer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One solve: Create, then Solve.
Result<OptimizationResult> OptimizeKeyframes(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                                             const OptimizerOptions& options);

}  // namespace keysketch
