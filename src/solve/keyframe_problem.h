// The optimizer's problem (keyframe_optimizer.cc, keyframe_problem.cc): the unknowns, the Ceres problem over them
// and its residual blocks. Private to keysketch_optimize.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "keysketch/solve/keyframe_optimizer.h"
#include "optimization_terms.h"

namespace keysketch {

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

  // Create's steps: the unknowns and the depth gauge, then each equation's residual blocks, in this order.
  void AddUnknowns();
  void AddRootFidelity(const std::vector<Keyframe>& keyframes);
  void AddCoherence();
  void AddCoincidence(const std::vector<Keyframe>& keyframes, double touch_px, double epsilon_px);
  void AddBones(const Skeleton& skeleton, const std::vector<Keyframe>& keyframes, double height_px);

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

}  // namespace keysketch
