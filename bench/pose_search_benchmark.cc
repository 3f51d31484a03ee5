// Pose search: the dynamic programme (best pose, valid count, every single-bone flip) on skeletons of 14
// (human), 32, 64 and 128 bones, against brute force over 2^n where that is feasible (n ≤ 16). Prints per-keyframe
// times; compare DP and brute-force rows of the same run.
#include <benchmark/benchmark.h>

#include <random>

#include "keysketch/io/prior_file.h"
#include "keysketch/label/labeling.h"
#include "keysketch/solve/brute_force.h"
#include "keysketch/solve/plausible_labeling.h"
#include "keysketch/solve/pose_search.h"
#include "synthetic.h"

namespace keysketch {
namespace {

struct Keyframe {
  Skeleton skeleton;
  Reconstruction reconstruction;
};

Keyframe MakeKeyframe(int bones) {
  Keyframe k{bones == 14 ? testing::LoadBundled("human") : testing::Build(testing::Centipede(bones)), {}};
  std::mt19937 random(42);
  const std::vector<double> lengths = testing::RestLengths(k.skeleton);
  const Figure f = testing::Draw(k.skeleton, testing::RandomPose(k.skeleton, lengths, &random, 0.8), 300);
  k.reconstruction = *Reconstruct(k.skeleton, f.joints_px, lengths, {ScaleMode::kRobust});
  return k;
}

// Everything a keyframe needs per drawing: the factor tables and the search.
void BM_DynamicProgramme(benchmark::State& state) {
  const Keyframe k = MakeKeyframe(static_cast<int>(state.range(0)));
  const BonePins pins(k.skeleton.bone_count(), Pin::kFree);
  for (auto _ : state) {
    const PoseModel model(k.skeleton, k.reconstruction, {});
    Result<PoseSearch> search = PoseSearch::Create(model);
    SearchResult r = search->Run(pins);
    benchmark::DoNotOptimize(r);
  }
  state.SetComplexityN(state.range(0));
  state.counters["bones"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_DynamicProgramme)->Arg(14)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond)->Complexity();

// As the CLI runs it for `human`: with the bundled learned prior and a previous keyframe's directions.
void BM_DynamicProgrammeHumanWithPrior(benchmark::State& state) {
  const Keyframe k = MakeKeyframe(14);
  const BonePins pins(k.skeleton.bone_count(), Pin::kFree);
  Result<DirectionPrior> prior = io::ReadPrior(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.prior.json", k.skeleton);
  if (!prior) {
    state.SkipWithError(prior.error().c_str());
    return;
  }
  std::vector<Eigen::Vector3d> previous;
  for (const Eigen::Vector3d& v : BoneVectors(k.reconstruction, k.skeleton, BoneSigns(14, true)))
    previous.push_back(v.normalized());
  for (auto _ : state) {
    const PoseModel model(k.skeleton, k.reconstruction, {}, previous, &*prior);
    Result<PoseSearch> search = PoseSearch::Create(model);
    SearchResult r = search->Run(pins);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_DynamicProgrammeHumanWithPrior)->Unit(benchmark::kMicrosecond);

// A whole keyframe as a shot poses it for `human`: every labeling of the drawing searched for the one whose best
// pose follows the keyframe before (ChoosePlausibleLabeling), then the chosen labeling ranked with every flip by
// the search it was chosen with.
void BM_KeyframeHumanWithLabelings(benchmark::State& state) {
  const Skeleton human = testing::LoadBundled("human");
  std::mt19937 random(42);
  const std::vector<double> lengths = testing::RestLengths(human);
  const Figure f = testing::Draw(human, testing::RandomPose(human, lengths, &random, 0.8), 300);
  Result<DirectionPrior> prior = io::ReadPrior(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.prior.json", human);
  Result<std::vector<Labeling>> labelings = EnumerateLabelings(human, f, "bench");
  if (!prior || !labelings) {
    state.SkipWithError("no prior or labelings");
    return;
  }
  const Reconstruction drawn = *Reconstruct(human, f.joints_px, lengths, {ScaleMode::kRobust});
  std::vector<Eigen::Vector3d> previous;
  for (const Eigen::Vector3d& v : BoneVectors(drawn, human, BoneSigns(14, true))) previous.push_back(v.normalized());
  const BonePins pins(human.bone_count(), Pin::kFree);
  for (auto _ : state) {
    // As ReconstructSequence does it: the chosen labeling's search, made against the pose before, ranks it.
    std::unique_ptr<LabelingSearch> chosen;
    ChoosePlausibleLabeling(human, f, *labelings, nullptr, lengths, {ScaleMode::kRobust}, {}, previous, &*prior,
                            &chosen);
    if (!chosen) {
      state.SkipWithError("no labeling chosen against the pose before");
      return;
    }
    SearchResult result = chosen->search->Run(pins);
    benchmark::DoNotOptimize(result);
  }
  state.counters["labelings"] = static_cast<double>(labelings->size());
}
BENCHMARK(BM_KeyframeHumanWithLabelings)->Unit(benchmark::kMicrosecond);

// The same outputs by scoring all 2^n poses.
void BM_BruteForce(benchmark::State& state) {
  const Keyframe k = MakeKeyframe(static_cast<int>(state.range(0)));
  const BonePins pins(k.skeleton.bone_count(), Pin::kFree);
  for (auto _ : state) {
    const PoseModel model(k.skeleton, k.reconstruction, {});
    SearchResult r = BruteForceSearch(model, pins);
    benchmark::DoNotOptimize(r);
  }
  state.counters["bones"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_BruteForce)->Arg(14)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace keysketch

BENCHMARK_MAIN();
