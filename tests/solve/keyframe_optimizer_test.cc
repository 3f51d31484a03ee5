// The keyframe optimizer on drawings of known poses: planted feet and touching hands end up together in 3D, no
// bone turns against its chosen direction, squashiness 0 holds the template lengths and 1 follows the drawn ones,
// a failed solve keeps the unoptimized poses, and the slider's warm re-solve agrees with a cold one.
#include "keysketch/solve/keyframe_optimizer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "keyframes_fixture.h"
#include "synthetic.h"

namespace keysketch {
namespace {

using testing::DrawOptions;
using testing::Poses;

Result<std::vector<Keyframe>> Reconstruct(
    const Skeleton& human, const Poses& poses, const DrawOptions& draw, uint32_t seed = 1,
    const std::function<void(int, std::vector<Eigen::Vector2d>*)>& edit = nullptr) {
  std::mt19937 random(seed);
  return testing::ReconstructWithTrueSigns(human, poses, draw, &random, edit);
}

OptimizationResult Optimize(const Skeleton& human, const std::vector<Keyframe>& keys, OptimizerOptions options = {}) {
  Result<OptimizationResult> r = OptimizeKeyframes(human, keys, options);
  EXPECT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->converged) << r->message;
  return std::move(*r);
}

Poses Unoptimized(const Skeleton& human, const std::vector<Keyframe>& keys) {
  Poses poses;
  for (const Keyframe& key : keys) poses.push_back(key.JointPositions(human));
  return poses;
}

// A step: the left foot planted while the pelvis moves towards the viewer and the right leg swings forward.
Poses Step(const Skeleton& human) {
  const std::vector<Eigen::Vector3d> stand_dirs = testing::StandingDirections(human);
  const std::vector<Eigen::Vector3d> stand = testing::PoseFromDirections(human, {0, 0, 0}, stand_dirs);
  const int l_hip = human.FindJoint("l_hip"), l_knee = human.FindJoint("l_knee"), l_ankle = human.FindJoint("l_ankle");
  std::vector<Eigen::Vector3d> dirs = stand_dirs;
  dirs[human.FindBone("r_thigh")] = {0, -0.6, 0.8};
  dirs[human.FindBone("r_shin")] = {0, -1, 0.1};
  dirs[human.FindBone("l_upper_arm")] = {0.2, -1, -0.5};
  dirs[human.FindBone("r_upper_arm")] = {-0.2, -1, 0.6};
  dirs[human.FindBone("spine")] = {0, 1, 0.15};
  std::vector<Eigen::Vector3d> step = testing::PoseFromDirections(human, {0.02, 0.01, 0.12}, dirs);
  // The left leg reaches back to where its ankle stood, the knee bending forward.
  const double thigh = human.bones[human.FindBone("l_thigh")].rest_length;
  const double shin = human.bones[human.FindBone("l_shin")].rest_length;
  step[l_ankle] = stand[l_ankle];
  step[l_knee] = testing::MiddleJoint(step[l_hip], step[l_ankle], thigh, shin, {0, 0, 1});
  return {stand, step};
}

TEST(KeyframeOptimizerTest, AFootDrawnInOnePlaceEndsInOnePlace) {
  const Skeleton human = testing::LoadBundled("human");
  const int ankle = human.FindJoint("l_ankle");
  DrawOptions draw;
  draw.jitter = 0.005;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Step(human), draw, 3, [&](int k, auto* px) {
    static Eigen::Vector2d first;
    if (k == 0) first = (*px)[ankle];
    (*px)[ankle] = first;  // drawn on the same spot of the page in both keyframes
  });
  ASSERT_TRUE(keys.ok()) << keys.error();
  const double height = testing::FigureHeight(*keys);
  const Poses before = Unoptimized(human, *keys);
  const OptimizationResult after = Optimize(human, *keys);
  const double gap_before = (before[0][ankle] - before[1][ankle]).norm() / height;
  const double gap_after = (after.joints[0][ankle] - after.joints[1][ankle]).norm() / height;
  std::printf("planted foot: apart by %.2f%% of the figure's height before, %.3f%% after\n", 100 * gap_before,
              100 * gap_after);
  EXPECT_GT(gap_before, 0.02);  // the reconstruction alone lets it slide
  EXPECT_LT(gap_after, 0.005);
}

// Both hands gripping one point in front of the chest (a golf grip), the point moving between keyframes.
Poses Grip(const Skeleton& human, int count) {
  Poses poses;
  for (int k = 0; k < count; ++k) {
    std::vector<Eigen::Vector3d> dirs = testing::StandingDirections(human);
    dirs[human.FindBone("spine")] = {0.05 * k, 1, 0.2};
    std::vector<Eigen::Vector3d> pose = testing::PoseFromDirections(human, {0, 0, 0}, dirs);
    const Eigen::Vector3d grip = pose[human.FindJoint("neck")] + Eigen::Vector3d(0.08 * k - 0.1, -0.3 - 0.05 * k, 0.3);
    for (const char* side : {"l", "r"}) {
      const std::string s = side;
      const int shoulder = human.FindJoint(s + "_shoulder"), elbow = human.FindJoint(s + "_elbow"),
                wrist = human.FindJoint(s + "_wrist");
      pose[wrist] = grip;
      pose[elbow] =
          testing::MiddleJoint(pose[shoulder], grip, human.bones[human.FindBone(s + "_upper_arm")].rest_length,
                               human.bones[human.FindBone(s + "_forearm")].rest_length, {s == "l" ? 1.0 : -1.0, -1, 0});
    }
    poses.push_back(pose);
  }
  return poses;
}

TEST(KeyframeOptimizerTest, HandsDrawnTouchingStayTouching) {
  const Skeleton human = testing::LoadBundled("human");
  const int l = human.FindJoint("l_wrist"), r = human.FindJoint("r_wrist");
  DrawOptions draw;
  draw.jitter = 0.01;
  double worst_before = 0, worst_after = 0;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    Result<std::vector<Keyframe>> keys = Reconstruct(human, Grip(human, 3), draw, seed, [&](int, auto* px) {
      (*px)[r] = (*px)[l] + Eigen::Vector2d(2, 1);  // drawn touching, a couple of pixels apart
    });
    ASSERT_TRUE(keys.ok()) << keys.error();
    const double height = testing::FigureHeight(*keys);
    const Poses before = Unoptimized(human, *keys);
    const OptimizationResult after = Optimize(human, *keys);
    for (size_t k = 0; k < keys->size(); ++k) {
      worst_before = std::max(worst_before, std::abs(before[k][l].z() - before[k][r].z()) / height);
      worst_after = std::max(worst_after, std::abs(after.joints[k][l].z() - after.joints[k][r].z()) / height);
    }
  }
  std::printf("touching hands: depths apart by up to %.2f%% of the figure's height before, %.3f%% after\n",
              100 * worst_before, 100 * worst_after);
  // Drawn touching, they end touching in 3D: within 0.5% of the figure's height in depth, as the planted foot; the
  // reconstruction alone had them forty times as far apart.
  EXPECT_GT(worst_before, 0.1);
  EXPECT_LT(worst_after, 0.005);
}

// Random standing people with careful-hand noise, the robust scale (some bones drawn stretched).
Poses Crowd(const Skeleton& human, int count, uint32_t seed) {
  std::mt19937 random(seed);
  Poses poses;
  for (int k = 0; k < count; ++k) poses.push_back(testing::RandomStandingHuman(human, &random, 0.7));
  return poses;
}

TEST(KeyframeOptimizerTest, NoBoneTurnsAgainstItsChosenDirection) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  draw.robust_scale = true;
  int checked = 0, in_plane = 0;
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    Result<std::vector<Keyframe>> keys = Reconstruct(human, Crowd(human, 6, seed), draw, seed);
    ASSERT_TRUE(keys.ok()) << keys.error();
    for (double squash : {0.0, 0.3, 1.0}) {
      OptimizerOptions options;
      options.squashiness = squash;
      const OptimizationResult after = Optimize(human, *keys, options);
      for (size_t k = 0; k < keys->size(); ++k) {
        const Keyframe& key = (*keys)[k];
        for (int b = 0; b < human.bone_count(); ++b) {
          if (key.reconstruction.depth_offset[b] == 0) continue;  // drawn in the image plane: no direction chosen
          const Bone& bone = human.bones[b];
          const double dz = after.joints[k][bone.child_joint].z() - after.joints[k][bone.parent_joint].z();
          // At most into the image plane (eq. 7's bound), never past it.
          EXPECT_GE(key.search.best.signs[b] ? dz : -dz, 0)
              << "keyframe " << k << " bone " << bone.name << " squash " << squash;
          ++checked;
          in_plane += dz == 0;
        }
      }
    }
  }
  std::printf("bone directions: %d checked, none reversed, %d pulled into the image plane\n", checked, in_plane);
  EXPECT_GT(checked, 500);
}

double BoneLength(const Skeleton& s, const std::vector<Eigen::Vector3d>& joints, int b) {
  return (joints[s.bones[b].child_joint] - joints[s.bones[b].parent_joint]).norm();
}

TEST(KeyframeOptimizerTest, SquashinessZeroHoldsEveryBoneToItsTemplateLength) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  draw.robust_scale = true;  // about 15% of bones are drawn longer than s·l and start stretched
  double worst = 0;
  int stretched = 0;
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    Result<std::vector<Keyframe>> keys = Reconstruct(human, Crowd(human, 6, seed), draw, seed);
    ASSERT_TRUE(keys.ok()) << keys.error();
    OptimizerOptions options;
    options.squashiness = 0;
    const OptimizationResult after = Optimize(human, *keys, options);
    for (size_t k = 0; k < keys->size(); ++k) {
      stretched += static_cast<int>((*keys)[k].reconstruction.StretchedBones().size());
      for (int b = 0; b < human.bone_count(); ++b) {
        const double l = human.bones[b].rest_length;
        worst = std::max(worst, std::abs(BoneLength(human, after.joints[k], b) - l) / l);
      }
    }
  }
  std::printf("squashiness 0: %d bones started stretched; every bone within %.3f%% of its template length\n", stretched,
              100 * worst);
  EXPECT_GT(stretched, 10);
  EXPECT_LT(worst, 0.01);
}

// The paper's "skip": drawn in the image plane throughout, with the thighs drawn at 60% of their length in the
// second keyframe (squash, no foreshortening meant) and the shins at 125% in the fourth (stretch).
TEST(KeyframeOptimizerTest, SquashinessOneFollowsTheDrawnLengths) {
  const Skeleton human = testing::LoadBundled("human");
  std::vector<Eigen::Vector3d> dirs = testing::StandingDirections(human);
  for (auto& d : dirs) d.z() = 0;
  const std::vector<Eigen::Vector3d> flat = testing::PoseFromDirections(human, {0, 0, 0}, dirs);
  const int thighs[] = {human.FindBone("l_thigh"), human.FindBone("r_thigh")};
  const int shins[] = {human.FindBone("l_shin"), human.FindBone("r_shin")};
  auto drawn = [&](double thigh, double shin) {
    Skeleton s = human;
    for (int b : thighs) s.bones[b].rest_length *= thigh;
    for (int b : shins) s.bones[b].rest_length *= shin;
    return testing::PoseFromDirections(s, {0, 0, 0}, dirs);
  };
  const Poses poses = {flat, drawn(0.6, 1), flat, drawn(1, 1.25), flat};
  Result<std::vector<Keyframe>> keys = Reconstruct(human, poses, DrawOptions{});
  ASSERT_TRUE(keys.ok()) << keys.error();
  auto length = [&](const OptimizationResult& r, int k, int b) { return BoneLength(human, r.joints[k], b); };
  OptimizerOptions rigid, free;
  rigid.squashiness = 0;
  free.squashiness = 1;
  const OptimizationResult at0 = Optimize(human, *keys, rigid), at1 = Optimize(human, *keys, free);
  double worst_template = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    for (int b = 0; b < human.bone_count(); ++b) {
      const double l = human.bones[b].rest_length;
      worst_template = std::max(worst_template, std::abs(length(at0, k, b) - l) / l);
    }
  }
  EXPECT_LT(worst_template, 0.01);  // squashiness 0: squash read as foreshortening, stretch pulled back
  for (int b : shins) {
    // Stretched 25%: at squashiness 1 the bone keeps its drawn length (fidelity holds the drawn points).
    const double drawn_length = BoneLength(human, poses[3], b);
    std::printf("stretched %s: drawn %.3f, template %.3f; squashiness 0 → %.3f, 1 → %.3f\n",
                human.bones[b].name.c_str(), drawn_length, human.bones[b].rest_length, length(at0, 3, b),
                length(at1, 3, b));
    EXPECT_NEAR(length(at1, 3, b), drawn_length, 0.01 * drawn_length);
  }
  for (int b : thighs) {
    // Squashed to 60%: at squashiness 0 it is foreshortened to its template length; at 1 nothing holds it there
    // and its depth follows its neighbours (eq. 5), which have it in the image plane: it ends nearer its drawn
    // length than its template one.
    const double drawn_length = BoneLength(human, poses[1], b), l = human.bones[b].rest_length;
    std::printf("squashed %s: drawn %.3f, template %.3f; squashiness 0 → %.3f, 1 → %.3f\n", human.bones[b].name.c_str(),
                drawn_length, l, length(at0, 1, b), length(at1, 1, b));
    EXPECT_LT(std::abs(length(at1, 1, b) - drawn_length), std::abs(length(at1, 1, b) - l));
  }
}

TEST(KeyframeOptimizerTest, TheDepthGaugeHoldsTheFirstRootAtZeroAndDenseAgreesWithSparse) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Crowd(human, 4, 9), draw, 9);
  ASSERT_TRUE(keys.ok()) << keys.error();
  OptimizerOptions dense, sparse;
  dense.linear_solver = LinearSolverChoice::kDense;
  sparse.linear_solver = LinearSolverChoice::kSparse;
  const OptimizationResult a = Optimize(human, *keys, dense), b = Optimize(human, *keys, sparse);
  EXPECT_EQ(a.joints[0][human.root_joint].z(), 0);
  EXPECT_EQ(b.joints[0][human.root_joint].z(), 0);
  const double height = testing::FigureHeight(*keys);
  for (size_t k = 0; k < keys->size(); ++k) {
    for (int j = 0; j < human.joint_count(); ++j) EXPECT_LT((a.joints[k][j] - b.joints[k][j]).norm(), 1e-4 * height);
  }
}

TEST(KeyframeOptimizerTest, NumericDerivativesGiveTheSameAnswer) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Crowd(human, 3, 11), draw, 11);
  ASSERT_TRUE(keys.ok()) << keys.error();
  OptimizerOptions numeric;
  numeric.numeric_derivatives = true;
  const OptimizationResult a = Optimize(human, *keys), b = Optimize(human, *keys, numeric);
  const double height = testing::FigureHeight(*keys);
  for (size_t k = 0; k < keys->size(); ++k) {
    for (int j = 0; j < human.joint_count(); ++j) EXPECT_LT((a.joints[k][j] - b.joints[k][j]).norm(), 1e-4 * height);
  }
}

TEST(KeyframeOptimizerTest, CostsFallAndEveryTermIsReported) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Grip(human, 3), draw, 2);
  ASSERT_TRUE(keys.ok()) << keys.error();
  const OptimizationResult r = Optimize(human, *keys);
  EXPECT_LT(r.Total(r.cost_after), r.Total(r.cost_before));
  EXPECT_EQ(r.cost_before[static_cast<int>(Term::kFidelity)], 0);  // the chosen pose lies on its drawing
  EXPECT_GT(r.cost_before[static_cast<int>(Term::kCoherence)], 0);
  EXPECT_GT(r.cost_before[static_cast<int>(Term::kCoincidence)], 0);
  EXPECT_NE(r.summary.find("Ceres Solver Report"), std::string::npos) << r.summary;
  EXPECT_TRUE(r.message.empty());
  EXPECT_STREQ(TermName(Term::kLength), "bone length (eq. 8)");
}

TEST(KeyframeOptimizerTest, ASolveThatDoesNotConvergeKeepsTheUnoptimizedPoses) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Crowd(human, 4, 5), draw, 5);
  ASSERT_TRUE(keys.ok()) << keys.error();
  OptimizerOptions options;
  options.max_iterations = 1;
  Result<OptimizationResult> r = OptimizeKeyframes(human, *keys, options);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE(r->converged);
  EXPECT_NE(r->message.find("did not converge in 1 iterations"), std::string::npos) << r->message;
  EXPECT_EQ(r->joints, Unoptimized(human, *keys));
  EXPECT_EQ(r->cost_after, r->cost_before);
}

TEST(KeyframeOptimizerTest, TheSliderReSolvesWarmAsWellAsAColdSolveAndMovesLittlePerTick) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, testing::SmoothMotion(human, 10, 6), draw, 6);
  ASSERT_TRUE(keys.ok()) << keys.error();
  Result<KeyframeOptimizer> slider = KeyframeOptimizer::Create(human, *keys, {});
  ASSERT_TRUE(slider.ok()) << slider.error();
  OptimizationResult previous = slider->Solve();
  ASSERT_TRUE(previous.converged) << previous.message;
  const double height = testing::FigureHeight(*keys);
  int warm_iterations = 0, cold_iterations = 0;
  double largest_step = 0;
  for (double squash = 0.32; squash <= 0.5; squash += 0.02) {
    const OptimizationResult warm = slider->Solve(squash);
    ASSERT_TRUE(warm.converged) << warm.message;
    OptimizerOptions options;
    options.squashiness = squash;
    const OptimizationResult cold = Optimize(human, *keys, options);
    warm_iterations += warm.iterations;
    cold_iterations += cold.iterations;
    // A minimum as good as the cold solve's (the objective has many shallow ones, a tick's worth apart), to within
    // what the function tolerance (1e-4) leaves: measured, a warm solve ended 0.21% above the cold one at one tick
    // (0.44), and within 0.02% at every tick with a tolerance of 1e-6…
    EXPECT_LT(warm.Total(warm.cost_after), 1.003 * cold.Total(cold.cost_after)) << squash;
    // …reached by moving little from the last tick's: the poses follow the slider smoothly.
    for (size_t k = 0; k < keys->size(); ++k) {
      for (int j = 0; j < human.joint_count(); ++j) {
        largest_step = std::max(largest_step, (warm.joints[k][j] - previous.joints[k][j]).norm() / height);
      }
    }
    previous = warm;
  }
  std::printf(
      "slider: %d iterations warm, %d cold over 10 ticks; no joint moved more than %.2f%% of the figure's "
      "height in a tick\n",
      warm_iterations, cold_iterations, 100 * largest_step);
  EXPECT_LT(warm_iterations, cold_iterations);
  // A tick moves the poses by a fraction of what the slider's whole travel does; a bone settling into the image plane
  // at some tick can jump by a few percent of the figure's height (measured: under 4%).
  EXPECT_LT(largest_step, 0.05);
}

// The default tolerance stops where a much tighter one would still creep along the objective's flat valleys (bones
// trading depth for drawn extent near the image plane): the joints it gives are within a small fraction of the
// figure's height of the tight solve's, and its cost within a small fraction of the tight one's.
TEST(KeyframeOptimizerTest, TheDefaultToleranceEndsNearTheTightSolution) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  draw.robust_scale = true;
  double worst_step = 0, worst_cost = 0;
  int iterations = 0, tight_iterations = 0;
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    Result<std::vector<Keyframe>> keys = Reconstruct(human, testing::SmoothMotion(human, 10, seed), draw, seed);
    ASSERT_TRUE(keys.ok()) << keys.error();
    OptimizerOptions tight;
    tight.function_tolerance = 1e-10;
    tight.max_iterations = 1000;
    const OptimizationResult a = Optimize(human, *keys), b = Optimize(human, *keys, tight);
    iterations += a.iterations;
    tight_iterations += b.iterations;
    const double height = testing::FigureHeight(*keys);
    for (size_t k = 0; k < keys->size(); ++k) {
      for (int j = 0; j < human.joint_count(); ++j) {
        worst_step = std::max(worst_step, (a.joints[k][j] - b.joints[k][j]).norm() / height);
      }
    }
    worst_cost = std::max(worst_cost, a.Total(a.cost_after) / b.Total(b.cost_after) - 1);
  }
  std::printf(
      "default tolerance: %d iterations against %d; joints within %.3f%% of the figure's height of the tight "
      "solve's, cost within %.3f%%\n",
      iterations, tight_iterations, 100 * worst_step, 100 * worst_cost);
  EXPECT_LT(worst_step, 0.005);
  EXPECT_LT(worst_cost, 0.005);
}

// Objective(p) is the cost a solve reports, at the chosen poses and at the solution, wherever the sequence sits in
// depth (every term reads depth differences).
TEST(KeyframeOptimizerTest, TheObjectiveOfTheJointsIsTheCostASolveReports) {
  const Skeleton human = testing::LoadBundled("human");
  DrawOptions draw;
  draw.jitter = 0.01;
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Grip(human, 3), draw, 4);
  ASSERT_TRUE(keys.ok()) << keys.error();
  Result<KeyframeOptimizer> optimizer = KeyframeOptimizer::Create(human, *keys, {});
  ASSERT_TRUE(optimizer.ok()) << optimizer.error();
  const OptimizationResult r = optimizer->Solve(0.3);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(optimizer->Objective(Unoptimized(human, *keys), 0.3), r.Total(r.cost_before),
              1e-9 * r.Total(r.cost_before));
  Poses shifted = r.joints;
  for (auto& pose : shifted) {
    for (auto& p : pose) p.z() += 0.7;
  }
  EXPECT_NEAR(optimizer->Objective(shifted, 0.3), r.Total(r.cost_after), 1e-9 * r.Total(r.cost_after));
  EXPECT_GT(optimizer->Objective(r.joints, 0), r.Total(r.cost_after));  // stiffer bones cost more off their length
  // The next solve still starts from the last solution: a warm re-solve at the same squashiness is done at once.
  EXPECT_LE(optimizer->Solve(0.3).iterations, 1);
}

TEST(KeyframeOptimizerTest, BadOptionsAndInputsAreRefused) {
  const Skeleton human = testing::LoadBundled("human");
  std::string why;
  OptimizerOptions o;
  EXPECT_TRUE(o.Validate(&why)) << why;
  o.squashiness = 1.5;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "squashiness must lie in [0, 1]");
  o = {};
  o.coincidence_epsilon = -0.1;
  EXPECT_FALSE(o.Validate(&why));
  o = {};
  o.weights.fidelity = 0;
  EXPECT_FALSE(o.Validate(&why));
  o = {};
  o.max_iterations = 0;
  EXPECT_FALSE(o.Validate(&why));
  Result<KeyframeOptimizer> none = KeyframeOptimizer::Create(human, {}, {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error(), "optimize: no keyframes");
  Result<KeyframeOptimizer> bad = KeyframeOptimizer::Create(human, {Keyframe{}}, {});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "optimize: keyframe 1 is not a reconstructed keyframe of template `human`");
  EXPECT_DOUBLE_EQ(LengthWeight({}, 0), 1e4);
  EXPECT_DOUBLE_EQ(LengthWeight({}, 1), 1e-2);
  EXPECT_NEAR(LengthWeight({}, 0.5), 10, 1e-9);
}

// Issue 13: a solve whose costs went non-finite printed ~900 lines of Ceres' glog warnings ("WARNING: Logging before
// InitGoogleLogging() is written to STDERR", then one per failed evaluation) into the user's terminal. They are
// kept out unless asked for (reconstruct --verbose). The drawn joints below are past what the readers accept
// (core/limits.h), so that the solve does go non-finite.
TEST(KeyframeOptimizerTest, LibraryLogsStayOutOfTheTerminalUnlessAskedFor) {
  const Skeleton human = testing::LoadBundled("human");
  Result<std::vector<Keyframe>> keys = Reconstruct(human, Step(human), DrawOptions{});
  ASSERT_TRUE(keys.ok()) << keys.error();
  for (Keyframe& key : *keys) {
    for (Eigen::Vector2d& p : key.joints_px) p *= 1e300;
  }
  for (const bool logs : {false, true}) {
    SCOPED_TRACE(logs ? "library logs on" : "library logs off");
    OptimizerOptions options;
    options.library_logs = logs;
    ::testing::internal::CaptureStderr();
    Result<OptimizationResult> r = OptimizeKeyframes(human, *keys, options);
    const std::string logged = ::testing::internal::GetCapturedStderr();
    ASSERT_TRUE(r.ok()) << r.error();
    if (logs) {
      EXPECT_NE(logged.find("WARNING"), std::string::npos) << "the test no longer makes Ceres warn";
    } else {
      EXPECT_EQ(logged, "");
    }
  }
}

}  // namespace
}  // namespace keysketch
