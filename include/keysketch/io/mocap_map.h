// Joint maps: how a motion-capture skeleton convention maps onto a template (template joint ← source joint), and
// the unit and up axis of that convention. One small JSON file per convention (docs/mocap-maps.md); the right map
// for a clip is chosen by its joint names.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/io/bvh.h"

namespace keysketch::io {

struct MocapMap {
  std::string name;                      // e.g. "cmu-hahne"
  std::string template_name;             // e.g. "human"
  double metres_per_unit = 1.0;          // e.g. 0.0254 for inches
  char up_axis = 'Y';                    // 'Y' or 'Z' (right-handed)
  NonRootTranslation non_root = NonRootTranslation::kReplaceOffset;
  // template joint name → source joint name.
  std::vector<std::pair<std::string, std::string>> joints;
};

Result<MocapMap> ReadMocapMap(const std::string& path);
// Every *.json map in a folder, sorted by name.
Result<std::vector<MocapMap>> ReadMocapMaps(const std::string& folder);

// The map whose source joints all exist in the clip (the first in `maps` order if several do).
// Failure names the clip and lists its first joint names, e.g. "clip.bvh: no joint map fits skeleton (Root, ...)".
Result<MocapMap> SelectMocapMap(const std::vector<MocapMap>& maps, const BvhClip& clip, const std::string& clip_name);

// Template joint positions in metres, Y up, X right, Z towards the viewer of a front view (right-handed) for
// frame `frame`. Returns one point per template joint, in the order of `template_joints` (names); a template
// joint missing from the map is an error.
Result<std::vector<Eigen::Vector3d>> MapFrame(const BvhClip& clip, const MocapMap& map, int frame,
                                              const std::vector<std::string>& template_joints);

}  // namespace keysketch::io
