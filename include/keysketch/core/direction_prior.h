// A prior on bone directions learned from real motion: for each bone, a density over its direction in a frame
// that only the bone, its parent bone and the torso bones decide, so that the pose search's dynamic programme
// still applies. Left and right bones share one density (the right side is mirrored).
//
//   body frame    a limb root (upper arm, thigh, neck) in the frame its swing limit uses (chest, hips);
//                 torso bones (clavicles, pelvis bones) in the frame whose lateral axis they span
//   parent frame  a bone below (forearm, shin): y along its parent bone, x the body frame's lateral axis made
//                 orthogonal to y
//   world up      a frame's up bone (the spine): y = world up, x the frame's lateral axis made level
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"

namespace keysketch {

// A density on the unit sphere on a latitude–longitude grid: polar angle from +y, azimuth about y from +z
// towards +x. Stores log densities (per steradian).
struct SphericalDensity {
  int polar_bins = 36;             // 5° each
  int azimuth_bins = 72;           // 5° each
  std::vector<float> log_density;  // polar_bins × azimuth_bins, row-major by polar bin
  // log p(d) for a unit vector d (nearest cell).
  double LogDensity(const Eigen::Vector3d& d) const;
  // The largest log density: log p(d) − MaxLogDensity() is a preference in (0, 1] on the log scale.
  double MaxLogDensity() const;
  // The cell d lies in: ExactCell's, by a faster way.
  int Cell(const Eigen::Vector3d& d) const;
  // The cell of d's polar angle and azimuth, each computed with atan2.
  int ExactCell(const Eigen::Vector3d& d) const;
  Eigen::Vector3d CellCentre(int cell) const;
};

enum class PriorFrame { kBody, kParent, kWorldUp };

struct DirectionPriorTerm {
  int bone = -1;
  PriorFrame kind = PriorFrame::kBody;
  int frame = -1;         // the body frame used (kBody), or whose lateral axis is used (kParent, kWorldUp)
  bool mirrored = false;  // a right-side bone: x is negated
  int density = -1;       // index into DirectionPrior::densities (shared by a left/right pair)
};

struct DirectionPrior {
  std::vector<DirectionPriorTerm> terms;
  std::vector<std::string> density_names;  // the left (or only) bone's name, per density
  std::vector<SphericalDensity> densities;
  bool empty() const { return densities.empty(); }
};

// The terms a skeleton gets, and the densities they share (not yet fitted).
DirectionPrior PriorLayout(const Skeleton& skeleton);

// `prior`, learned for another template, laid out for `skeleton`, which has that template's bones and maybe more
// (a character's own template): each density taken by name; a flat one, which prefers nothing, for the others.
DirectionPrior CarryPrior(const DirectionPrior& prior, const Skeleton& skeleton);

// A term's bone direction in its frame (unit, mirrored for right bones), or zero when the frame is degenerate.
// bone_vectors: one 3D vector per bone, world axes with Y up.
Eigen::Vector3d PriorDirection(const Skeleton& skeleton, const DirectionPriorTerm& term,
                               const std::vector<Eigen::Vector3d>& bone_vectors);

// The bones a term reads, sorted.
std::vector<int> PriorScope(const Skeleton& skeleton, const DirectionPriorTerm& term);

}  // namespace keysketch
