#include "mocap_fixture.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "keysketch/io/bvh.h"
#include "keysketch/io/mocap_map.h"

namespace keysketch::testing {

std::vector<MocapClipPoses> LoadSharedMocap(const Skeleton& skeleton, int samples, std::string* why) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(KEYSKETCH_SHARED_DATA_DIR) / "mocap";
  std::vector<MocapClipPoses> clips;
  if (!fs::is_directory(folder)) {
    *why = "no shared motion capture at " + folder.string();
    return clips;
  }
  auto maps = io::ReadMocapMaps(std::string(KEYSKETCH_SOURCE_DIR) + "/data/mocap_maps");
  auto die = [](const std::string& message) {
    std::fprintf(stderr, "%s\n", message.c_str());
    std::abort();
  };
  if (!maps) die(maps.error());
  Result<std::vector<std::string>> files = io::ListBvhClips(folder.string());
  if (!files) die(files.error());
  for (const fs::path file : *files) {
    Result<io::BvhClip> clip = io::ReadBvh(file.string());
    if (!clip) die(clip.error());
    Result<io::MocapMap> map = io::SelectMocapMap(*maps, *clip, file.string());
    if (!map) die(map.error());
    MocapClipPoses poses;
    poses.name = fs::relative(file, folder).string();
    const int count = clip->frame_count();
    for (int s = 0; s < samples && count > 0; ++s) {
      const int frame = static_cast<int>((static_cast<long>(s) * (count - 1)) / std::max(1, samples - 1));
      Result<std::vector<Eigen::Vector3d>> joints = io::MapFrame(*clip, *map, frame, skeleton.joint_names);
      if (!joints) die(joints.error());
      poses.frames.push_back(std::move(*joints));
    }
    for (const Bone& bone : skeleton.bones) {
      std::vector<double> lengths;
      for (const auto& f : poses.frames) lengths.push_back((f[bone.child_joint] - f[bone.parent_joint]).norm());
      std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
      poses.bone_lengths.push_back(lengths[lengths.size() / 2]);
    }
    clips.push_back(std::move(poses));
  }
  return clips;
}

}  // namespace keysketch::testing
