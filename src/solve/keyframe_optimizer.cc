#include "keysketch/solve/keyframe_optimizer.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "keyframe_problem.h"

namespace keysketch {

const char* TermName(Term term) {
  switch (term) {
    case Term::kFidelity: return "fidelity (eq. 4)";
    case Term::kCoherence: return "depth coherence (eq. 5)";
    case Term::kCoincidence: return "coincidence (eq. 6)";
    case Term::kDirection: return "bone direction (eq. 7)";
    case Term::kLength: return "bone length (eq. 8)";
  }
  return "?";
}

double LengthWeight(const OptimizerWeights& weights, double squashiness) {
  const double t = std::clamp(squashiness, 0.0, 1.0);
  return weights.length_rigid * std::pow(weights.length_free / weights.length_rigid, t);
}

bool OptimizerOptions::Validate(std::string* error) const {
  auto fail = [&](const std::string& why) {
    *error = why;
    return false;
  };
  const OptimizerWeights& w = weights;
  for (double v : {w.fidelity, w.coherence, w.touch, w.coincidence, w.direction}) {
    if (!(std::isfinite(v) && v >= 0)) return fail("optimizer weights must be finite and ≥ 0");
  }
  if (!(std::isfinite(w.length_rigid) && std::isfinite(w.length_free) && w.length_free > 0 &&
        w.length_rigid >= w.length_free)) {
    return fail("bone-length weights need 0 < length_free ≤ length_rigid, both finite");
  }
  if (!(w.fidelity > 0)) return fail("the fidelity weight must be positive: without it nothing holds the drawing");
  if (!(squashiness >= 0 && squashiness <= 1)) return fail("squashiness must lie in [0, 1]");
  if (!(coincidence_epsilon >= 0 && coincidence_epsilon < 1)) {
    return fail("the coincidence ε must lie in [0, 1) (a fraction of the figure's height)");
  }
  if (!(touch_epsilon >= 0 && touch_epsilon < 1)) {
    return fail("the touch ε must lie in [0, 1) (a fraction of the figure's height)");
  }
  if (!(direction_margin >= 0 && direction_margin < 1)) {
    return fail("the direction margin must lie in [0, 1) (a fraction of the figure's height)");
  }
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(function_tolerance > 0 && function_tolerance < 1)) return fail("function_tolerance must lie in (0, 1)");
  if (dense_max_keyframes < 0) return fail("dense_max_keyframes must be ≥ 0");
  return true;
}

double OptimizationResult::Total(const TermCosts& costs) const {
  double total = 0;
  for (double c : costs) total += c;
  return total;
}

namespace {

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

double BoxHeight(const std::vector<Eigen::Vector2d>& points) {
  double lo = points[0].y(), hi = points[0].y();
  for (const auto& p : points) {
    lo = std::min(lo, p.y());
    hi = std::max(hi, p.y());
  }
  return hi - lo;
}

}  // namespace

KeyframeOptimizer::KeyframeOptimizer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KeyframeOptimizer::KeyframeOptimizer(KeyframeOptimizer&&) noexcept = default;
KeyframeOptimizer& KeyframeOptimizer::operator=(KeyframeOptimizer&&) noexcept = default;
KeyframeOptimizer::~KeyframeOptimizer() = default;

const ProblemSize& KeyframeOptimizer::size() const { return impl_->size; }

void KeyframeOptimizer::Reset() {
  Impl& m = *impl_;
  m.start = m.InitialParameters();
  // Copied into place: the problem holds pointers into `parameters`, which must never reallocate.
  if (m.parameters.empty()) m.parameters.resize(m.start.size());
  std::copy(m.start.begin(), m.start.end(), m.parameters.begin());
}

namespace {

Status CheckKeyframes(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes) {
  if (keyframes.empty()) return Error{"optimize: no keyframes"};
  const int J = skeleton.joint_count(), n = skeleton.bone_count();
  for (size_t f = 0; f < keyframes.size(); ++f) {
    const Keyframe& key = keyframes[f];
    const Reconstruction& r = key.reconstruction;
    if (static_cast<int>(key.joints_px.size()) != J || static_cast<int>(r.depth_offset.size()) != n ||
        static_cast<int>(r.template_length.size()) != n || static_cast<int>(key.search.best.signs.size()) != n ||
        static_cast<int>(r.joint_xy.size()) != J || !(r.scale > 0)) {
      return Error{"optimize: keyframe " + std::to_string(f + 1) + " is not a reconstructed keyframe of template `" +
                   skeleton.name + "`"};
    }
  }
  return {};
}

}  // namespace

Result<KeyframeOptimizer> KeyframeOptimizer::Create(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                                                    const OptimizerOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Error{"optimizer options: " + why};
  if (Status usable = CheckKeyframes(skeleton, keyframes); !usable) return Error{usable.error()};
  const int F = static_cast<int>(keyframes.size());
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.options = options;
  m.keyframes = F;
  m.joints = skeleton.joint_count();
  m.bones = skeleton.bone_count();
  m.root = skeleton.root_joint;
  m.parent_of.assign(m.joints, -1);
  for (const Bone& bone : skeleton.bones) {
    m.bone_joints.emplace_back(bone.parent_joint, bone.child_joint);
    m.parent_of[bone.child_joint] = bone.parent_joint;
  }
  for (const Keyframe& key : keyframes) m.initial.push_back(key.JointPositions(skeleton));
  KeyframeOptimizer optimizer(std::move(impl));
  optimizer.Reset();

  ceres::Problem::Options problem_options;
  m.problem = std::make_unique<ceres::Problem>(problem_options);
  std::vector<double> heights;
  for (const Keyframe& key : keyframes) heights.push_back(BoxHeight(key.joints_px));
  const double height_px = Median(heights);
  m.AddUnknowns();
  m.AddRootFidelity(keyframes);
  m.AddCoherence();
  m.AddCoincidence(keyframes, options.touch_epsilon * height_px, options.coincidence_epsilon * height_px);
  m.AddBones(skeleton, keyframes, height_px);

  m.size.keyframes = F;
  m.size.joints = m.joints;
  m.size.parameters = m.problem->NumParameters();
  m.size.residual_blocks = m.problem->NumResidualBlocks();
  m.size.figure_height = height_px;
  const bool dense = options.linear_solver == LinearSolverChoice::kDense ||
                     (options.linear_solver == LinearSolverChoice::kAuto && F <= options.dense_max_keyframes);
  m.size.linear_solver = dense ? "DENSE_NORMAL_CHOLESKY" : "SPARSE_NORMAL_CHOLESKY";
  return optimizer;
}

double KeyframeOptimizer::Objective(const std::vector<std::vector<Eigen::Vector3d>>& joints, double squashiness) {
  Impl& m = *impl_;
  m.length_scale = std::sqrt(LengthWeight(m.options.weights, std::clamp(squashiness, 0.0, 1.0)));
  // p → the unknowns: (X, Y), z = Z − Z_parent, c_f = Z_root. c_0 is held at 0 by the gauge, which every term
  // ignores (they read only depth differences), so the whole sequence is shifted to put the first root there.
  const double shift = joints[0][m.root].z();
  for (int f = 0; f < m.keyframes; ++f) {
    for (int j = 0; j < m.joints; ++j) {
      m.XY(f, j)[0] = joints[f][j].x();
      m.XY(f, j)[1] = joints[f][j].y();
      *m.Z(f, j) = j == m.root ? 0.0 : joints[f][j].z() - joints[f][m.parent_of[j]].z();
    }
    *m.Offset(f) = joints[f][m.root].z() - shift;
  }
  double total = 0, cost;
  for (const auto& block : m.blocks) {
    m.problem->EvaluateResidualBlock(block.first, false, &cost, nullptr, nullptr);
    total += cost;
  }
  return total;
}

OptimizationResult KeyframeOptimizer::Solve() { return Solve(impl_->options.squashiness); }

OptimizationResult KeyframeOptimizer::Solve(double squashiness) {
  Impl& m = *impl_;
  // Ceres logs through glog, which without InitGoogleLogging writes every warning to stderr ("WARNING: Logging
  // before InitGoogleLogging() is written to STDERR", then one line per non-finite cost evaluation). logging_type
  // below silences only the per-iteration report; the warnings go by glog's level, set before anything is
  // evaluated (a process with its own glog set-up keeps it; only the level is raised, or restored for --verbose).
  FLAGS_minloglevel = m.options.library_logs ? google::GLOG_INFO : google::GLOG_FATAL;
  OptimizationResult result;
  result.size = m.size;
  result.squashiness = std::clamp(squashiness, 0.0, 1.0);
  m.length_scale = std::sqrt(LengthWeight(m.options.weights, result.squashiness));
  std::copy(m.start.begin(), m.start.end(), m.parameters.begin());
  result.cost_before = m.Evaluate();

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type =
      m.size.linear_solver == "DENSE_NORMAL_CHOLESKY" ? ceres::DENSE_NORMAL_CHOLESKY : ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = m.options.max_iterations;
  solver.function_tolerance = m.options.function_tolerance;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  // The bounds (eq. 7) make Ceres follow each step with a projected Armijo line search; its default cubic
  // interpolation evaluates the Jacobian at every trial point (a quarter of a solve, profiled), quadratic
  // interpolation only the cost.
  solver.line_search_interpolation_type = ceres::QUADRATIC;
  ceres::Solver::Summary summary;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(solver, m.problem.get(), &summary);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.jacobian_seconds = summary.jacobian_evaluation_time_in_seconds;
  result.summary = summary.BriefReport();
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;  // iteration 0 is the start

  const bool finite = std::all_of(m.parameters.begin(), m.parameters.end(), [](double v) { return std::isfinite(v); });
  result.converged = summary.termination_type == ceres::CONVERGENCE && finite;
  if (result.converged) {
    m.start = m.parameters;
    result.cost_after = m.Evaluate();
    result.joints = m.Poses();
    return result;
  }
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    result.message = "the optimization did not converge in " + std::to_string(m.options.max_iterations) +
                     " iterations (" + summary.message + ")";
  } else if (!finite) {
    result.message = "the optimization produced non-finite joint positions";
  } else {
    result.message = "the optimization failed: " + summary.message;
  }
  std::copy(m.start.begin(), m.start.end(), m.parameters.begin());
  result.cost_after = result.cost_before;
  result.joints = m.initial;
  return result;
}

Result<OptimizationResult> OptimizeKeyframes(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                                             const OptimizerOptions& options) {
  Result<KeyframeOptimizer> optimizer = KeyframeOptimizer::Create(skeleton, keyframes, options);
  if (!optimizer) return Error{optimizer.error()};
  return optimizer->Solve();
}

}  // namespace keysketch
