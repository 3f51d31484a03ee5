#include "keysketch/core/figure.h"

#include <algorithm>
#include <set>

namespace keysketch {
namespace {

std::string Point(const Eigen::Vector2d& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.1f, %.1f)", p.x(), p.y());
  return text;
}

}  // namespace

std::optional<FigureProblem> FindFigureProblem(const Figure& figure) {
  auto fail = [](const std::string& place, const std::string& reason) { return FigureProblem{place, reason}; };
  const int n = static_cast<int>(figure.joints_px.size());
  if (n < 2) return fail("/joints", "a figure needs at least 2 joints, found " + std::to_string(n));
  for (int j = 0; j < n; ++j) {
    if (!figure.joints_px[j].allFinite())
      return fail("/joints/" + std::to_string(j), "coordinates are not finite numbers");
  }
  for (int j = 0; j < n; ++j) {
    for (int k = j + 1; k < n; ++k) {
      if ((figure.joints_px[j] - figure.joints_px[k]).norm() < kCoincidentJointPx) {
        return fail("/joints/" + std::to_string(k),
                    (figure.joints_px[j] == figure.joints_px[k] ? "duplicate of joint " : "coincides with joint ") +
                        std::to_string(j) + " at " + Point(figure.joints_px[j]) + "; each joint must be drawn once");
      }
    }
  }
  std::set<std::pair<int, int>> seen;
  std::vector<int> component(n);
  for (int j = 0; j < n; ++j) component[j] = j;
  auto find = [&](int j) {
    while (component[j] != j) j = component[j] = component[component[j]];
    return j;
  };
  for (size_t b = 0; b < figure.bones.size(); ++b) {
    const std::string place = "/bones/" + std::to_string(b);
    auto [i, k] = figure.bones[b];
    if (i < 0 || i >= n || k < 0 || k >= n) {
      return fail(place, "joint index out of range (the figure has " + std::to_string(n) + " joints)");
    }
    if (i == k) return fail(place, "zero-length bone: it joins joint " + std::to_string(i) + " to itself");
    if (!seen.insert({std::min(i, k), std::max(i, k)}).second) {
      return fail(place, "bone " + std::to_string(i) + "-" + std::to_string(k) + " is listed twice");
    }
    if (find(i) == find(k)) {
      return fail(place, "bone " + std::to_string(i) + "-" + std::to_string(k) +
                             " closes a cycle; a stick figure is a tree (remove one bone of the loop)");
    }
    component[find(i)] = find(k);
  }
  if (static_cast<int>(figure.bones.size()) != n - 1) {
    int pieces = 0;
    for (int j = 0; j < n; ++j) pieces += find(j) == j;
    return fail("/bones",
                "the figure is in " + std::to_string(pieces) + " separate pieces; every joint must be joined");
  }
  return std::nullopt;
}

Status ValidateFigure(const Figure& figure, const std::string& source) {
  if (const std::optional<FigureProblem> problem = FindFigureProblem(figure))
    return Error{source + ": " + problem->place + ": " + problem->reason};
  return Status::Ok();
}

double FigureHeightPx(const Figure& figure) {
  if (figure.joints_px.empty()) return 0;
  double lo = figure.joints_px[0].y(), hi = lo;
  for (const auto& p : figure.joints_px) {
    lo = std::min(lo, p.y());
    hi = std::max(hi, p.y());
  }
  return hi - lo;
}

}  // namespace keysketch
