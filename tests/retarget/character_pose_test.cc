// The character the app draws, checked against what must hold whatever the code does: every template bone's
// direction shown by the rig bones that drive it, the rig's root on the template's root at the drawing's size, and
// each vertex that one bone carries alone at its bind distance from that bone (a Blender-made Mixamo character with
// a skinned mesh; a Z-up motion-capture skeleton from BVH).
#include "keysketch/retarget/character_pose.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <random>

#include "keysketch/retarget/retarget.h"
#include "synthetic.h"

namespace keysketch::retarget {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

double DegreesBetween(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
}

CharacterPoser PoserFor(const std::string& path, const Skeleton& skeleton) {
  Result<Character> character = ReadCharacter(path);
  EXPECT_TRUE(character) << character.error();
  Result<BoneMap> map = CharacterBoneMap(*character, skeleton, "", BundledMapFolders(KEYSKETCH_SOURCE_DIR "/data"));
  EXPECT_TRUE(map) << map.error();
  Result<CharacterPoser> poser = CharacterPoser::Create(std::move(*character), std::move(*map), skeleton);
  EXPECT_TRUE(poser) << poser.error();
  return std::move(*poser);
}

// Each rig bone's origin in the posed character.
std::vector<Vector3d> Origins(const PosedCharacter& posed, int bone_count) {
  std::vector<Vector3d> origins(bone_count, Vector3d::Constant(std::nan("")));
  for (const PosedCharacter::Bone& b : posed.bones) origins[b.rig_bone] = b.to;
  return origins;
}

// Poses in pixels, far from the origin, as the app's keyframes are.
std::vector<Vector3d> DrawnPose(const Skeleton& skeleton, std::mt19937* random) {
  std::vector<double> lengths;
  for (const Bone& bone : skeleton.bones) lengths.push_back(180 * bone.rest_length);
  std::vector<Vector3d> joints = testing::RandomStandingHuman(skeleton, random, 0.8);
  for (Vector3d& p : joints) p = 180 * p + Vector3d(640, -400, 30);
  return joints;
}

void ExpectBonesFollow(const CharacterPoser& poser, const std::vector<Vector3d>& joints, const PosedCharacter& posed) {
  const Skeleton& skeleton = poser.skeleton();
  const CharacterRig& rig = poser.character().rig;
  const std::vector<Vector3d> origins = Origins(posed, rig.bone_count());
  const int root = poser.map().bone_of_joint[skeleton.root_joint];
  EXPECT_LT((origins[root] - joints[skeleton.root_joint]).norm(), 1e-9) << "the rig's root on the template's";
  // The size: the rig's mapped rest distances summed against the drawing's bones summed (the retarget's own
  // measure, computed here from the rest pose).
  const RigWorld rest = WorldOf(rig, RestPose(rig));
  const std::vector<int>& at = poser.map().bone_of_joint;
  double rig_size = 0, drawn_size = 0;
  for (const Bone& bone : skeleton.bones) {
    rig_size += (rest.origin[at[bone.child_joint]] - rest.origin[at[bone.parent_joint]]).norm();
    drawn_size += (joints[bone.child_joint] - joints[bone.parent_joint]).norm();
  }
  double worst = 0;
  int rigid = 0;
  for (const DrivenBone& d : DrivenBones(rig, skeleton, poser.map())) {
    if (d.chain.empty()) continue;
    const Bone& bone = skeleton.bones[d.template_bone];
    worst = std::max(worst, DegreesBetween(joints[bone.child_joint] - joints[bone.parent_joint],
                                           origins[d.end] - origins[d.chain.front()]));
    // A chain of one rig bone is rigid: its length is its rest length at the drawing's size.
    if (d.chain.size() == 1 && d.chain.front() == at[bone.parent_joint]) {
      ++rigid;
      EXPECT_NEAR((origins[d.end] - origins[d.chain.front()]).norm() * rig_size / drawn_size,
                  (rest.origin[d.end] - rest.origin[d.chain.front()]).norm(), 1e-9 * rig_size)
          << rig.bones[d.end].name;
    }
  }
  EXPECT_LT(worst, 1e-6) << "degrees";
  EXPECT_GE(rigid, 6) << "the limbs' rigid bones";
}

TEST(CharacterPose, AMixamoCharactersBonesAndSkinFollowTheDrawnPose) {
  const Skeleton human = testing::LoadBundled("human");
  const CharacterPoser poser = PoserFor(KEYSKETCH_SOURCE_DIR "/fuzz/corpus/character/mixamo.glb", human);
  const io::GltfSkinnedMesh& mesh = poser.character().mesh;
  ASSERT_FALSE(mesh.triangles.empty()) << "the file's skinned mesh";
  const CharacterRig& rig = poser.character().rig;
  const RigWorld rest = WorldOf(rig, RestPose(rig));
  std::mt19937 random(3);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<Vector3d> joints = DrawnPose(human, &random);
    Result<PosedCharacter> posed = poser.Pose(joints);
    ASSERT_TRUE(posed) << posed.error();
    ExpectBonesFollow(poser, joints, *posed);
    ASSERT_EQ(posed->vertices.size(), mesh.positions.size());
    ASSERT_TRUE(posed->triangles && *posed->triangles == mesh.triangles);
    // A vertex one bone carries alone keeps its distance from that bone's origin (the bind pose's, in the rig's
    // units, over the rig's size against the drawing's: one ratio for every such vertex).
    const std::vector<Vector3d> origins = Origins(*posed, rig.bone_count());
    std::vector<double> ratios;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      int b = -1;
      for (int c = 0; c < 4; ++c) {
        if (mesh.weights[v][c] > 0.9999) b = mesh.joints[v][c];
      }
      if (b < 0) continue;
      const double bind = (mesh.positions[v].cast<double>() - rest.origin[b]).norm();
      const double now = (posed->vertices[v] - origins[b]).norm();
      if (bind > 1e-3 * rest.scale[b]) ratios.push_back(bind / now);
    }
    ASSERT_GT(ratios.size(), 20u) << "vertices that one bone carries";
    const auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
    EXPECT_NEAR(*lo / *hi, 1, 1e-4);
  }
}

TEST(CharacterPose, AZUpCaptureSkeletonStandsAsTheDrawing) {
  const fs::path bvh = fs::path(KEYSKETCH_SHARED_DATA_DIR) / "mocap" / "meta" / "twirling.bvh";
  if (!fs::exists(bvh)) GTEST_SKIP() << "SKIPPED LOUDLY: the shared motion capture is absent (" << bvh << ")";
  const Skeleton human = testing::LoadBundled("human");
  const CharacterPoser poser = PoserFor(bvh.string(), human);
  EXPECT_TRUE(poser.character().mesh.triangles.empty());
  std::mt19937 random(4);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<Vector3d> joints = DrawnPose(human, &random);
    Result<PosedCharacter> posed = poser.Pose(joints);
    ASSERT_TRUE(posed) << posed.error();
    EXPECT_TRUE(posed->vertices.empty());
    ExpectBonesFollow(poser, joints, *posed);
  }
}

TEST(CharacterPose, APoseOfTheWrongSizeIsRefused) {
  const Skeleton human = testing::LoadBundled("human");
  const CharacterPoser poser = PoserFor(KEYSKETCH_SOURCE_DIR "/fuzz/corpus/character/mixamo.glb", human);
  Result<PosedCharacter> posed = poser.Pose(std::vector<Vector3d>(3, Vector3d::Zero()));
  ASSERT_FALSE(posed);
  EXPECT_EQ(posed.error(), "the pose has 3 joints; template human has 15");
}

}  // namespace
}  // namespace keysketch::retarget
