// Keyframe optimization (eqs. 4–9): a smooth motion of `human`, 10 and 1000 keyframes drawn with careful-hand noise
// (σ = 1% of the figure's height) and reconstructed with their true bone directions, optimized from the chosen poses
// with the default options — problem building and solving, on one core. Each size runs with automatic
// differentiation and with per-residual-block central numeric differentiation (Ceres' NumericDiffCostFunction on
// the same blocks, the same solver). That is not the paper's setup, which took finite differences of the whole
// objective (docs/optimization.md). The summary after the table prints both and their ratio (CPU time), for the
// whole solve and for its Jacobian evaluations alone. BM_SliderTick is one warm re-solve after a 0.02 change of
// squashiness.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <cstdio>
#include <map>
#include <random>

#include "keyframes_fixture.h"
#include "keysketch/solve/keyframe_optimizer.h"
#include "synthetic.h"

namespace keysketch {
namespace {

struct Sequence {
  Skeleton human;
  std::vector<Keyframe> keyframes;
};

const Sequence& Keyframes(int count) {
  static std::map<int, Sequence> cache;
  auto it = cache.find(count);
  if (it != cache.end()) return it->second;
  Sequence s{testing::LoadBundled("human"), {}};
  std::mt19937 random(7);
  testing::DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys =
      testing::ReconstructWithTrueSigns(s.human, testing::SmoothMotion(s.human, count, 7), draw, &random);
  if (!keys) {
    std::fprintf(stderr, "%s\n", keys.error().c_str());
    std::abort();
  }
  s.keyframes = std::move(*keys);
  return cache.emplace(count, std::move(s)).first->second;
}

void BM_Optimize(benchmark::State& state) {
  const Sequence& s = Keyframes(static_cast<int>(state.range(0)));
  OptimizerOptions options;
  options.numeric_derivatives = state.range(1) != 0;
  int iterations = 0, failures = 0;
  double jacobian_seconds = 0;
  for (auto _ : state) {
    Result<OptimizationResult> r = OptimizeKeyframes(s.human, s.keyframes, options);
    iterations = r->iterations;
    jacobian_seconds += r->jacobian_seconds;
    failures += !r->converged;
    benchmark::DoNotOptimize(r);
  }
  state.counters["keyframes"] = static_cast<double>(state.range(0));
  state.counters["lm_iterations"] = iterations;
  state.counters["not_converged"] = failures;
  state.counters["jacobian_ms"] = 1e3 * jacobian_seconds / static_cast<double>(state.iterations());
  state.SetLabel(options.numeric_derivatives ? "per-block numeric" : "autodiff");
}
BENCHMARK(BM_Optimize)
    ->ArgNames({"keyframes", "numeric"})
    ->Args({1, 0})
    ->Args({3, 0})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);

// The slider: the problem built once, each iteration one warm re-solve at the next tick's squashiness.
void BM_SliderTick(benchmark::State& state) {
  const Sequence& s = Keyframes(static_cast<int>(state.range(0)));
  Result<KeyframeOptimizer> slider = KeyframeOptimizer::Create(s.human, s.keyframes, {});
  slider->Solve(0.3);
  double squash = 0.3, step = 0.02;
  int iterations = 0, ticks = 0;
  for (auto _ : state) {
    if (squash + step > 0.7 || squash + step < 0.1) step = -step;
    squash += step;
    OptimizationResult r = slider->Solve(squash);
    iterations += r.iterations;
    ++ticks;
    benchmark::DoNotOptimize(r);
  }
  state.counters["keyframes"] = static_cast<double>(state.range(0));
  state.counters["lm_iterations"] = ticks ? static_cast<double>(iterations) / ticks : 0;
}
BENCHMARK(BM_SliderTick)->Arg(10)->Arg(1000)->Unit(benchmark::kMillisecond);

// The paper's own setup as a baseline: eq. 9 over p = (X, Y, Z) of every joint, minimised by a quasi-Newton line
// search (Ceres' GradientProblemSolver with BFGS; the paper used CFSQP) whose gradient is a central finite
// difference of the whole objective — 2 evaluations of every term per unknown per gradient, as a solver that knows
// nothing of the objective's structure must do. No bounds: eq. 7 is its soft term alone, as in the paper. It stops
// when its cost comes within 0.1% of the autodiff solve's (or after `kMaxBfgsIterations`).
class WholeObjectiveDifferences : public ceres::FirstOrderFunction {
 public:
  WholeObjectiveDifferences(KeyframeOptimizer* optimizer, int keyframes, int joints)
      : optimizer_(optimizer),
        keyframes_(keyframes),
        joints_(joints),
        poses_(keyframes, std::vector<Eigen::Vector3d>(joints)) {}
  int NumParameters() const override { return 3 * keyframes_ * joints_; }
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    *cost = At(p);
    if (!gradient) return true;
    std::vector<double> x(p, p + NumParameters());
    for (int i = 0; i < NumParameters(); ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i])), xi = x[i];
      x[i] = xi + h;
      const double up = At(x.data());
      x[i] = xi - h;
      const double down = At(x.data());
      x[i] = xi;
      gradient[i] = (up - down) / (2 * h);
    }
    evaluations_ += 2 * NumParameters();
    return true;
  }
  double At(const double* p) const {
    for (int f = 0; f < keyframes_; ++f) {
      for (int j = 0; j < joints_; ++j) poses_[f][j] = Eigen::Vector3d(p + 3 * (f * joints_ + j));
    }
    ++evaluations_;
    return optimizer_->Objective(poses_, OptimizerOptions{}.squashiness);
  }
  mutable long evaluations_ = 0;

 private:
  KeyframeOptimizer* optimizer_;
  int keyframes_, joints_;
  mutable std::vector<std::vector<Eigen::Vector3d>> poses_;
};

class StopAtCost : public ceres::IterationCallback {
 public:
  explicit StopAtCost(double target) : target_(target) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    return summary.cost <= target_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double target_;
};

constexpr int kMaxBfgsIterations = 20000;

void BM_WholeObjectiveFiniteDifferences(benchmark::State& state) {
  const Sequence& s = Keyframes(static_cast<int>(state.range(0)));
  Result<KeyframeOptimizer> optimizer = KeyframeOptimizer::Create(s.human, s.keyframes, {});
  const OptimizationResult autodiff = optimizer->Solve();
  const double target = 1.001 * autodiff.Total(autodiff.cost_after);
  const int J = s.human.joint_count(), F = static_cast<int>(s.keyframes.size());
  std::vector<double> start;
  for (const Keyframe& key : s.keyframes) {
    for (const Eigen::Vector3d& p : key.JointPositions(s.human)) start.insert(start.end(), {p.x(), p.y(), p.z()});
  }
  int iterations = 0;
  double reached = 0, evaluations = 0;
  for (auto _ : state) {
    auto* function = new WholeObjectiveDifferences(&*optimizer, F, J);
    ceres::GradientProblem problem(function);
    ceres::GradientProblemSolver::Options options;
    options.line_search_direction_type = ceres::BFGS;
    options.max_num_iterations = kMaxBfgsIterations;
    options.function_tolerance = 1e-12;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-14;
    StopAtCost stop(target);
    options.callbacks.push_back(&stop);
    std::vector<double> p = start;
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(options, problem, p.data(), &summary);
    iterations = static_cast<int>(summary.iterations.size()) - 1;
    reached = summary.final_cost / autodiff.Total(autodiff.cost_after);
    evaluations = static_cast<double>(function->evaluations_);
    if (reached > 1.001) state.SetLabel("whole-objective finite differences + BFGS, stopped short: " + summary.message);
  }
  state.counters["keyframes"] = static_cast<double>(state.range(0));
  state.counters["bfgs_iterations"] = iterations;
  state.counters["cost_vs_autodiff"] = reached;
  state.counters["objective_evals"] = evaluations;
  if (reached <= 1.001) state.SetLabel("whole-objective finite differences + BFGS (the paper's setup)");
}
BENCHMARK(BM_WholeObjectiveFiniteDifferences)
    ->ArgName("keyframes")
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Collects wall time per run, to print autodiff against numeric differentiation after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration && run.iterations > 0) {
        seconds_[run.benchmark_name()] = run.cpu_accumulated_time / static_cast<double>(run.iterations);
        auto c = run.counters.find("cost_vs_autodiff");
        if (c != run.counters.end()) reached_[run.benchmark_name()] = c->second.value;
        auto j = run.counters.find("jacobian_ms");
        if (j != run.counters.end()) jacobian_ms_[run.benchmark_name()] = j->second.value;
      }
    }
  }
  void PrintRatios() const {
    for (int count : {10, 1000}) {
      const std::string base = "BM_Optimize/keyframes:" + std::to_string(count);
      auto a = seconds_.find(base + "/numeric:0"), n = seconds_.find(base + "/numeric:1");
      if (a == seconds_.end() || n == seconds_.end()) continue;
      const double ja = jacobian_ms_.at(a->first), jn = jacobian_ms_.at(n->first);
      const auto whole =
          seconds_.find("BM_WholeObjectiveFiniteDifferences/keyframes:" + std::to_string(count) + "/iterations:1");
      if (whole != seconds_.end()) {
        std::printf(
            "%4d keyframes: autodiff %.2f ms, whole-objective finite differences + BFGS (the paper's setup) "
            "%.0f ms to a cost %.4f× autodiff's: autodiff is %.0f× faster\n",
            count, 1e3 * a->second, 1e3 * whole->second, reached_.at(whole->first), whole->second / a->second);
      }
      std::printf(
          "%4d keyframes: autodiff %.2f ms, per-block numeric (Ceres NumericDiffCostFunction, central) "
          "%.2f ms: autodiff is %.2f× faster; of which Jacobians %.2f ms and %.2f ms: %.2f×\n",
          count, 1e3 * a->second, 1e3 * n->second, n->second / a->second, ja, jn, jn / ja);
    }
  }

 private:
  std::map<std::string, double> seconds_, jacobian_ms_, reached_;
};

}  // namespace
}  // namespace keysketch

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  keysketch::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintRatios();
  benchmark::Shutdown();
  return 0;
}
