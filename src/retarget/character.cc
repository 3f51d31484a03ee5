#include "keysketch/retarget/character.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "keysketch/io/file_name.h"
#include "keysketch/io/gltf_character.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/retarget/bvh_character.h"
#include "keysketch/retarget/shape_map.h"

namespace keysketch::retarget {
using io::LowerExtension;

Result<Character> ReadCharacter(const std::string& path) {
  Character character;
  character.path = path;
  const std::string ext = LowerExtension(path);
  if (ext == ".bvh") {
    Result<io::BvhClip> clip = io::ReadBvh(path);
    if (!clip) return Error{clip.error()};
    character.bvh = std::move(*clip);
    character.rig = RigFromBvh(character.bvh);
    return character;
  }
  if (ext != ".glb" && ext != ".gltf") return Error{path + ": not a character file (.glb, .gltf or .bvh)"};
  Result<std::vector<io::GltfSkeletonNode>> nodes = io::ReadGltfSkeleton(path, &character.mesh);
  if (!nodes) return Error{nodes.error()};
  character.gltf = true;
  for (const io::GltfSkeletonNode& node : *nodes) {
    character.rig.bones.push_back({node.name, node.parent, node.node, node.translation, node.rotation, node.scale});
  }
  return character;
}

std::vector<std::string> BundledMapFolders(const std::string& data_dir) {
  return {data_dir + "/rig_maps", data_dir + "/mocap_maps"};
}

Result<BoneMap> CharacterBoneMap(const Character& character, const Skeleton& skeleton, const std::string& map_file,
                                 const std::vector<std::string>& map_folders) {
  if (!map_file.empty()) {
    Result<io::MocapMap> map = io::ReadRigMap(map_file);
    if (!map) return Error{map.error()};
    return ApplyBoneMap(character.rig, skeleton, *map, character.path);
  }
  std::vector<io::MocapMap> maps;
  for (const std::string& folder : map_folders) {
    Result<std::vector<io::MocapMap>> more = io::ReadRigMaps(folder);
    if (!more) return Error{more.error()};
    maps.insert(maps.end(), more->begin(), more->end());
  }
  Result<BoneMap> by_name = ChooseBoneMap(character.rig, skeleton, maps, character.path);
  if (by_name) return by_name;
  // Names no map knows: the tree's shape may still tell the limbs.
  const Facing facing = character.gltf ? Facing::kPlusZ : Facing::kFromFeet;
  Result<BoneMap> by_shape = MapBonesByShape(character.rig, skeleton, character.path, facing);
  // A BVH skeleton's zero pose need not be a body's shape (Bandai Namco's has its legs folded up along the
  // spine); a capture's frames show the body. Nine frames across the clip are read, and the map most of those
  // that read agree on is taken, so that one frame caught mid-stride or mid-kick does not decide.
  if (!by_shape && !character.gltf && character.bvh.frame_count() > 0) {
    std::vector<std::pair<BoneMap, int>> votes;
    const int frames = character.bvh.frame_count(), samples = std::min(frames, 9);
    for (int i = 0; i < samples; ++i) {
      Result<BoneMap> read =
          MapBonesByShape(character.rig, skeleton, character.path, facing,
                          io::BvhWorldPositions(character.bvh, i * (frames - 1) / std::max(samples - 1, 1)));
      if (!read) continue;
      const auto same = std::find_if(votes.begin(), votes.end(),
                                     [&](const auto& v) { return v.first.bone_of_joint == read->bone_of_joint; });
      if (same == votes.end()) {
        votes.emplace_back(std::move(*read), 1);
      } else {
        ++same->second;
      }
    }
    const auto most =
        std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    if (most != votes.end()) by_shape = most->first;
  }
  if (by_shape) return by_shape;
  // "<file>: no bone map knows ...; <why not by shape>; give the bones with --map ..."
  std::string message = by_name.error();
  const std::string advice = "; give the bones with --map (docs/retargeting.md)";
  if (message.size() >= advice.size() && message.compare(message.size() - advice.size(), advice.size(), advice) == 0) {
    message.resize(message.size() - advice.size());
  }
  return Error{message + "; " + by_shape.error().substr(character.path.size() + 2) + advice};
}

Result<std::string> RetargetedFile(const Character& character, const BoneMap& map, const animate::Animation& animation,
                                   const std::string& output) {
  const std::string ext = LowerExtension(output);
  if (character.gltf && ext != ".glb" && ext != ".gltf") {
    return Error{output + ": a glTF character is written as .glb or .gltf"};
  }
  if (!character.gltf && ext != ".bvh") return Error{output + ": a BVH character is written as .bvh"};
  const Eigen::Quaterniond axes = character.gltf ? Eigen::Quaterniond::Identity()  // glTF is Y up by definition
                                                 : BvhRigAxes(character.bvh, animation.skeleton, map);
  Result<RigAnimation> retargeted = Retarget(animation, character.rig, map, axes);
  if (!retargeted) return Error{character.path + ": " + retargeted.error()};
  if (!character.gltf) {
    Result<io::BvhClip> clip = RetargetedBvh(character.bvh, *retargeted, character.path);
    if (!clip) return Error{clip.error()};
    return io::WriteBvh(*clip);
  }
  std::vector<io::NodeTrack> tracks;
  for (int b = 0; b < character.rig.bone_count(); ++b) {
    if (!retargeted->moves[b]) continue;
    io::NodeTrack track{character.rig.bones[b].source, {}, {}};
    bool moved = false;
    for (const RigPose& pose : retargeted->frames) {
      track.rotation.push_back(pose.rotation[b]);
      track.translation.push_back(pose.translation[b]);
      moved |= (pose.translation[b] - character.rig.bones[b].translation).norm() > 0;
    }
    if (!moved) track.translation.clear();
    tracks.push_back(std::move(track));
  }
  for (const io::NodeTrack& track : tracks) {
    for (const Eigen::Quaterniond& q : track.rotation) {
      if (!q.coeffs().allFinite()) return Error{output + ": the retargeted motion comes out as no finite number"};
    }
  }
  return io::GltfWithAnimation(character.path, tracks, retargeted->fps, animation.skeleton.name + " on character",
                               ext == ".glb" ? io::GltfContainer::kBinary : io::GltfContainer::kText);
}

}  // namespace keysketch::retarget
