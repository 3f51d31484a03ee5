// A character file as the command line and the app take it: a BVH skeleton or a glTF character (.glb, .gltf),
// read as a rig, and the retargeted animation written in the character's own format (docs/retargeting.md).
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/result.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/gltf_character.h"
#include "keysketch/retarget/character_rig.h"
#include "keysketch/retarget/retarget.h"

namespace keysketch::retarget {

struct Character {
  std::string path;
  bool gltf = false;  // else BVH
  CharacterRig rig;
  io::BvhClip bvh;           // a BVH character's file, whose hierarchy and channels the output keeps
  io::GltfSkinnedMesh mesh;  // a glTF character's skinned mesh (joints are rig bones), to draw; may be empty
};

// By the extension, any case: .bvh, .glb, .gltf. Messages name the file.
Result<Character> ReadCharacter(const std::string& path);

// The folders of bone maps that come with KeySketch, under its `data` folder: rig families, then motion capture.
std::vector<std::string> BundledMapFolders(const std::string& data_dir);

// The bone map for a character: `map_file` when given (the joint-map format), else the map in `map_folders` whose
// bone names the rig has (retarget/bone_map.h).
Result<BoneMap> CharacterBoneMap(const Character& character, const Skeleton& skeleton, const std::string& map_file,
                                 const std::vector<std::string>& map_folders);

// Retargets `animation` onto the character and returns the file's bytes: a BVH character as .bvh, a glTF one as
// .glb (`binary`) or .gltf. `output` names the file written, for messages; a format the character cannot give (a
// BVH skeleton has no mesh to put in a .glb) is refused.
Result<std::string> RetargetedFile(const Character& character, const BoneMap& map, const animate::Animation& animation,
                                   const std::string& output);

}  // namespace keysketch::retarget
