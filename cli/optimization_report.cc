#include "optimization_report.h"

#include <string>

#include "format.h"

namespace keysketch::cli {

void PrintOptimization(std::ostream& out, const OptimizationResult& r, bool verbose) {
  const ProblemSize& size = r.size;
  if (!r.converged) {
    out << "warning: " << r.message << "; keeping the unoptimized poses\n";
  } else {
    out << Format("optimized %d %s (squashiness %.2f): cost %.4g -> %.4g in %d iterations, %.1f ms\n", size.keyframes,
                  size.keyframes == 1 ? "keyframe" : "keyframes", r.squashiness, r.Total(r.cost_before),
                  r.Total(r.cost_after), r.iterations, 1e3 * r.seconds);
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

}  // namespace keysketch::cli
