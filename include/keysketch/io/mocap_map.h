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
  std::string name;              // e.g. "cmu-hahne"
  std::string template_name;     // e.g. "human"
  double metres_per_unit = 1.0;  // e.g. 0.0254 for inches
  char up_axis = 'Y';            // 'Y' or 'Z' (right-handed)
  NonRootTranslation non_root = NonRootTranslation::kReplaceOffset;
  // template joint name → source joint name.
  std::vector<std::pair<std::string, std::string>> joints;
};

// Reads one joint map (JSON, docs/mocap-maps.md); messages name the file and the JSON pointer, e.g.
// "bandai.json: /metres_per_unit: must be a positive number".
Result<MocapMap> ReadMocapMap(const std::string& path);
// Same, from JSON text; `name` stands in for the file name in messages.
Result<MocapMap> ParseMocapMap(const std::string& text, const std::string& name);
// The .bvh clips at `path`: the file itself, or every .bvh under a folder (recursively), sorted. Fails when the path
// does not exist or holds no clip.
Result<std::vector<std::string>> ListBvhClips(const std::string& path);

// Every *.json map in a folder, sorted by name.
Result<std::vector<MocapMap>> ReadMocapMaps(const std::string& folder);

// A character rig's bone map (data/rig_maps, docs/retargeting.md): the same format, template joint ← rig bone, with
// the unit, up axis and translation rule optional (a rig's rest pose gives its size and axes). A mocap map reads as
// a rig map too, so a CMU or Bandai skeleton can be a character.
Result<MocapMap> ReadRigMap(const std::string& path);
Result<MocapMap> ParseRigMap(const std::string& text, const std::string& name);
Result<std::vector<MocapMap>> ReadRigMaps(const std::string& folder);

// The map whose source joints all exist in the clip (exact, case-sensitive names; End Sites do not count). If
// several fit, the one mapping the most joints wins; a tie is an error naming both maps, since it means two
// conventions cannot be told apart. Failure names the clip, lists its first joint names and the nearest map's
// missing joints, e.g. "clip.bvh: no joint map fits skeleton (Root, ...; 22 joints); nearest is meta, which lacks ...".
Result<MocapMap> SelectMocapMap(const std::vector<MocapMap>& maps, const BvhClip& clip, const std::string& clip_name);

// A point in file units and file axes → metres, Y up, right-handed: scales by metres_per_unit and, for Z-up maps,
// turns (x, y, z) into (x, z, −y) (a rotation about X, so the figure's left stays its left).
Eigen::Vector3d MetresYUpFromFile(const MocapMap& map, const Eigen::Vector3d& file_point);

// Template joint positions in metres, Y up, X right, Z towards the viewer of a front view (right-handed) for
// frame `frame`. Returns one point per template joint, in the order of `template_joints` (names); a template
// joint missing from the map is an error.
Result<std::vector<Eigen::Vector3d>> MapFrame(const BvhClip& clip, const MocapMap& map, int frame,
                                              const std::vector<std::string>& template_joints);

}  // namespace keysketch::io
