#include "optimization_report.h"

#include <cmath>
#include <cstdio>

#include <string>
#include "format.h"

namespace keysketch::cli {
namespace {

double Round(double v) { return std::round(v / 1e-6) * 1e-6; }

}  // namespace

void PrintOptimization(std::ostream& out, const OptimizationResult& r, const ProblemSize& size, bool verbose) {
  if (!r.converged) {
    out << "warning: " << r.message << "; keeping the unoptimized poses\n";
  } else {
    out << Format("optimized %d keyframes (squashiness %.2f): cost %.4g -> %.4g in %d iterations, %.1f ms\n",
                  size.keyframes, r.squashiness, r.Total(r.cost_before), r.Total(r.cost_after), r.iterations,
                  1e3 * r.seconds);
  }
  if (!verbose) return;
  out << Format("  %-26s %12s %12s\n", "term (w*E, template units^2)", "before", "after");
  for (int t = 0; t < kTermCount; ++t) {
    out << Format("  %-26s %12.5g %12.5g\n", TermName(static_cast<Term>(t)), r.cost_before[t], r.cost_after[t]);
  }
  out << Format("  %-26s %12.5g %12.5g\n", "total", r.Total(r.cost_before), r.Total(r.cost_after));
  out << Format(
      "  %d parameters, %d residual blocks, %s; coincident: %d joint pairs within a keyframe, %d joints "
      "between keyframes (epsilon from a figure height of %.0f px)\n",
      size.parameters, size.residual_blocks, size.linear_solver.c_str(), size.coincident_in_frame,
      size.coincident_across, size.figure_height);
  out << "  " << r.summary << "\n";
}

void AddOptimization(nlohmann::json* poses, const Skeleton& skeleton, const OptimizationResult& r,
                     const OptimizerOptions& options) {
  nlohmann::json& j = *poses;
  nlohmann::json info;
  info["squashiness"] = r.squashiness;
  info["coincidence_epsilon"] = options.coincidence_epsilon;
  info["touch_epsilon"] = options.touch_epsilon;
  info["converged"] = r.converged;
  if (!r.converged) info["message"] = r.message;
  info["cost_before"] = r.Total(r.cost_before);
  info["cost_after"] = r.Total(r.cost_after);
  info["iterations"] = r.iterations;
  j["optimization"] = info;
  if (!r.converged) return;
  for (size_t k = 0; k < r.joints.size() && k < j["keyframes"].size(); ++k) {
    nlohmann::json& key = j["keyframes"][k];
    key["joints_unoptimized"] = key["joints"];
    nlohmann::json joints = nlohmann::json::object();
    for (int t = 0; t < skeleton.joint_count(); ++t) {
      const Eigen::Vector3d& p = r.joints[k][t];
      joints[skeleton.joint_names[t]] = {Round(p.x()), Round(p.y()), Round(p.z())};
    }
    key["joints"] = joints;
  }
}

}  // namespace keysketch::cli
