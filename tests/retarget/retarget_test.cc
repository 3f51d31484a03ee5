// Retargeting checked against ground truth: motion capture mapped onto the template and driven back onto the
// capture's own skeleton must point every limb bone as the capture did; rigs with rolls, an A-pose, extra spine
// segments and twist bones must point every template bone exactly, with bones the template does not know at rest.
#include "keysketch/retarget/retarget.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <random>
#include <set>

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/retarget/bvh_character.h"
#include "keysketch/retarget/character.h"
#include "keysketch/retarget/shape_map.h"
#include "synthetic.h"

namespace keysketch::retarget {
namespace {

namespace fs = std::filesystem;
using Eigen::Quaterniond;
using Eigen::Vector3d;

double DegreesBetween(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
}

int FindJoint(const io::BvhClip& clip, const std::string& name) {
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    if (clip.joints[j].name == name && !clip.joints[j].end_site) return static_cast<int>(j);
  }
  return -1;
}

// One clip per convention: CMU (Hahne's names), Bandai Namco (centimetres), Meta (inches, Z up).
const char* kClips[] = {"cmu/cmu131_01_start_walk_stop.bvh", "bandai/dataset-1_punch_normal_001.bvh",
                        "meta/twirling.bvh"};

TEST(Retarget, MotionCaptureDrivenBackOntoItsOwnSkeletonPointsEveryLimbAsCaptured) {
  const fs::path mocap = fs::path(KEYSKETCH_SHARED_DATA_DIR) / "mocap";
  if (!fs::exists(mocap)) GTEST_SKIP() << "SKIPPED LOUDLY: the shared motion capture is absent (" << mocap << ")";
  const Skeleton skeleton = testing::LoadBundled("human");
  Result<std::vector<io::MocapMap>> maps = io::ReadMocapMaps(KEYSKETCH_SOURCE_DIR "/data/mocap_maps");
  ASSERT_TRUE(maps) << maps.error();
  for (const char* name : kClips) {
    SCOPED_TRACE(name);
    Result<io::BvhClip> clip = io::ReadBvh((mocap / name).string());
    ASSERT_TRUE(clip) << clip.error();
    Result<io::MocapMap> map = io::SelectMocapMap(*maps, *clip, name);
    ASSERT_TRUE(map) << map.error();
    // Ten keys 12 frames apart, from capture frames 15 apart: the rig's frames between keys are in-betweens.
    std::vector<std::vector<Vector3d>> keys;
    std::vector<int> source_frames;
    for (int k = 0; k < 10; ++k) {
      source_frames.push_back(k * std::min(15, clip->frame_count() / 10));
      Result<std::vector<Vector3d>> joints = io::MapFrame(*clip, *map, source_frames.back(), skeleton.joint_names);
      ASSERT_TRUE(joints) << joints.error();
      keys.push_back(*joints);
    }
    animate::AnimationOptions options;
    options.scale = 1;
    Result<animate::Animation> animation = animate::MakeAnimation(skeleton, keys, options);
    ASSERT_TRUE(animation) << animation.error();

    const CharacterRig rig = RigFromBvh(*clip);
    Result<BoneMap> bones = ApplyBoneMap(rig, skeleton, *map, name);
    ASSERT_TRUE(bones) << bones.error();
    Result<RigAnimation> retargeted = Retarget(*animation, rig, *bones, BvhRigAxes(*clip, skeleton, *bones));
    ASSERT_TRUE(retargeted) << retargeted.error();
    ASSERT_EQ(retargeted->frames.size(), 109u);
    Result<io::BvhClip> out = RetargetedBvh(*clip, *retargeted, name);
    ASSERT_TRUE(out) << out.error();
    // Through the file and back: the project's BVH reader and forward kinematics, not the retargeter's.
    Result<io::BvhClip> read = io::ParseBvh(io::WriteBvh(*out), "retargeted.bvh");
    ASSERT_TRUE(read) << read.error();
    ASSERT_EQ(read->joints.size(), clip->joints.size());
    for (size_t j = 0; j < clip->joints.size(); ++j) EXPECT_EQ(read->joints[j].name, clip->joints[j].name);

    double worst = 0;
    int compared = 0;
    for (int k = 0; k < 10; ++k) {
      const std::vector<Vector3d> captured = io::BvhWorldPositions(*clip, source_frames[k], map->non_root);
      const std::vector<Vector3d> shown = io::BvhWorldPositions(*read, 12 * k);
      for (const auto& [joint, source] : map->joints) {
        // Each mapped joint whose parent in the capture is also mapped: a limb bone of the capture itself.
        const int child = FindJoint(*clip, source);
        const int parent = clip->joints[child].parent;
        if (parent < 0) continue;
        bool parent_mapped = false;
        for (const auto& entry : map->joints) parent_mapped |= entry.second == clip->joints[parent].name;
        if (!parent_mapped) continue;
        worst = std::max(worst, DegreesBetween(captured[child] - captured[parent], shown[child] - shown[parent]));
        ++compared;
      }
    }
    EXPECT_GE(compared, 60);
    EXPECT_LT(worst, 1.0) << "degrees, the worst limb bone";
  }
}

// A rig built here: the template's joints as bones, with two extra spine segments, a twist bone in each upper
// arm, fingers and toes, every bone turned about itself by a random roll, and the arms hanging 45° down (an
// A-pose). World positions come from its own forward kinematics below, not the retargeter's.
struct TestRig {
  CharacterRig rig;
  BoneMap map;
  std::vector<bool> template_knows;  // per bone: at a template joint or on a chain between two
};

TestRig MakeTestRig(const Skeleton& skeleton, std::mt19937* random) {
  TestRig out;
  std::vector<Vector3d> joints(skeleton.joint_count(), Vector3d(0, 1, 0));
  for (const Bone& bone : skeleton.bones) {
    const int b = skeleton.FindBone(bone.name);
    Vector3d direction = skeleton.rest_pose.direction[b];
    if (bone.name.find("arm") != std::string::npos) direction = Vector3d(direction.x(), -std::abs(direction.x()), 0);
    joints[bone.child_joint] = joints[bone.parent_joint] + bone.rest_length * 100 * direction.normalized();
  }
  std::vector<Vector3d> world_origin;
  std::vector<Quaterniond> world_rotation;
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  auto add = [&](const std::string& name, int parent, const Vector3d& at, bool known) {
    // A roll: the bone's frame turned about a random axis, as rigs made in different packages differ.
    const Quaterniond world(Eigen::AngleAxisd(angle(*random), Vector3d::Random().normalized()));
    RigBone bone;
    bone.name = name;
    bone.parent = parent;
    const Quaterniond parent_rotation = parent < 0 ? Quaterniond::Identity() : world_rotation[parent];
    const Vector3d parent_origin = parent < 0 ? Vector3d::Zero() : world_origin[parent];
    bone.translation = parent_rotation.conjugate() * (at - parent_origin);
    bone.rotation = parent_rotation.conjugate() * world;
    out.rig.bones.push_back(bone);
    world_origin.push_back(at);
    world_rotation.push_back(world);
    out.template_knows.push_back(known);
    return out.rig.bone_count() - 1;
  };
  out.map.name = "test";
  out.map.bone_of_joint.assign(skeleton.joint_count(), -1);
  const int root = skeleton.root_joint;
  out.map.bone_of_joint[root] = add("hips", -1, joints[root], true);
  for (const Bone& bone : skeleton.bones) {
    int parent = out.map.bone_of_joint[bone.parent_joint];
    const Vector3d from = joints[bone.parent_joint], to = joints[bone.child_joint];
    if (bone.name == "spine") {  // two extra segments
      parent = add("spine.001", parent, from + (to - from) / 3, true);
      parent = add("spine.002", parent, from + 2 * (to - from) / 3, true);
    }
    if (bone.name.find("forearm") != std::string::npos) {  // a twist bone halfway down the upper arm, hung from it
      const int shoulder = skeleton.bones[bone.parent_bone].parent_joint;
      add(bone.name + "_twist", out.map.bone_of_joint[shoulder], (joints[shoulder] + from) / 2, false);
    }
    out.map.bone_of_joint[bone.child_joint] = add("bone_" + skeleton.joint_names[bone.child_joint], parent, to, true);
  }
  for (int j = 0; j < skeleton.joint_count(); ++j) {  // a finger or toe at every leaf
    bool leaf = true;
    for (const Bone& bone : skeleton.bones) leaf &= bone.parent_joint != j;
    if (leaf) add("tip_" + skeleton.joint_names[j], out.map.bone_of_joint[j], joints[j] + Vector3d(3, -4, 2), false);
  }
  return out;
}

std::vector<Vector3d> Origins(const CharacterRig& rig, const RigPose& pose) {
  std::vector<Eigen::Affine3d> world(rig.bone_count());
  std::vector<Vector3d> origins;
  for (int b = 0; b < rig.bone_count(); ++b) {
    Eigen::Affine3d local = Eigen::Translation3d(pose.translation[b]) * pose.rotation[b];
    world[b] = rig.bones[b].parent < 0 ? local : world[rig.bones[b].parent] * local;
    origins.push_back(world[b].translation());
  }
  return origins;
}

TEST(Retarget, RigsWithRollsAnAPoseAndExtraBonesPointEveryTemplateBone) {
  std::mt19937 random(7);
  for (const char* name : {"human", "stick"}) {
    SCOPED_TRACE(name);
    const Skeleton skeleton = testing::LoadBundled(name);
    const TestRig test = MakeTestRig(skeleton, &random);
    std::vector<std::vector<Vector3d>> keys;
    std::vector<double> lengths;
    for (const Bone& bone : skeleton.bones) lengths.push_back(bone.rest_length);
    for (int k = 0; k < 6; ++k) keys.push_back(testing::RandomPose(skeleton, lengths, &random, 2.0));
    animate::AnimationOptions options;
    options.frame_step = 5;
    Result<animate::Animation> animation = animate::MakeAnimation(skeleton, keys, options);
    ASSERT_TRUE(animation) << animation.error();
    Result<RigAnimation> retargeted = Retarget(*animation, test.rig, test.map);
    ASSERT_TRUE(retargeted) << retargeted.error();
    EXPECT_TRUE(retargeted->rotation.isApprox(Quaterniond::Identity(), 1e-12)) << "the rig faces as the template";
    const std::vector<DrivenBone> driven = DrivenBones(test.rig, skeleton, test.map);
    const RigPose rest = RestPose(test.rig);
    double worst = 0;
    for (int f = 0; f < static_cast<int>(retargeted->frames.size()); ++f) {
      const RigPose& pose = retargeted->frames[f];
      const std::vector<Vector3d> origins = Origins(test.rig, pose);
      const std::vector<Vector3d> joints = animate::JointPositions(skeleton, animate::SampleAnimation(*animation, f));
      for (const DrivenBone& d : driven) {
        if (d.chain.empty()) continue;
        const Bone& bone = skeleton.bones[d.template_bone];
        worst = std::max(worst, DegreesBetween(joints[bone.child_joint] - joints[bone.parent_joint],
                                               origins[d.end] - origins[d.chain.front()]));
      }
      for (int b = 0; b < test.rig.bone_count(); ++b) {
        if (test.template_knows[b]) continue;
        EXPECT_NEAR(std::abs(pose.rotation[b].dot(rest.rotation[b])), 1, 1e-12) << test.rig.bones[b].name;
      }
    }
    EXPECT_LT(worst, 1e-6) << "degrees";
  }
}

// The shape of the tree gives the same bones as the names do: on the rig built above (A-pose, rolls, twist bones,
// fingertips), for `human` and for `stick`, and on CMU's skeleton (T-pose, Y up, facing +Z, a spine of several bones, hands
// with fingers), with its joint map as the truth.
TEST(Retarget, TheTreesShapeFindsTheBonesTheNamesDo) {
  std::mt19937 random(5);
  const Skeleton human_skeleton = testing::LoadBundled("human");
  const TestRig test = MakeTestRig(human_skeleton, &random);
  for (const char* name : {"human", "stick"}) {  // a human rig driven by either template
    SCOPED_TRACE(name);
    const Skeleton skeleton = testing::LoadBundled(name);
    Result<BoneMap> shape = MapBonesByShape(test.rig, skeleton, "test.glb");
    ASSERT_TRUE(shape) << shape.error();
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      const int truth = test.map.bone_of_joint[human_skeleton.FindJoint(skeleton.joint_names[j])];
      EXPECT_EQ(test.rig.bones[shape->bone_of_joint[j]].name, test.rig.bones[truth].name) << skeleton.joint_names[j];
    }
  }
  // Every clip of the shared motion capture (CMU's BVH and ASF skeletons; Bandai Namco, whose zero pose is no
  // body's shape; Meta, Z up) as a BVH character: no convention says which way they stand or face.
  const fs::path mocap = fs::path(KEYSKETCH_SHARED_DATA_DIR) / "mocap";
  if (!fs::exists(mocap)) GTEST_SKIP() << "SKIPPED LOUDLY: the shared motion capture is absent (" << mocap << ")";
  const Skeleton human = testing::LoadBundled("human");
  Result<std::vector<io::MocapMap>> maps = io::ReadMocapMaps(KEYSKETCH_SOURCE_DIR "/data/mocap_maps");
  ASSERT_TRUE(maps) << maps.error();
  std::set<std::vector<std::string>> seen;  // the skeletons: their joint names
  std::vector<fs::path> clips;
  for (const auto& entry : fs::recursive_directory_iterator(mocap)) {
    if (entry.path().extension() == ".bvh") clips.push_back(entry.path());
  }
  std::sort(clips.begin(), clips.end());
  for (const fs::path& clip_path : clips) {
    Result<io::BvhClip> clip = io::ReadBvh(clip_path.string());
    ASSERT_TRUE(clip) << clip.error();
    const CharacterRig rig = RigFromBvh(*clip);
    std::vector<std::string> names;
    for (const RigBone& b : rig.bones) names.push_back(b.name);
    seen.insert(names);
    SCOPED_TRACE(clip_path.string());
    Result<io::MocapMap> map = io::SelectMocapMap(*maps, *clip, clip_path.string());
    ASSERT_TRUE(map) << map.error();
    Result<BoneMap> named = ApplyBoneMap(rig, human, *map, "capture.bvh");
    ASSERT_TRUE(named) << named.error();
    // As a character with no bone maps to go by: the product's own path to the shape map.
    Result<Character> character = ReadCharacter(clip_path.string());
    ASSERT_TRUE(character) << character.error();
    Result<BoneMap> shape = CharacterBoneMap(*character, human, "", {});
    ASSERT_TRUE(shape) << shape.error();
    EXPECT_EQ(shape->name, "by the tree's shape");
    for (int j = 0; j < human.joint_count(); ++j) {
      const std::string& found = rig.bones[shape->bone_of_joint[j]].name;
      const std::string& truth = rig.bones[named->bone_of_joint[j]].name;
      if (human.joint_names[j] == "neck" && found != truth) {
        // CMU's BVH neck starts with a joint of no length at the chest (lowerneck, the map's choice) and goes on
        // from level with the shoulders (Neck, where Mixamo's map puts it): either is the neck's base. CMU's ASF
        // skeleton has no neck bone: its map takes the clavicles' origin, hung from the thorax beside the head and
        // in line with it; the shape takes the thorax.
        const int n = named->bone_of_joint[j], s = shape->bone_of_joint[j];
        const int head = named->bone_of_joint[human.FindJoint("head")];
        EXPECT_TRUE((rig.IsAbove(n, s) && rig.IsAbove(s, head)) || (s == rig.bones[n].parent && rig.IsAbove(s, head)))
            << found << " for " << truth;
        continue;
      }
      EXPECT_EQ(found, truth) << human.joint_names[j];
    }
  }
  EXPECT_GE(seen.size(), 3u);
}

// A BVH skeleton whose feet have no toes cannot say which way it faces: refused, not read mirrored.
TEST(Retarget, AToelessBvhSkeletonIsRefusedNotReadMirrored) {
  std::mt19937 random(5);
  const Skeleton human = testing::LoadBundled("human");
  TestRig test = MakeTestRig(human, &random);
  // The same rig with everything below the ankles cut off.
  CharacterRig toeless;
  std::vector<int> index(test.rig.bone_count(), -1);
  const int ankles[] = {test.map.bone_of_joint[human.FindJoint("l_ankle")],
                        test.map.bone_of_joint[human.FindJoint("r_ankle")]};
  for (int b = 0; b < test.rig.bone_count(); ++b) {
    RigBone bone = test.rig.bones[b];
    if (bone.parent >= 0 && index[bone.parent] < 0) continue;
    if (std::any_of(std::begin(ankles), std::end(ankles), [&](int a) { return test.rig.IsAbove(a, b); })) continue;
    bone.parent = bone.parent >= 0 ? index[bone.parent] : -1;
    index[b] = toeless.bone_count();
    toeless.bones.push_back(bone);
  }
  Result<BoneMap> as_gltf = MapBonesByShape(toeless, human, "toeless.glb", Facing::kPlusZ);
  EXPECT_TRUE(as_gltf) << as_gltf.error();
  Result<BoneMap> as_bvh = MapBonesByShape(toeless, human, "toeless.bvh", Facing::kFromFeet);
  ASSERT_FALSE(as_bvh);
  EXPECT_EQ(as_bvh.error(),
            "toeless.bvh: its limbs cannot be told by the tree's shape (its feet have no toes to tell its front from "
            "its back)");
}

// A rig with toes is read by its shape whichever way it faces in its rest pose: turned about the vertical by any
// angle (a glTF character exported facing -Z or sideways), its left is still its left.
TEST(Retarget, ARigWithToesIsReadWhicheverWayItFaces) {
  std::mt19937 random(11);
  const Skeleton human = testing::LoadBundled("human");
  TestRig test = MakeTestRig(human, &random);
  const RigWorld rest = WorldOf(test.rig, RestPose(test.rig));
  for (const char* ankle : {"l_ankle", "r_ankle"}) {  // a toe 14 units forward of each ankle, as a foot has
    const int a = test.map.bone_of_joint[human.FindJoint(ankle)];
    RigBone toe{std::string("toe_") + ankle, a, -1, rest.rotation[a].conjugate() * Vector3d(0, -3, 14),
                Quaterniond::Identity(),     1};
    test.rig.bones.push_back(toe);
  }
  for (double turn_deg : {0.0, 180.0, 90.0, -90.0, 33.0}) {
    SCOPED_TRACE(turn_deg);
    CharacterRig turned = test.rig;
    const Quaterniond turn(Eigen::AngleAxisd(turn_deg * std::numbers::pi / 180, Vector3d::UnitY()));
    for (RigBone& bone : turned.bones) {
      if (bone.parent >= 0) continue;
      bone.translation = turn * bone.translation;
      bone.rotation = turn * bone.rotation;
    }
    for (Facing facing : {Facing::kPlusZ, Facing::kFromFeet}) {
      Result<BoneMap> shape = MapBonesByShape(turned, human, "turned.glb", facing);
      ASSERT_TRUE(shape) << shape.error();
      for (int j = 0; j < human.joint_count(); ++j) {
        EXPECT_EQ(turned.bones[shape->bone_of_joint[j]].name, turned.bones[test.map.bone_of_joint[j]].name)
            << human.joint_names[j];
      }
    }
  }
}

TEST(Retarget, ATreeThatIsNoBodySaysSo) {
  CharacterRig rig;
  rig.bones = {{"a", -1, -1, Vector3d::Zero(), Quaterniond::Identity(), 1},
               {"b", 0, -1, Vector3d(0, 1, 0), Quaterniond::Identity(), 1},
               {"c", 1, -1, Vector3d(0, 1, 0), Quaterniond::Identity(), 1}};
  Result<BoneMap> shape = MapBonesByShape(rig, testing::LoadBundled("human"), "snake.glb");
  ASSERT_FALSE(shape);
  EXPECT_EQ(shape.error(), "snake.glb: its limbs cannot be told by the tree's shape (it has 1 end, a body has five)");
}

TEST(Retarget, BoneMapsSayWhatTheRigLacks) {
  const Skeleton skeleton = testing::LoadBundled("human");
  std::mt19937 random(3);
  TestRig test = MakeTestRig(skeleton, &random);
  Result<io::MocapMap> map = io::ParseRigMap(
      R"({"name": "mine", "template": "human", "joints": {"pelvis": "hips", "neck": "bone_neck"}})", "mine.json");
  ASSERT_TRUE(map) << map.error();
  Result<BoneMap> applied = ApplyBoneMap(test.rig, skeleton, *map, "hero.glb");
  ASSERT_FALSE(applied);
  EXPECT_EQ(applied.error(), "hero.glb: bone map mine names no bone for the template's joint head");
  Result<BoneMap> chosen = ChooseBoneMap(test.rig, skeleton, {*map}, "hero.glb");
  ASSERT_FALSE(chosen);
  EXPECT_NE(chosen.error().find("the nearest, mine, lacks (no bone for head)"), std::string::npos) << chosen.error();
  EXPECT_EQ(PlainBoneName("mixamorig1:LeftArm"), "LeftArm");
}

TEST(Retarget, ABvhJointTheAnimationTurnsNeedsThreeRotationChannels) {
  Result<io::BvhClip> clip = io::ParseBvh(
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n JOINT Knee\n {\n  OFFSET 0 -40 0\n  CHANNELS 1 Xrotation\n  End Site\n  {\n   OFFSET 0 -40 0\n"
      "  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0 0 0 0 0\n",
      "leg.bvh");
  ASSERT_TRUE(clip) << clip.error();
  const CharacterRig rig = RigFromBvh(*clip);
  RigAnimation animation;
  animation.frames = {RestPose(rig)};
  animation.moves = {true, true, false};
  Result<io::BvhClip> out = RetargetedBvh(*clip, animation, "leg.bvh");
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error(), "leg.bvh: joint Knee has 1 rotation channels; a joint the animation turns needs three");
}

}  // namespace
}  // namespace keysketch::retarget
