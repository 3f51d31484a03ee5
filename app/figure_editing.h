// Editing a drawn keyframe with pen strokes (Qt-free), the way people draw stick figures: a stroke becomes a chain
// of bones — its corners are joints — and its ends and corners snap to joints already drawn; a stroke that starts
// on the middle of a bone splits the bone there (a T-junction); a closed loop is a head, one joint at its
// centre, joined to the joint it touches; a stroke can be deleted whole; a joint can be added on a bone, and two
// joints merged. The keyframe stays a plain io::ProjectKeyframe.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "keysketch/io/project_file.h"

namespace keysketch::app {

struct StrokeOptions {
  double snap_radius_px = 14;      // a stroke's point this close to a joint lands on it
  double corner_tolerance_px = 9;  // Douglas–Peucker: a bend larger than this (pixels off the chord) is a joint
  double min_bone_px = 6;          // shorter bones (a tap, a jitter) are not made
};

// The polyline's corners: its first and last points and every point Douglas–Peucker keeps at the tolerance.
std::vector<Eigen::Vector2d> StrokeCorners(const std::vector<Eigen::Vector2d>& points, double tolerance_px);

// Adds a stroke to the keyframe: its corners become joints (or snap to the nearest joint within the radius) and
// consecutive corners become bones of a new stroke id. A stroke that starts on a bone's middle splits that bone
// there (its end does not: a hand drawn down to the hip need not join the thigh).
// A closed loop (its ends meet, enclosing an area, as a drawn circle does) becomes one joint at its centre, with a
// bone to the joint nearest its outline when one lies within the snap radius of it; a head drawn before the body
// is a joint of its own that later strokes snap to from three snap radii away, as they would to its outline.
// Returns the number of bones added, or 1 for a lone head (0: nothing changed).
int AddStroke(io::ProjectKeyframe* keyframe, const std::vector<Eigen::Vector2d>& points, const StrokeOptions& options);

// Removes every bone of `stroke` and the joints left without bones. Returns false when there is no such stroke.
bool DeleteStroke(io::ProjectKeyframe* keyframe, int stroke);

// Splits `bone` at the point on it nearest `at` (kept a tenth of the bone from either end) with a new joint, whose
// index is returned. Both halves keep the bone's stroke.
int SplitBone(io::ProjectKeyframe* keyframe, int bone, const Eigen::Vector2d& at);

// Merges joint `drop` into `keep`: its bones move to `keep`, a bone between the two and bones that would be drawn
// twice go, and `drop` is removed (joints after it are renumbered). False when the two are the same or absent.
bool MergeJoints(io::ProjectKeyframe* keyframe, int keep, int drop);

// The joint nearest to `point` within `radius_px`, or -1.
int NearestJoint(const Figure& figure, const Eigen::Vector2d& point, double radius_px);
// The bone whose segment passes nearest to `point` within `radius_px`, or -1.
int NearestBone(const Figure& figure, const Eigen::Vector2d& point, double radius_px);

}  // namespace keysketch::app
