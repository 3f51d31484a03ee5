// Keyframe optimization (eqs. 4–9): a smooth motion of `human`, 10 and 1000 keyframes drawn with careful-hand noise
// (σ = 1% of the figure's height) and reconstructed with their true bone directions, optimized from the chosen poses
// with the default options — problem building and solving, on one core. Each size runs with automatic
// differentiation and with central numeric differentiation (the paper used finite differences); the summary after
// the table prints both and their ratio (CPU time), for the whole solve and for its Jacobian evaluations alone. BM_SliderTick is one warm re-solve after a 0.02 change of squashiness.
#include <benchmark/benchmark.h>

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
  state.SetLabel(options.numeric_derivatives ? "numeric" : "autodiff");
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

// Collects wall time per run, to print autodiff against numeric differentiation after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration && run.iterations > 0) {
        seconds_[run.benchmark_name()] = run.cpu_accumulated_time / static_cast<double>(run.iterations);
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
      std::printf("%4d keyframes: autodiff %.2f ms, numeric %.2f ms: autodiff is %.2f× faster; of which Jacobians "
                  "%.2f ms and %.2f ms: %.2f×\n",
                  count, 1e3 * a->second, 1e3 * n->second, n->second / a->second, ja, jn, jn / ja);
    }
  }

 private:
  std::map<std::string, double> seconds_, jacobian_ms_;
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
