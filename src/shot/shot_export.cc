#include "keysketch/shot/shot_export.h"

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/bvh_export.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/file_name.h"
#include "keysketch/retarget/character.h"

namespace keysketch {
Result<ShotAnimation> AnimateShot(const Skeleton& skeleton, const io::Project& project, const ShotResult& result,
                                  const ShotExportOptions& options, const std::string& name) {
  ShotAnimation out;
  std::vector<std::vector<Eigen::Vector3d>> joints;
  animate::AnimationOptions animation;
  animation.fps = options.fps > 0 ? options.fps : project.fps;
  animation.root_path = options.root_path;
  for (size_t k = 0; k < result.keyframes.size(); ++k) {
    if (!result.keyframes[k].posed) {
      out.left_out.push_back(static_cast<int>(k));
      continue;
    }
    joints.push_back(result.keyframes[k].optimized);
    animation.key_frames.push_back(project.keyframes[k].frame);
  }
  if (joints.empty()) {
    // Why the first keyframe has none says what to fix: the output is not the problem.
    const std::string why = result.keyframes.empty() || result.keyframes[0].problem.empty()
                                ? ""
                                : " (keyframe 1: " + result.keyframes[0].problem + ")";
    return Error{name + ": nothing to export: no keyframe has a pose yet" + why};
  }
  const int first = options.first_frame.value_or(animation.key_frames.front());
  const int last = options.last_frame.value_or(animation.key_frames.back());
  if (first > last || first < animation.key_frames.front() || last > animation.key_frames.back()) {
    return Error{name + ": frames " + std::to_string(first) + "–" + std::to_string(last) +
                 " are not within the animation, frames " + std::to_string(animation.key_frames.front()) + "–" +
                 std::to_string(animation.key_frames.back())};
  }
  Result<animate::Animation> made = animate::MakeAnimation(skeleton, joints, animation);
  if (!made) return Error{name + ": " + made.error()};
  out.animation = std::move(*made);
  // A range inside the keys: cut after the whole animation is made, so its frames are the whole one's.
  if (first != animation.key_frames.front() || last != animation.key_frames.back()) {
    out.animation = animate::CutAnimation(out.animation, first, last);
  }
  return out;
}

bool IsAnimationFile(const std::string& path) {
  const std::string ext = io::LowerExtension(path);
  return ext == ".bvh" || ext == ".glb" || ext == ".gltf";
}

Result<std::string> AnimationFileBytes(const animate::Animation& animation, const std::string& path,
                                       const retarget::CharacterPoser* character, const io::GltfOptions& gltf) {
  const std::string ext = io::LowerExtension(path);
  if (!IsAnimationFile(path)) {
    return Error{path + ": not an animation file name (.bvh, .glb or .gltf)"};
  }
  if (character) return retarget::RetargetedFile(character->character(), character->map(), animation, path);
  if (ext == ".bvh") {
    // Every number the file holds, checked before it is written: a "-nan" in a BVH is a file no reader takes.
    const io::BvhClip clip = io::AnimationToBvhClip(animation);
    bool finite = clip.motion.allFinite();
    for (const io::BvhJoint& joint : clip.joints) finite = finite && joint.offset.allFinite();
    if (!finite) return Error{path + ": the animation's motion comes out as no finite number; nothing was written"};
    return io::WriteBvh(clip);
  }
  Result<std::string> bytes =
      io::AnimationToGltf(animation, ext == ".glb" ? io::GltfContainer::kBinary : io::GltfContainer::kText, gltf);
  if (!bytes) return Error{path + ": " + bytes.error()};
  return bytes;
}

Result<std::unique_ptr<retarget::CharacterPoser>> ReadCharacterPoser(const std::string& path,
                                                                     const std::string& map_path,
                                                                     const Skeleton& skeleton) {
  Result<retarget::Character> character = retarget::ReadCharacter(path);
  if (!character) return Error{character.error()};
  Result<retarget::BoneMap> map = retarget::CharacterBoneMap(*character, skeleton, map_path,
                                                             retarget::BundledMapFolders(io::DataFolder() + "/data"));
  if (!map) return Error{map.error()};
  Result<retarget::CharacterPoser> poser =
      retarget::CharacterPoser::Create(std::move(*character), std::move(*map), skeleton);
  if (!poser) return Error{path + ": " + poser.error()};
  return std::make_unique<retarget::CharacterPoser>(std::move(*poser));
}

}  // namespace keysketch
