#include "keysketch/retarget/character_pose.h"

#include <Eigen/Geometry>

#include "keysketch/animate/animation.h"
#include "keysketch/retarget/bvh_character.h"
#include "keysketch/retarget/retarget.h"

namespace keysketch::retarget {

Result<CharacterPoser> CharacterPoser::Create(Character character, BoneMap map, const Skeleton& skeleton) {
  if (!skeleton.has_rest_pose) {
    return Error{"template " + skeleton.name + " has no rest pose, so no character can be posed from it"};
  }
  return CharacterPoser(std::move(character), std::move(map), skeleton);
}

CharacterPoser::CharacterPoser(Character character, BoneMap map, Skeleton skeleton)
    : character_(std::move(character)), map_(std::move(map)), skeleton_(std::move(skeleton)) {
  triangles_ = std::make_shared<const std::vector<std::array<int, 3>>>(character_.mesh.triangles);
  axes_ = character_.gltf ? Eigen::Quaterniond::Identity() : BvhRigAxes(character_.bvh, skeleton_, map_);
  const CharacterRig& rig = character_.rig;
  const int root = map_.bone_of_joint[skeleton_.root_joint];
  std::vector<int> joint_at(rig.bone_count(), -1);
  for (int j = 0; j < skeleton_.joint_count(); ++j) joint_at[map_.bone_of_joint[j]] = j;
  side_.assign(rig.bone_count(), 0);
  for (int b = 0; b < rig.bone_count(); ++b) {
    if (b != root && !rig.IsAbove(root, b)) continue;
    shown_.push_back(b);
    // The side of the nearest mapped joint at or above the bone (parents come first, so theirs is known).
    if (joint_at[b] >= 0) {
      const Side side = skeleton_.joint_side[joint_at[b]];
      side_[b] = side == Side::kLeft ? -1 : side == Side::kRight ? 1 : 0;
    } else if (rig.bones[b].parent >= 0) {
      side_[b] = side_[rig.bones[b].parent];
    }
  }
}

Result<PosedCharacter> CharacterPoser::Pose(const std::vector<Eigen::Vector3d>& joints) const {
  if (static_cast<int>(joints.size()) != skeleton_.joint_count()) {
    return Error{"the pose has " + std::to_string(joints.size()) + " joints; template " + skeleton_.name + " has " +
                 std::to_string(skeleton_.joint_count())};
  }
  animate::AnimationOptions options;
  options.key_frames = {0};
  options.scale = 1;  // the drawing's units: the character comes back in them
  options.place_on_ground = false;
  Result<animate::Animation> animation = animate::MakeAnimation(skeleton_, {joints}, options);
  if (!animation) return Error{animation.error()};
  Result<RigAnimation> retargeted = Retarget(*animation, character_.rig, map_, axes_);
  if (!retargeted) return Error{retargeted.error()};
  const RigWorld world = WorldOf(character_.rig, retargeted->frames.front());
  const int root = map_.bone_of_joint[skeleton_.root_joint];
  // The rig's world into the drawing's: the root on the template's root, the rig's axes and size undone.
  const Eigen::Quaterniond from_rig = axes_.conjugate();
  const double unit = 1 / retargeted->scale;
  auto to_view = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(joints[skeleton_.root_joint] + unit * (from_rig * (p - world.origin[root])));
  };
  PosedCharacter out;
  for (int b : shown_) {
    const int parent = b == root ? b : character_.rig.bones[b].parent;
    out.bones.push_back({b, to_view(world.origin[parent]), to_view(world.origin[b]), side_[b]});
  }
  const io::GltfSkinnedMesh& mesh = character_.mesh;
  if (!mesh.triangles.empty()) {
    std::vector<Eigen::Matrix4d> skinning(character_.rig.bone_count());
    for (int b = 0; b < character_.rig.bone_count(); ++b) {
      Eigen::Affine3d m = Eigen::Translation3d(world.origin[b]) * world.rotation[b] * Eigen::Scaling(world.scale[b]);
      skinning[b] = m.matrix() * mesh.inverse_bind[b];
    }
    out.vertices.reserve(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const Eigen::Vector4d p(mesh.positions[v].x(), mesh.positions[v].y(), mesh.positions[v].z(), 1);
      Eigen::Vector4d posed = Eigen::Vector4d::Zero();
      for (int c = 0; c < 4; ++c) {
        if (mesh.weights[v][c] > 0) posed += mesh.weights[v][c] * (skinning[mesh.joints[v][c]] * p);
      }
      out.vertices.push_back(to_view(posed.head<3>()));
      if (!out.vertices.back().allFinite()) {  // bind matrices too large to pose with: the bones alone are shown
        out.vertices.clear();
        return out;
      }
    }
    out.triangles = triangles_;
  }
  return out;
}

}  // namespace keysketch::retarget
