#include "keysketch/solve/keyframe_optimizer.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "depth_cost.h"
#include "optimization_terms.h"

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

namespace opt = optimization;

struct KeyframeOptimizer::Impl {
  OptimizerOptions options;
  int keyframes = 0, joints = 0, bones = 0, root = 0;
  std::vector<std::pair<int, int>> bone_joints;       // (parent, child) per bone, parents first
  std::vector<int> parent_of;                         // per joint: its parent joint, −1 for the root
  std::vector<std::vector<Eigen::Vector3d>> initial;  // the chosen poses
  // The unknowns (optimization_terms.h), never resized once the problem is built (it points into them): per
  // keyframe 2 per joint (X, Y), then per keyframe 1 per joint (z, relative to the parent; the root's is unused),
  // then one placement c per keyframe.
  std::vector<double> parameters;
  std::vector<double> start;  // where the next solve starts: the last converged solution
  double length_scale = 1;    // sqrt(w8): eq. 8's weight, read by every BoneTerms, changed per solve
  std::unique_ptr<ceres::Problem> problem;
  // Every residual block with what it holds: one term, or (kBone) a BoneTerms' eqs. 4, 7 and 8.
  static constexpr int kBone = -1;
  std::vector<std::pair<ceres::ResidualBlockId, int>> blocks;
  ProblemSize size;

  size_t At(int f, int j) const { return static_cast<size_t>(f) * joints + j; }
  double* XY(int f, int j) { return &parameters[2 * At(f, j)]; }
  double* Z(int f, int j) { return &parameters[2 * At(keyframes, 0) + At(f, j)]; }
  double* Offset(int f) { return &parameters[3 * At(keyframes, 0) + f]; }

  // The 1-parameter blocks whose sum is joint j's scene depth in keyframe f: c_f and the z on its path.
  void DepthPath(int f, int j, double sign, std::vector<std::pair<double*, double>>* out) {
    out->emplace_back(Offset(f), sign);
    for (int i = j; i != root; i = parent_of[i]) out->emplace_back(Z(f, i), sign);
  }

  // The chosen poses as a start: relative depths as chosen, placements 0.
  std::vector<double> InitialParameters() const {
    std::vector<double> p(2 * At(keyframes, 0), 0.0), z(At(keyframes, 0), 0.0);
    for (int f = 0; f < keyframes; ++f) {
      for (int j = 0; j < joints; ++j) {
        p[2 * At(f, j)] = initial[f][j].x();
        p[2 * At(f, j) + 1] = initial[f][j].y();
        if (j != root) z[At(f, j)] = initial[f][j].z() - initial[f][parent_of[j]].z();
      }
    }
    p.insert(p.end(), z.begin(), z.end());
    p.insert(p.end(), keyframes, 0.0);
    return p;
  }

  // w_i·E_i per term at the current parameters: ½Σr² over each term's residuals.
  TermCosts Evaluate() {
    TermCosts costs{};
    double r[opt::BoneTerms::kResiduals];
    for (auto [id, term] : blocks) {
      double cost = 0;
      problem->EvaluateResidualBlock(id, false, &cost, r, nullptr);
      if (term != kBone) {
        costs[term] += cost;
        continue;
      }
      using B = opt::BoneTerms;
      costs[static_cast<int>(Term::kFidelity)] +=
          0.5 * (r[B::kFidelity] * r[B::kFidelity] + r[B::kFidelity + 1] * r[B::kFidelity + 1]);
      costs[static_cast<int>(Term::kDirection)] += 0.5 * r[B::kDirection] * r[B::kDirection];
      costs[static_cast<int>(Term::kLength)] +=
          0.5 * (r[B::kLength] * r[B::kLength] + r[B::kLength + 1] * r[B::kLength + 1] +
                 r[B::kLength + 2] * r[B::kLength + 2]);
    }
    return costs;
  }

  // The joints in the scene: (X, Y, c_f + Σ_path z).
  std::vector<std::vector<Eigen::Vector3d>> Poses() {
    std::vector<std::vector<Eigen::Vector3d>> poses(keyframes, std::vector<Eigen::Vector3d>(joints));
    for (int f = 0; f < keyframes; ++f) {
      poses[f][root] = {XY(f, root)[0], XY(f, root)[1], *Offset(f)};
      for (auto [parent, child] : bone_joints) {
        poses[f][child] = {XY(f, child)[0], XY(f, child)[1], poses[f][parent].z() + *Z(f, child)};
      }
    }
    return poses;
  }
};

namespace {

// A cost function for a fixed-size functor: automatic or central numeric derivatives.
template <class Functor, int kResiduals, int... kBlocks>
ceres::CostFunction* MakeCost(bool numeric, const Functor& functor) {
  if (numeric) {
    return new ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kResiduals, kBlocks...>(new Functor(functor));
  }
  return new ceres::AutoDiffCostFunction<Functor, kResiduals, kBlocks...>(new Functor(functor));
}

// A cost function for a depth difference over `path` (1-parameter blocks with signs, as DepthDifference).
template <class Functor>
ceres::CostFunction* MakeDepthCost(bool numeric, const std::vector<std::pair<double*, double>>& path, double k) {
  std::vector<double> signs;
  for (const auto& step : path) signs.push_back(step.second);
  return opt::MakeDepthCost<Functor>(numeric, signs, k);
}

// Z_a − Z_b as signed blocks, blocks on both paths cancelled.
std::vector<std::pair<double*, double>> Cancel(std::vector<std::pair<double*, double>> path) {
  std::vector<std::pair<double*, double>> out;
  for (const auto& step : path) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& s) { return s.first == step.first; });
    if (it == out.end()) {
      out.push_back(step);
    } else {
      it->second += step.second;
    }
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const auto& s) { return s.second == 0; }), out.end());
  return out;
}

std::vector<double*> Blocks(const std::vector<std::pair<double*, double>>& path) {
  std::vector<double*> blocks;
  for (const auto& step : path) blocks.push_back(step.first);
  return blocks;
}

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

Result<KeyframeOptimizer> KeyframeOptimizer::Create(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes,
                                                    const OptimizerOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Error{"optimizer options: " + why};
  if (keyframes.empty()) return Error{"optimize: no keyframes"};
  const int J = skeleton.joint_count(), n = skeleton.bone_count(), F = static_cast<int>(keyframes.size());
  for (int f = 0; f < F; ++f) {
    const Keyframe& key = keyframes[f];
    const Reconstruction& r = key.reconstruction;
    if (static_cast<int>(key.joints_px.size()) != J || static_cast<int>(r.depth_offset.size()) != n ||
        static_cast<int>(r.template_length.size()) != n || static_cast<int>(key.search.best.signs.size()) != n ||
        static_cast<int>(r.joint_xy.size()) != J || !(r.scale > 0)) {
      return Error{"optimize: keyframe " + std::to_string(f + 1) + " is not a reconstructed keyframe of template `" +
                   skeleton.name + "`"};
    }
  }

  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.options = options;
  m.keyframes = F;
  m.joints = J;
  m.bones = n;
  m.root = skeleton.root_joint;
  m.parent_of.assign(J, -1);
  for (const Bone& bone : skeleton.bones) {
    m.bone_joints.emplace_back(bone.parent_joint, bone.child_joint);
    m.parent_of[bone.child_joint] = bone.parent_joint;
  }
  for (const Keyframe& key : keyframes) m.initial.push_back(key.JointPositions(skeleton));
  KeyframeOptimizer optimizer(std::move(impl));
  optimizer.Reset();

  ceres::Problem::Options problem_options;
  m.problem = std::make_unique<ceres::Problem>(problem_options);
  ceres::Problem& problem = *m.problem;

  // The unknowns, and the depth gauge: every term reads only differences of depth, so the whole sequence could
  // slide along Z. The first keyframe's placement c_0 is held at 0, where the chosen pose put its root.
  for (int f = 0; f < F; ++f) {
    for (int j = 0; j < J; ++j) problem.AddParameterBlock(m.XY(f, j), 2);
    for (int j = 0; j < J; ++j) {
      if (j != m.root) problem.AddParameterBlock(m.Z(f, j), 1);
    }
    problem.AddParameterBlock(m.Offset(f), 1);
  }
  problem.SetParameterBlockConstant(m.Offset(0));

  const OptimizerWeights& w = options.weights;
  const bool numeric = options.numeric_derivatives;
  std::vector<double> heights;
  for (const Keyframe& key : keyframes) heights.push_back(BoxHeight(key.joints_px));
  const double height_px = Median(heights);
  const double epsilon_px = options.coincidence_epsilon * height_px, touch_px = options.touch_epsilon * height_px;
  std::vector<std::pair<double*, double>> path;

  // Eq. 4 for the root; every other joint's is in its bone's BoneTerms (below).
  const double k4 = opt::ResidualScale(w.fidelity);
  for (int f = 0; f < F; ++f) {
    const Keyframe& key = keyframes[f];
    const Eigen::Vector2d& q = key.joints_px[m.root];
    m.blocks.emplace_back(problem.AddResidualBlock(
                              MakeCost<opt::FidelityTerm, 2, 2>(numeric, {q.x(), q.y(), key.reconstruction.scale, k4}),
                              nullptr, m.XY(f, m.root)),
                          static_cast<int>(Term::kFidelity));
  }
  // Eq. 5.
  if (w.coherence > 0) {
    const double k5 = opt::ResidualScale(w.coherence);
    for (int f = 0; f + 1 < F; ++f) {
      for (int j = 0; j < J; ++j) {
        path.clear();
        m.DepthPath(f, j, +1, &path);
        m.DepthPath(f + 1, j, -1, &path);
        m.blocks.emplace_back(
            problem.AddResidualBlock(MakeDepthCost<opt::DepthCoherenceTerm>(numeric, path, k5), nullptr, Blocks(path)),
            static_cast<int>(Term::kCoherence));
      }
    }
  }
  // Eq. 6. Joints joined by a bone are left to eqs. 7–8: a bone pointing at the viewer is drawn short, not touching.
  {
    const double k6_touch = opt::ResidualScale(w.touch), k6 = opt::ResidualScale(w.coincidence);
    for (int f = 0; f < F; ++f) {
      const auto& q = keyframes[f].joints_px;
      for (int j = 0; j < J; ++j) {
        for (int k = j + 1; k < J && w.touch > 0 && touch_px > 0; ++k) {
          if (m.parent_of[j] == k || m.parent_of[k] == j || (q[j] - q[k]).norm() >= touch_px) continue;
          path.clear();
          m.DepthPath(f, j, +1, &path);
          m.DepthPath(f, k, -1, &path);
          path = Cancel(path);
          m.blocks.emplace_back(problem.AddResidualBlock(MakeDepthCost<opt::CoincidenceTerm>(numeric, path, k6_touch),
                                                         nullptr, Blocks(path)),
                                static_cast<int>(Term::kCoincidence));
          ++m.size.coincident_in_frame;
        }
        if (w.coincidence > 0 && epsilon_px > 0 && f + 1 < F &&
            (q[j] - keyframes[f + 1].joints_px[j]).norm() < epsilon_px) {
          path.clear();
          m.DepthPath(f, j, +1, &path);
          m.DepthPath(f + 1, j, -1, &path);
          m.blocks.emplace_back(
              problem.AddResidualBlock(MakeDepthCost<opt::StationaryTerm>(numeric, path, k6), nullptr, Blocks(path)),
              static_cast<int>(Term::kCoincidence));
          ++m.size.coincident_across;
        }
      }
    }
  }
  // Eqs. 4 (the child joint), 7 and 8 of every bone, one block each (BoneTerms).
  // Eq. 7: bones drawn in the image plane (depth offset 0, e.g. stretched ones) have no direction to keep.
  // Eq. 8: the template length l_b, also for a bone drawn stretched (see docs/optimization.md).
  const double k7 = opt::ResidualScale(w.direction);
  for (int f = 0; f < F; ++f) {
    const Keyframe& key = keyframes[f];
    const double margin = options.direction_margin * height_px / key.reconstruction.scale;
    for (int b = 0; b < n; ++b) {
      const Bone& bone = skeleton.bones[b];
      const Eigen::Vector2d& q = key.joints_px[bone.child_joint];
      const double offset = key.reconstruction.depth_offset[b];
      const bool toward = key.search.best.signs[b], has_direction = w.direction > 0 && offset > 0;
      const opt::BoneTerms terms{{q.x(), q.y(), key.reconstruction.scale, k4},
                                 opt::DirectionTerm(toward, std::min(margin, offset / 2), k7),
                                 has_direction,
                                 opt::LengthTerm(key.reconstruction.template_length[b]),
                                 &m.length_scale};
      double* z = m.Z(f, bone.child_joint);
      m.blocks.emplace_back(
          problem.AddResidualBlock(MakeCost<opt::BoneTerms, opt::BoneTerms::kResiduals, 2, 2, 1>(numeric, terms),
                                   nullptr, m.XY(f, bone.parent_joint), m.XY(f, bone.child_joint), z),
          Impl::kBone);
      if (!has_direction) continue;
      // And a hard stop at the image plane, which the relative depths make a bound on one variable: whatever the
      // other terms pull, no bone turns against its chosen direction.
      if (toward) {
        problem.SetParameterLowerBound(z, 0, 0.0);
      } else {
        problem.SetParameterUpperBound(z, 0, 0.0);
      }
    }
  }

  m.size.keyframes = F;
  m.size.joints = J;
  m.size.parameters = problem.NumParameters();
  m.size.residual_blocks = problem.NumResidualBlocks();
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
