// Each cost functor of the keyframe optimization (src/solve/optimization_terms.h) against finite differences
// (ceres::GradientChecker) at random points — eq. 7 on both sides of its hinge and in its rounded corner — and
// each residual against the formula in its comment.
#include "optimization_terms.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <random>

namespace keysketch::optimization {
namespace {

constexpr double kPrecision = 1e-7;

// Probes `cost` at `blocks` and expects its Jacobians to match Ridders' finite differences (in the tangent space
// where a manifold is given).
::testing::AssertionResult MatchesFiniteDifferences(const ceres::CostFunction& cost,
                                                    const std::vector<std::vector<double>>& blocks,
                                                    const std::vector<const ceres::Manifold*>& manifolds = {}) {
  std::vector<const double*> parameters;
  for (const auto& b : blocks) parameters.push_back(b.data());
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-4;  // the default 1e-2 would straddle eq. 7's corner
  std::vector<const ceres::Manifold*> all = manifolds;
  all.resize(blocks.size(), nullptr);
  const ceres::GradientChecker checker(&cost, &all, numeric);
  ceres::GradientChecker::ProbeResults results;
  if (!checker.Probe(parameters.data(), kPrecision, &results)) {
    return ::testing::AssertionFailure() << results.error_log;
  }
  return ::testing::AssertionSuccess() << "max relative error " << results.maximum_relative_error;
}

std::vector<double> Random(std::mt19937* random, int size) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v;
  for (int i = 0; i < size; ++i) v.push_back(u(*random));
  return v;
}

TEST(OptimizationTermsTest, FidelityTermMatchesFiniteDifferencesAndItsFormula) {
  std::mt19937 random(4);
  for (int trial = 0; trial < 20; ++trial) {
    const double u = 480 + trial, v = 310 - trial, s = 250;
    const FidelityTerm term(u, v, s, ResidualScale(200));
    const ceres::AutoDiffCostFunction<FidelityTerm, 2, 2> cost(new FidelityTerm(term));
    const std::vector<double> xy = Random(&random, 2);
    EXPECT_TRUE(MatchesFiniteDifferences(cost, {xy}));
    double r[2];
    term(xy.data(), r);
    // ½‖r‖² = w·‖q − s·(X, −Y)‖² / s².
    const double du = u - s * xy[0], dv = v + s * xy[1];
    EXPECT_NEAR(0.5 * (r[0] * r[0] + r[1] * r[1]), 200 * (du * du + dv * dv) / (s * s), 1e-9);
  }
}

// A depth difference over a path of `signs.size()` one-parameter blocks, as the optimizer builds them.
template <class Term>
void CheckDepthDifference(double weight, uint32_t seed) {
  std::mt19937 random(seed);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> signs;
    const int plus = 1 + trial % 5, minus = trial % 4;
    signs.insert(signs.end(), plus, 1.0);
    signs.insert(signs.end(), minus, -1.0);
    const Term term(signs, ResidualScale(weight));
    ceres::DynamicAutoDiffCostFunction<Term, 8> cost(new Term(term));
    std::vector<std::vector<double>> blocks;
    std::vector<const double*> pointers;
    double expected = 0;
    for (double sign : signs) {
      cost.AddParameterBlock(1);
      blocks.push_back(Random(&random, 1));
      expected += sign * blocks.back()[0];
    }
    for (const auto& b : blocks) pointers.push_back(b.data());
    cost.SetNumResiduals(1);
    EXPECT_TRUE(MatchesFiniteDifferences(cost, blocks));
    double r;
    term(pointers.data(), &r);
    EXPECT_NEAR(0.5 * r * r, weight * expected * expected, 1e-12);
  }
}

TEST(OptimizationTermsTest, DepthCoherenceTermMatchesFiniteDifferencesAndItsFormula) {
  CheckDepthDifference<DepthCoherenceTerm>(1, 5);
}

TEST(OptimizationTermsTest, CoincidenceTermMatchesFiniteDifferencesAndItsFormula) {
  CheckDepthDifference<CoincidenceTerm>(25, 6);
}

TEST(OptimizationTermsTest, StationaryTermMatchesFiniteDifferencesAndItsFormula) {
  CheckDepthDifference<StationaryTerm>(25, 7);
}

TEST(OptimizationTermsTest, DirectionTermMatchesFiniteDifferencesAroundItsHinge) {
  std::mt19937 random(8);
  std::uniform_real_distribution<double> depth(-0.5, 0.5);
  const double margin = 0.1, width = margin / 4;
  int active = 0, rounded = 0, inactive = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const bool toward = trial % 2 == 0;
    const DirectionTerm term(toward, margin, ResidualScale(200));
    const ceres::AutoDiffCostFunction<DirectionTerm, 1, 1> cost(new DirectionTerm(term));
    const std::vector<double> z = {depth(random)};
    const double x = margin - (toward ? 1 : -1) * z[0];
    if (std::abs(std::abs(x) - width) < 2e-3) continue;  // finite differences would straddle a seam
    (x >= width ? active : x > -width ? rounded : inactive)++;
    EXPECT_TRUE(MatchesFiniteDifferences(cost, {z}));
    double r;
    term(z.data(), &r);
    const double h = x >= width ? x : x > -width ? (x + width) * (x + width) / (4 * width) : 0;
    EXPECT_NEAR(0.5 * r * r, 200 * h * h, 1e-12);
  }
  EXPECT_GT(active, 10);
  EXPECT_GT(rounded, 3);
  EXPECT_GT(inactive, 10);
}

TEST(OptimizationTermsTest, LengthTermMatchesFiniteDifferencesAndItsFormula) {
  std::mt19937 random(9);
  for (int trial = 0; trial < 20; ++trial) {
    const double l = 0.43;
    const LengthTerm term(l);
    const ceres::AutoDiffCostFunction<LengthTerm, 3, 2, 2, 1> cost(new LengthTerm(term));
    const std::vector<double> parent = Random(&random, 2), child = Random(&random, 2), z = Random(&random, 1);
    EXPECT_TRUE(MatchesFiniteDifferences(cost, {parent, child, z}));
    double r[3];
    term(parent.data(), child.data(), z.data(), r);
    // ½‖r‖² is the paper's (l − ‖p_child − p_parent‖)², and r points along the bone.
    const double dx = child[0] - parent[0], dy = child[1] - parent[1], dz = z[0];
    const double d = std::hypot(dx, dy, dz);
    EXPECT_NEAR(0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), (l - d) * (l - d), 1e-12);
    EXPECT_NEAR(r[0] * dy - r[1] * dx, 0, 1e-12);
    EXPECT_NEAR(r[1] * dz - r[2] * dy, 0, 1e-12);
  }
  // A bone of zero extent, whose direction is undefined: still a finite residual.
  const LengthTerm term(0.43);
  const double zero[2] = {0, 0}, z0 = 0;
  double r[3];
  term(zero, zero, &z0, r);
  EXPECT_TRUE(std::isfinite(r[0]) && std::isfinite(r[1]) && std::isfinite(r[2]));
}

TEST(OptimizationTermsTest, BoneTermsMatchFiniteDifferencesAndAreTheThreeTermsTogether) {
  std::mt19937 random(10);
  for (int trial = 0; trial < 20; ++trial) {
    const double length_scale = std::sqrt(0.1 + trial), l = 0.33, margin = 0.01;
    const bool toward = trial % 2 == 0, has_direction = trial % 3 != 0;
    const FidelityTerm fidelity(480 + trial, 310 - trial, 250, ResidualScale(200));
    const DirectionTerm direction(toward, margin, ResidualScale(200));
    const BoneTerms terms{fidelity, direction, has_direction, LengthTerm(l), &length_scale};
    const ceres::AutoDiffCostFunction<BoneTerms, BoneTerms::kResiduals, 2, 2, 1> cost(new BoneTerms(terms));
    const std::vector<double> parent = Random(&random, 2), child = Random(&random, 2);
    std::vector<double> z = Random(&random, 1);
    const double x = margin - (toward ? 1 : -1) * z[0];
    if (std::abs(std::abs(x) - margin / 4) < 2e-3) z[0] += 0.01;  // off eq. 7's seams
    EXPECT_TRUE(MatchesFiniteDifferences(cost, {parent, child, z}));
    double r[BoneTerms::kResiduals], f[2], d = 0, len[3];
    terms(parent.data(), child.data(), z.data(), r);
    fidelity(child.data(), f);
    if (has_direction) direction(z.data(), &d);
    const LengthTerm length(l);
    length(parent.data(), child.data(), z.data(), len);
    EXPECT_EQ(r[0], f[0]);
    EXPECT_EQ(r[1], f[1]);
    EXPECT_EQ(r[2], d);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(r[3 + i], length_scale * len[i]);
  }
}

}  // namespace
}  // namespace keysketch::optimization
