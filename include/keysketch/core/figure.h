// Figure: one drawn keyframe as the scan parser, the app's canvas or a figure file give it — 2D joint points and
// the bones joining them, not yet labeled against a template.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "keysketch/core/result.h"

namespace keysketch {

struct Figure {
  std::vector<Eigen::Vector2d> joints_px;  // J image points, pixels, x right, y down
  std::vector<std::pair<int, int>> bones;  // joint index pairs, unordered

  // The same drawing: the same joints, exactly, and the same bones in the same order.
  bool operator==(const Figure& other) const { return joints_px == other.joints_px && bones == other.bones; }
};

// Joints closer than this are one joint drawn twice: reject the figure instead of guessing.
inline constexpr double kCoincidentJointPx = 0.5;

// Why a figure is not a drawable stick figure: where in its file (a JSON pointer, "/bones/4") and the reason in a
// person's words.
struct FigureProblem {
  std::string place;
  std::string reason;
};

// The first problem of a figure, or none when it is a drawable stick figure: finite coordinates, no coincident
// joints, bones between two different existing joints, no bone twice, and the bones forming one tree (connected,
// no cycle).
std::optional<FigureProblem> FindFigureProblem(const Figure& figure);

// FindFigureProblem as an error naming `source`, the figure's file: "walk/03.json: /bones/4: bone joins joint 2
// to itself".
Status ValidateFigure(const Figure& figure, const std::string& source);

// Height of the drawing's bounding box, pixels.
double FigureHeightPx(const Figure& figure);

}  // namespace keysketch
