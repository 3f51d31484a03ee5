// RawTemplate: a template skeleton as written in a template file (docs/templates.md), names and degrees, not yet
// checked. BuildSkeleton (core/skeleton_builder.h) validates it once into a Skeleton that the rest of the code trusts.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace keysketch {

struct RawBone {
  std::string name;
  std::string parent;            // joint name
  std::string child;             // joint name
  std::optional<double> length;  // rest length, template units; absent when lengths come from drawings
};

// A body frame: y along `up` (from → to), x along `lateral` (right joint → left joint) made orthogonal to y,
// z = x × y (for an upright figure: forward). Joint limits are stated in these frames.
struct RawFrame {
  std::string name;
  std::array<std::string, 2> up;
  std::array<std::string, 2> lateral;
};

// One joint-angle limit, applied to each bone in `bones` (mirrored for right-side bones where that matters).
//   swing: the bone's direction in `frame`, in spherical coordinates about `pole` (frame coords, left side): its
//          polar angle from the pole and its azimuth about it, 0 at `zero` and +90 at `toward`. `ranges` lists
//          rows {polar, azimuth min, azimuth max}, sorted by polar angle: the reach cone (Wilhelms & Van Gelder)
//          as a table, interpolated between rows; polar angles outside the first..last row are out of range.
//   hinge: the bone's angle to its parent bone, `flexion` = [min, max]; with `frame` and `axis` the bend is signed
//          (positive = bending the way the joint bends, negative = hyperextension), else unsigned.
//   twist: the angle of `frame`'s lateral axis against `reference` frame's, about `frame`'s y axis.
//   angle: the unsigned angle between vectors `a` and `b` (each: from joint, to joint).
struct RawLimit {
  std::string type;   // "swing" | "hinge" | "twist" | "angle"
  std::string joint;  // a readable name for messages and docs ("shoulder")
  std::vector<std::string> bones;
  std::string frame;
  std::string reference;
  std::array<double, 3> pole{1, 0, 0};
  std::array<double, 3> zero{0, -1, 0};
  std::array<double, 3> toward{0, 0, 1};
  std::array<double, 3> axis{1, 0, 0};
  bool has_axis = false;
  std::vector<std::array<double, 3>> ranges;             // degrees: swing rows {polar, azimuth min, azimuth max}
  std::array<double, 2> range{0, 0};                     // degrees: hinge flexion, twist, angle
  std::optional<std::array<double, 2>> preferred_swing;  // degrees {polar, azimuth}; default: mid-range
  std::optional<double> preferred;                       // degrees; default: mid-range
  std::array<std::string, 2> a;
  std::array<std::string, 2> b;
  std::string source;  // where the numbers come from
};

// Balance preference: when `to` is behind `from` (behind = against lateral × world up), the pose is less likely
// the further the from→to vector leans from vertical.
struct RawBalance {
  std::string from;
  std::string to;
  std::array<std::string, 2> lateral;
};

// The rest pose the exports start from (docs/templates.md, docs/export.md): every bone's direction in world axes
// (X the figure's left, Y up, Z the way the figure faces), and for hinge joints the axis the child bone turns about
// when the joint flexes, right-handed, in the rest pose. Optional: only export needs it.
struct RawRestPose {
  std::string description;                                  // e.g. "T-pose facing +Z"
  std::map<std::string, std::array<double, 3>> directions;  // bone name → direction (any length but 0)
  std::map<std::string, std::array<double, 3>> bend_axes;   // hinge child bone name → flexion axis
};

struct RawTemplate {
  std::string name;
  std::string description;
  std::vector<std::string> joints;
  std::string root;
  std::vector<RawBone> bones;
  std::vector<std::array<std::string, 2>> pairs;  // {left, right}
  std::vector<RawFrame> frames;
  std::vector<RawLimit> limits;
  std::optional<RawBalance> balance;
  std::optional<RawRestPose> rest_pose;
};

}  // namespace keysketch
