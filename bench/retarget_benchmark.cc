// Retargeting speed (docs/retargeting.md): 1000 frames onto a 60-bone character — the template's joints with three
// spine segments, clavicles, hands and feet, and five three-bone fingers on each hand (unmapped: they keep their
// rest pose, but forward kinematics still carries them). Target: ≤ 50 ms.
#include <benchmark/benchmark.h>

#include <random>

#include "keysketch/animate/animation.h"
#include "keysketch/retarget/character.h"
#include "keysketch/retarget/character_pose.h"
#include "keysketch/retarget/retarget.h"
#include "synthetic.h"

namespace keysketch::retarget {
namespace {

struct Setup {
  animate::Animation animation;
  CharacterRig rig;
  BoneMap map;
};

Setup Make() {
  const Skeleton skeleton = testing::LoadBundled("human");
  std::mt19937 random(1);
  std::vector<double> lengths;
  for (const Bone& bone : skeleton.bones) lengths.push_back(bone.rest_length);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 84; ++k) keys.push_back(testing::RandomPose(skeleton, lengths, &random, 2.0));
  animate::AnimationOptions options;  // keys 12 frames apart: frames 0-996
  Setup s{
      *animate::MakeAnimation(skeleton, keys, options), {}, {"bench", std::vector<int>(skeleton.joint_count(), -1)}};
  const std::vector<Eigen::Vector3d> rest = testing::RandomPose(skeleton, lengths, &random, 0.3);
  auto add = [&](const std::string& name, int parent, const Eigen::Vector3d& offset) {
    s.rig.bones.push_back({name, parent, -1, offset, Eigen::Quaterniond::Identity(), 1});
    return s.rig.bone_count() - 1;
  };
  std::vector<Eigen::Vector3d> at(skeleton.joint_count());
  s.map.bone_of_joint[skeleton.root_joint] = add("hips", -1, rest[skeleton.root_joint]);
  at[skeleton.root_joint] = rest[skeleton.root_joint];
  for (const Bone& bone : skeleton.bones) {
    int parent = s.map.bone_of_joint[bone.parent_joint];
    Eigen::Vector3d from = rest[bone.parent_joint];
    const Eigen::Vector3d to = rest[bone.child_joint];
    if (bone.name == "spine") {
      for (int i = 1; i <= 3; ++i) {
        parent = add("spine." + std::to_string(i), parent, (to - from) / 4);
      }
      from = from + 3 * (to - from) / 4;
    }
    s.map.bone_of_joint[bone.child_joint] = add(bone.name, parent, to - from);
  }
  for (const char* wrist : {"l_wrist", "r_wrist"}) {
    for (int finger = 0; finger < 5; ++finger) {
      int parent = s.map.bone_of_joint[skeleton.FindJoint(wrist)];
      for (int i = 0; i < 3; ++i) parent = add("finger", parent, Eigen::Vector3d(0.02, -0.02, 0.01 * finger));
    }
  }
  while (s.rig.bone_count() < 60) add("toe", s.map.bone_of_joint[skeleton.FindJoint("l_ankle")], {0, 0, 0.05});
  return s;
}

void BM_Retarget1000Frames60Bones(benchmark::State& state) {
  const Setup s = Make();
  for (auto _ : state) {
    Result<RigAnimation> out = Retarget(s.animation, s.rig, s.map);
    if (!out || out->frames.size() != 997 || s.rig.bone_count() != 60) state.SkipWithError("wrong result");
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_Retarget1000Frames60Bones)->Unit(benchmark::kMillisecond);

// One frame of the app's orbit view on a character: a Mixamo-named rig (65 bones) whose skinned mesh is its own
// repeated to 23,040 vertices and 11,520 triangles, the size of a game character. Target: well under a 60 fps
// frame (16 ms), as the view poses the frame and the two keys around it.
void BM_PoseCharacterWithMesh(benchmark::State& state) {
  const Skeleton skeleton = testing::LoadBundled("human");
  Result<Character> character = ReadCharacter(KEYSKETCH_SOURCE_DIR "/fuzz/corpus/character/mixamo.glb");
  if (!character) return state.SkipWithError(character.error().c_str());
  io::GltfSkinnedMesh& mesh = character->mesh;
  const io::GltfSkinnedMesh one = mesh;
  for (int copy = 1; copy < 40; ++copy) {
    const int first = static_cast<int>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), one.positions.begin(), one.positions.end());
    mesh.joints.insert(mesh.joints.end(), one.joints.begin(), one.joints.end());
    mesh.weights.insert(mesh.weights.end(), one.weights.begin(), one.weights.end());
    for (auto t : one.triangles) mesh.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
  }
  Result<BoneMap> map = CharacterBoneMap(*character, skeleton, "", BundledMapFolders(KEYSKETCH_SOURCE_DIR "/data"));
  if (!map) return state.SkipWithError(map.error().c_str());
  Result<CharacterPoser> poser = CharacterPoser::Create(std::move(*character), std::move(*map), skeleton);
  std::mt19937 random(2);
  const std::vector<Eigen::Vector3d> pose = testing::RandomStandingHuman(skeleton, &random, 0.8);
  for (auto _ : state) {
    Result<PosedCharacter> posed = poser->Pose(pose);
    if (!posed || posed->vertices.size() != 23040) state.SkipWithError("wrong result");
    benchmark::DoNotOptimize(posed);
  }
}
BENCHMARK(BM_PoseCharacterWithMesh)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace keysketch::retarget

BENCHMARK_MAIN();
