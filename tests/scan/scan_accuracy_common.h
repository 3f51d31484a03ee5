// Comparing what the scan reader found with the truth a generated page was drawn from.
#pragma once

#include <Eigen/Core>
#include <set>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/label/labeling.h"

namespace keysketch::testing {

struct Comparison {
  bool topology = false;    // every joint matched one true joint, and the bones are the template's
  bool labeling = false;    // labeling as usual gives each joint the label it gives the true figure
  double sum_error_px = 0;  // over the matched joints
  int joints = 0;
};

inline Comparison Compare(const Skeleton& skeleton, const Figure& found, const Figure& truth) {
  Comparison c;
  if (found.joints_px.size() != truth.joints_px.size()) return c;
  std::vector<int> match(found.joints_px.size(), -1);
  std::set<int> used;
  for (size_t i = 0; i < found.joints_px.size(); ++i) {
    double best = 1e18;
    for (size_t j = 0; j < truth.joints_px.size(); ++j) {
      const double d = (found.joints_px[i] - truth.joints_px[j]).norm();
      if (d < best) {
        best = d;
        match[i] = static_cast<int>(j);
      }
    }
    used.insert(match[i]);
    c.sum_error_px += best;
    ++c.joints;
  }
  if (used.size() != truth.joints_px.size()) return c;
  std::set<std::pair<int, int>> bones, true_bones;
  for (auto [a, b] : found.bones) bones.insert(std::minmax(match[a], match[b]));
  for (auto [a, b] : truth.bones) true_bones.insert(std::minmax(a, b));
  c.topology = bones == true_bones;
  if (!c.topology) return c;
  auto found_labels = EnumerateLabelings(skeleton, found, "found");
  auto true_labels = EnumerateLabelings(skeleton, truth, "truth");
  if (!found_labels || !true_labels) return c;
  const Labeling& lf = (*found_labels)[ChooseLabeling(skeleton, found, *found_labels, nullptr)];
  const Labeling& lt = (*true_labels)[ChooseLabeling(skeleton, truth, *true_labels, nullptr)];
  c.labeling = true;
  for (size_t i = 0; i < lf.size(); ++i) c.labeling &= lf[i] == lt[match[i]];
  return c;
}

}  // namespace keysketch::testing
