#include "keysketch/core/direction_prior.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "keysketch/core/direction_prior_fitter.h"
#include "keysketch/io/prior_file.h"
#include "synthetic.h"

namespace keysketch {
namespace {

double Integral(const SphericalDensity& d) {
  double total = 0;
  for (int p = 0; p < d.polar_bins; ++p) {
    const double area =
        (std::cos(p * M_PI / d.polar_bins) - std::cos((p + 1) * M_PI / d.polar_bins)) * (2 * M_PI / d.azimuth_bins);
    for (int a = 0; a < d.azimuth_bins; ++a) total += std::exp(d.log_density[p * d.azimuth_bins + a]) * area;
  }
  return total;
}

TEST(DirectionPriorTest, HumanLayoutReadsEachBoneInAFrameTheSearchCanUse) {
  const Skeleton human = testing::LoadBundled("human");
  const DirectionPrior layout = PriorLayout(human);
  ASSERT_EQ(layout.terms.size(), static_cast<size_t>(human.bone_count()));
  auto kind = [&](const char* bone) { return layout.terms[human.FindBone(bone)].kind; };
  EXPECT_EQ(kind("spine"), PriorFrame::kWorldUp);
  EXPECT_EQ(kind("l_upper_arm"), PriorFrame::kBody);
  EXPECT_EQ(kind("l_thigh"), PriorFrame::kBody);
  EXPECT_EQ(kind("l_forearm"), PriorFrame::kParent);
  EXPECT_EQ(kind("r_shin"), PriorFrame::kParent);
  // Left and right share: spine, neck, clavicle, upper arm, forearm, pelvis, thigh, shin.
  EXPECT_EQ(layout.densities.size(), 8u);
  EXPECT_EQ(layout.terms[human.FindBone("l_forearm")].density, layout.terms[human.FindBone("r_forearm")].density);
  EXPECT_TRUE(layout.terms[human.FindBone("r_forearm")].mirrored);
}

// The peak is read eight cells at a time: any length, and the peak anywhere, including the last cells.
TEST(DirectionPriorTest, APeakIsTheLargestLogDensity) {
  std::mt19937 random(3);
  std::uniform_real_distribution<float> value(-30, 5);
  for (const size_t cells : {1, 7, 8, 9, 2592, 2595}) {
    SphericalDensity d;
    d.log_density.resize(cells);
    for (float& v : d.log_density) v = value(random);
    EXPECT_EQ(d.MaxLogDensity(), *std::max_element(d.log_density.begin(), d.log_density.end())) << cells;
    d.log_density.back() = 6;
    EXPECT_EQ(d.MaxLogDensity(), 6) << cells;
    d.log_density.assign(cells, -4.5F);
    EXPECT_EQ(d.MaxLogDensity(), -4.5) << cells;
  }
  EXPECT_EQ(SphericalDensity{}.MaxLogDensity(), 0);
}

// Cell reads the bins from rough angles, away from a bin's edge: it must give the exact cell everywhere, also on
// and just beside every edge, at the poles and on signed zeros, and on grids other than the default.
TEST(DirectionPriorTest, TheCellIsTheExactCellAlsoBesideTheBinsEdges) {
  std::mt19937 random(17);
  std::normal_distribution<double> normal;
  for (const auto& [polar_bins, azimuth_bins] : {std::pair{36, 72}, std::pair{7, 13}}) {
    SphericalDensity d;
    d.polar_bins = polar_bins;
    d.azimuth_bins = azimuth_bins;
    int checked = 0;
    auto check = [&](const Eigen::Vector3d& v) {
      ASSERT_EQ(d.Cell(v), d.ExactCell(v)) << v.transpose();
      ++checked;
    };
    for (int i = 0; i < 1'000'000; ++i) check(Eigen::Vector3d(normal(random), normal(random), normal(random)));
    const double offsets[] = {0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 3e-6, -3e-6, 1e-5, -1e-5, 1e-4, -1e-4};
    for (int p = 0; p <= polar_bins; ++p) {
      for (int a = 0; a <= azimuth_bins; ++a) {
        for (const double dp : offsets) {
          for (const double da : {0.0, 1e-13, -2e-6, 7e-6, 2e-5, -0.01}) {
            const double polar = p * M_PI / polar_bins + dp, azimuth = a * 2 * M_PI / azimuth_bins + da;
            check({std::sin(polar) * std::sin(azimuth), std::cos(polar), std::sin(polar) * std::cos(azimuth)});
          }
        }
      }
    }
    for (const double x : {0.0, -0.0, 1e-300, -1e-300}) {
      for (const double z : {0.0, -0.0, 1e-300, -1.0}) {
        for (const double y : {1.0, -1.0, 0.0, -0.0}) check({x, y, z});
      }
    }
    EXPECT_GT(checked, 1'000'000);
  }
}

TEST(DirectionPriorTest, FittedDensitiesIntegrateToOneAndPeakWhereTheDataIs) {
  const Skeleton human = testing::LoadBundled("human");
  DirectionPriorFitter fitter(human);
  std::mt19937 random(4);
  for (int i = 0; i < 300; ++i) fitter.AddPose(testing::RandomStandingHuman(human, &random, 0.3), 0);
  const DirectionPrior prior = fitter.Fit();
  for (const SphericalDensity& d : prior.densities) EXPECT_NEAR(Integral(d), 1.0, 0.03);
  // Standing: the upper arm hangs down in the chest frame (−y); pointing up is rare.
  const SphericalDensity& arm = prior.densities[prior.terms[human.FindBone("l_upper_arm")].density];
  EXPECT_GT(arm.LogDensity({0, -1, 0}), std::log(1 / (4 * M_PI)) + 1);
  EXPECT_LT(arm.LogDensity({0, 1, 0}), std::log(1 / (4 * M_PI)));
  // The floor keeps every direction possible.
  EXPECT_GT(arm.LogDensity({0, 1, 0}), std::log(0.01 / (4 * M_PI)));
}

TEST(DirectionPriorTest, LeavingAGroupOutForgetsIt) {
  const Skeleton human = testing::LoadBundled("human");
  DirectionPriorFitter fitter(human);
  std::mt19937 random(5);
  for (int i = 0; i < 100; ++i) fitter.AddPose(testing::RandomStandingHuman(human, &random, 0.2), 0);
  // Group 1: arms straight up.
  for (int i = 0; i < 100; ++i) {
    auto pose = testing::RandomStandingHuman(human, &random, 0.2);
    for (const char* side : {"l_", "r_"}) {
      const std::string s = side;
      const int shoulder = human.FindJoint(s + "shoulder"), elbow = human.FindJoint(s + "elbow"),
                wrist = human.FindJoint(s + "wrist");
      pose[elbow] = pose[shoulder] + Eigen::Vector3d(0, 0.33, 0);
      pose[wrist] = pose[elbow] + Eigen::Vector3d(0, 0.26, 0);
    }
    fitter.AddPose(pose, 1);
  }
  const int arm = PriorLayout(human).terms[human.FindBone("l_upper_arm")].density;
  const Eigen::Vector3d up(0, 1, 0);
  EXPECT_GT(fitter.Fit().densities[arm].LogDensity(up), std::log(1 / (4 * M_PI)));
  EXPECT_LT(fitter.Fit(1).densities[arm].LogDensity(up), std::log(1 / (4 * M_PI)) - 2);
}

TEST(DirectionPriorTest, PriorFilesRoundTripAndRefuseAnotherTemplate) {
  const Skeleton human = testing::LoadBundled("human");
  DirectionPriorFitter fitter(human);
  std::mt19937 random(6);
  for (int i = 0; i < 50; ++i) fitter.AddPose(testing::RandomStandingHuman(human, &random, 0.4), 0);
  const DirectionPrior prior = fitter.Fit();
  const std::string text = io::PriorToJson(prior, human, {"a.bvh"});
  Result<DirectionPrior> back = io::ParsePrior(text, "p.json", human);
  ASSERT_TRUE(back.ok()) << back.error();
  for (size_t d = 0; d < prior.densities.size(); ++d) {
    for (size_t c = 0; c < prior.densities[d].log_density.size(); ++c) {
      EXPECT_NEAR(back->densities[d].log_density[c], prior.densities[d].log_density[c], 0.006);
    }
  }
  const Skeleton dog = testing::LoadBundled("quadruped");
  Result<DirectionPrior> wrong = io::ParsePrior(text, "p.json", dog);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error(), "p.json: /template: a prior for template `human`, not `quadruped`");
}

TEST(DirectionPriorTest, TheBundledHumanPriorLoads) {
  const Skeleton human = testing::LoadBundled("human");
  Result<DirectionPrior> prior = io::ReadPrior(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.prior.json", human);
  ASSERT_TRUE(prior.ok()) << prior.error();
  for (const SphericalDensity& d : prior->densities) EXPECT_NEAR(Integral(d), 1.0, 0.03);
}

// A prior carried to another template keeps each density it has by name and is flat (integrates to 1, prefers
// nothing) for the others: `human`'s carried to `quadruped`, which shares the neck's name and no other.
TEST(DirectionPriorTest, ACarriedPriorKeepsTheDensitiesItHasAndIsFlatForTheOthers) {
  const Skeleton human = testing::LoadBundled("human"), quadruped = testing::LoadBundled("quadruped");
  Result<DirectionPrior> prior = io::ReadPrior(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.prior.json", human);
  ASSERT_TRUE(prior.ok()) << prior.error();
  const DirectionPrior carried = CarryPrior(*prior, quadruped);
  EXPECT_EQ(carried.terms.size(), PriorLayout(quadruped).terms.size());
  int kept = 0, flat = 0;
  for (size_t d = 0; d < carried.densities.size(); ++d) {
    const SphericalDensity& density = carried.densities[d];
    EXPECT_NEAR(Integral(density), 1.0, 0.03) << carried.density_names[d];
    const auto it = std::find(prior->density_names.begin(), prior->density_names.end(), carried.density_names[d]);
    if (it != prior->density_names.end()) {
      EXPECT_EQ(density.log_density, prior->densities[it - prior->density_names.begin()].log_density);
      ++kept;
    } else {
      EXPECT_EQ(density.MaxLogDensity(), density.LogDensity(Eigen::Vector3d::UnitY())) << carried.density_names[d];
      EXPECT_EQ(density.MaxLogDensity(), density.LogDensity(-Eigen::Vector3d::UnitX())) << carried.density_names[d];
      ++flat;
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(flat, 0);
  // Carried to its own template, the prior is itself.
  const DirectionPrior same = CarryPrior(*prior, human);
  ASSERT_EQ(same.densities.size(), prior->densities.size());
  for (size_t d = 0; d < same.densities.size(); ++d)
    EXPECT_EQ(same.densities[d].log_density, prior->densities[d].log_density);
}

}  // namespace
}  // namespace keysketch
