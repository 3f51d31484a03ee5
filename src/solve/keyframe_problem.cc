// Building the optimizer's problem (keyframe_problem.h): its unknowns and one residual block per term of eqs. 4–8.
#include <algorithm>

#include "depth_cost.h"
#include "keyframe_problem.h"

namespace keysketch {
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

}  // namespace

// The unknowns, and the depth gauge: every term reads only differences of depth, so the whole sequence could slide
// along Z. The first keyframe's placement c_0 is held at 0, where the chosen pose put its root.
void KeyframeOptimizer::Impl::AddUnknowns() {
  for (int f = 0; f < keyframes; ++f) {
    for (int j = 0; j < joints; ++j) problem->AddParameterBlock(XY(f, j), 2);
    for (int j = 0; j < joints; ++j) {
      if (j != root) problem->AddParameterBlock(Z(f, j), 1);
    }
    problem->AddParameterBlock(Offset(f), 1);
  }
  problem->SetParameterBlockConstant(Offset(0));
}

// Eq. 4 for the root; every other joint's is in its bone's BoneTerms (AddBones).
void KeyframeOptimizer::Impl::AddRootFidelity(const std::vector<Keyframe>& drawn) {
  const double k4 = opt::ResidualScale(options.weights.fidelity);
  for (int f = 0; f < keyframes; ++f) {
    const Keyframe& key = drawn[f];
    const Eigen::Vector2d& q = key.joints_px[root];
    blocks.emplace_back(
        problem->AddResidualBlock(MakeCost<opt::FidelityTerm, 2, 2>(options.numeric_derivatives,
                                                                    {q.x(), q.y(), key.reconstruction.scale, k4}),
                                  nullptr, XY(f, root)),
        static_cast<int>(Term::kFidelity));
  }
}

// Eq. 5: each joint's depth change from one keyframe to the next.
void KeyframeOptimizer::Impl::AddCoherence() {
  if (!(options.weights.coherence > 0)) return;
  const double k5 = opt::ResidualScale(options.weights.coherence);
  std::vector<std::pair<double*, double>> path;
  for (int f = 0; f + 1 < keyframes; ++f) {
    for (int j = 0; j < joints; ++j) {
      path.clear();
      DepthPath(f, j, +1, &path);
      DepthPath(f + 1, j, -1, &path);
      blocks.emplace_back(
          problem->AddResidualBlock(MakeDepthCost<opt::DepthCoherenceTerm>(options.numeric_derivatives, path, k5),
                                    nullptr, Blocks(path)),
          static_cast<int>(Term::kCoherence));
    }
  }
}

// Eq. 6: joints drawn touching in a keyframe, and a joint drawn in the same place in the next. Joints joined by a
// bone are left to eqs. 7–8: a bone pointing at the viewer is drawn short, not touching.
void KeyframeOptimizer::Impl::AddCoincidence(const std::vector<Keyframe>& drawn, double touch_px, double epsilon_px) {
  const OptimizerWeights& w = options.weights;
  const bool numeric = options.numeric_derivatives;
  const double k6_touch = opt::ResidualScale(w.touch), k6 = opt::ResidualScale(w.coincidence);
  std::vector<std::pair<double*, double>> path;
  for (int f = 0; f < keyframes; ++f) {
    const auto& q = drawn[f].joints_px;
    for (int j = 0; j < joints; ++j) {
      for (int k = j + 1; k < joints && w.touch > 0 && touch_px > 0; ++k) {
        if (parent_of[j] == k || parent_of[k] == j || (q[j] - q[k]).norm() >= touch_px) continue;
        path.clear();
        DepthPath(f, j, +1, &path);
        DepthPath(f, k, -1, &path);
        path = Cancel(path);
        blocks.emplace_back(problem->AddResidualBlock(MakeDepthCost<opt::CoincidenceTerm>(numeric, path, k6_touch),
                                                      nullptr, Blocks(path)),
                            static_cast<int>(Term::kCoincidence));
        ++size.coincident_in_frame;
      }
      if (w.coincidence > 0 && epsilon_px > 0 && f + 1 < keyframes &&
          (q[j] - drawn[f + 1].joints_px[j]).norm() < epsilon_px) {
        path.clear();
        DepthPath(f, j, +1, &path);
        DepthPath(f + 1, j, -1, &path);
        blocks.emplace_back(
            problem->AddResidualBlock(MakeDepthCost<opt::StationaryTerm>(numeric, path, k6), nullptr, Blocks(path)),
            static_cast<int>(Term::kCoincidence));
        ++size.coincident_across;
      }
    }
  }
}

// Eqs. 4 (the child joint), 7 and 8 of every bone, one block each (BoneTerms).
// Eq. 7: bones drawn in the image plane (depth offset 0, e.g. stretched ones) have no direction to keep.
// Eq. 8: the template length l_b, also for a bone drawn stretched (see docs/optimization.md).
void KeyframeOptimizer::Impl::AddBones(const Skeleton& skeleton, const std::vector<Keyframe>& drawn, double height_px) {
  const OptimizerWeights& w = options.weights;
  const double k4 = opt::ResidualScale(w.fidelity), k7 = opt::ResidualScale(w.direction);
  for (int f = 0; f < keyframes; ++f) {
    const Keyframe& key = drawn[f];
    const double margin = options.direction_margin * height_px / key.reconstruction.scale;
    for (int b = 0; b < bones; ++b) {
      const Bone& bone = skeleton.bones[b];
      const Eigen::Vector2d& q = key.joints_px[bone.child_joint];
      const double offset = key.reconstruction.depth_offset[b];
      const bool toward = key.search.best.signs[b], has_direction = w.direction > 0 && offset > 0;
      const opt::BoneTerms terms{{q.x(), q.y(), key.reconstruction.scale, k4},
                                 opt::DirectionTerm(toward, std::min(margin, offset / 2), k7),
                                 has_direction,
                                 opt::LengthTerm(key.reconstruction.template_length[b]),
                                 &length_scale};
      double* z = Z(f, bone.child_joint);
      blocks.emplace_back(problem->AddResidualBlock(MakeCost<opt::BoneTerms, opt::BoneTerms::kResiduals, 2, 2, 1>(
                                                        options.numeric_derivatives, terms),
                                                    nullptr, XY(f, bone.parent_joint), XY(f, bone.child_joint), z),
                          kBone);
      if (!has_direction) continue;
      // And a hard stop at the image plane, which the relative depths make a bound on one variable: whatever the
      // other terms pull, no bone turns against its chosen direction.
      if (toward) {
        problem->SetParameterLowerBound(z, 0, 0.0);
      } else {
        problem->SetParameterUpperBound(z, 0, 0.0);
      }
    }
  }
}

}  // namespace keysketch
