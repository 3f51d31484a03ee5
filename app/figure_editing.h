// Editing a drawn keyframe with pen strokes (Qt-free): a stroke becomes a chain of bones — its corners are joints —
// and its ends and corners snap to joints already drawn; a stroke can be deleted whole; joints can be found and
// moved. The keyframe stays a plain io::ProjectKeyframe.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "keysketch/io/project_file.h"

namespace keysketch::app {

struct StrokeOptions {
  double snap_radius_px = 14;    // a stroke's point this close to a joint lands on it
  double corner_tolerance_px = 9;  // Douglas–Peucker: a bend larger than this (pixels off the chord) is a joint
  double min_bone_px = 6;        // shorter bones (a tap, a jitter) are not made
};

// The polyline's corners: its first and last points and every point Douglas–Peucker keeps at the tolerance.
std::vector<Eigen::Vector2d> StrokeCorners(const std::vector<Eigen::Vector2d>& points, double tolerance_px);

// Adds a stroke to the keyframe: its corners become joints (or snap to the nearest joint within the radius) and
// consecutive corners become bones of a new stroke id. Returns the number of bones added (0: nothing changed).
int AddStroke(io::ProjectKeyframe* keyframe, const std::vector<Eigen::Vector2d>& points, const StrokeOptions& options);

// Removes every bone of `stroke` and the joints left without bones. Returns false when there is no such stroke.
bool DeleteStroke(io::ProjectKeyframe* keyframe, int stroke);

// The joint nearest to `point` within `radius_px`, or -1.
int NearestJoint(const Figure& figure, const Eigen::Vector2d& point, double radius_px);
// The bone whose segment passes nearest to `point` within `radius_px`, or -1.
int NearestBone(const Figure& figure, const Eigen::Vector2d& point, double radius_px);

}  // namespace keysketch::app
