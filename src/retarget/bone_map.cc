#include "keysketch/retarget/bone_map.h"

#include <algorithm>

namespace keysketch::retarget {
namespace {

int FindPlain(const CharacterRig& rig, const std::string& plain) {
  for (int b = 0; b < rig.bone_count(); ++b) {
    if (PlainBoneName(rig.bones[b].name) == plain) return b;
  }
  return -1;
}

// The bones of `map` that the rig lacks, for the template's joints (a joint the map leaves out counts as its name).
std::vector<std::string> Missing(const CharacterRig& rig, const Skeleton& skeleton, const io::MocapMap& map) {
  std::vector<std::string> missing;
  for (const std::string& joint : skeleton.joint_names) {
    const auto it = std::find_if(map.joints.begin(), map.joints.end(), [&](const auto& j) { return j.first == joint; });
    if (it == map.joints.end()) {
      missing.push_back("(no bone for " + joint + ")");
    } else if (FindPlain(rig, PlainBoneName(it->second)) < 0) {
      missing.push_back(it->second);
    }
  }
  return missing;
}

}  // namespace

std::string PlainBoneName(const std::string& name) {
  const size_t colon = name.rfind(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

Result<BoneMap> ApplyBoneMap(const CharacterRig& rig, const Skeleton& skeleton, const io::MocapMap& map,
                             const std::string& rig_name) {
  BoneMap out{map.name, std::vector<int>(skeleton.joint_count(), -1)};
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const std::string& joint = skeleton.joint_names[j];
    const auto it = std::find_if(map.joints.begin(), map.joints.end(), [&](const auto& m) { return m.first == joint; });
    if (it == map.joints.end()) {
      return Error{rig_name + ": bone map " + map.name + " names no bone for the template's joint " + joint};
    }
    out.bone_of_joint[j] = FindPlain(rig, PlainBoneName(it->second));
    if (out.bone_of_joint[j] < 0) {
      return Error{rig_name + ": the rig has no bone " + it->second + " (bone map " + map.name + ", joint " + joint +
                   ")"};
    }
  }
  if (Status ok = CheckBoneMap(rig, skeleton, out, rig_name); !ok) return Error{ok.error()};
  return out;
}

Status CheckBoneMap(const CharacterRig& rig, const Skeleton& skeleton, const BoneMap& map,
                    const std::string& rig_name) {
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    for (int k = 0; k < j; ++k) {
      if (map.bone_of_joint[j] == map.bone_of_joint[k]) {
        return Error{rig_name + ": bone map " + map.name + " puts the template's " + skeleton.joint_names[k] + " and " +
                     skeleton.joint_names[j] + " on one bone, " + rig.bones[map.bone_of_joint[j]].name};
      }
    }
  }
  const int root = map.bone_of_joint[skeleton.root_joint];
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (j != skeleton.root_joint && !rig.IsAbove(root, map.bone_of_joint[j])) {
      return Error{rig_name + ": the rig's bone " + rig.bones[map.bone_of_joint[j]].name + " (the template's " +
                   skeleton.joint_names[j] + ") is not below its bone " + rig.bones[root].name + " (the " +
                   skeleton.joint_names[skeleton.root_joint] + "); bone map " + map.name + " does not fit this rig"};
    }
  }
  for (const Bone& bone : skeleton.bones) {
    const int parent = map.bone_of_joint[bone.parent_joint], child = map.bone_of_joint[bone.child_joint];
    if (rig.IsAbove(child, parent)) {
      return Error{rig_name + ": the rig's bone " + rig.bones[child].name + " (the template's " +
                   skeleton.joint_names[bone.child_joint] + ") is above " + rig.bones[parent].name + " (the " +
                   skeleton.joint_names[bone.parent_joint] + "); bone map " + map.name + " does not fit this rig"};
    }
  }
  return {};
}

Result<BoneMap> ChooseBoneMap(const CharacterRig& rig, const Skeleton& skeleton, const std::vector<io::MocapMap>& maps,
                              const std::string& rig_name) {
  const io::MocapMap* best = nullptr;
  const io::MocapMap* tied = nullptr;
  Result<BoneMap> chosen = Error{""};
  const io::MocapMap* nearest = nullptr;
  std::vector<std::string> nearest_missing;
  std::string misfit;  // why a map whose bones the rig all has does not fit it
  for (const io::MocapMap& map : maps) {
    Result<BoneMap> applied = ApplyBoneMap(rig, skeleton, map, rig_name);
    if (applied) {
      if (best == nullptr || map.joints.size() > best->joints.size()) {
        best = &map;
        tied = nullptr;
        chosen = std::move(applied);
      } else if (map.joints.size() == best->joints.size() && applied->bone_of_joint != chosen->bone_of_joint) {
        tied = &map;  // two maps that pick the same bones (Mixamo's and Meta's names) are no tie
      }
      continue;
    }
    std::vector<std::string> missing = Missing(rig, skeleton, map);
    if (missing.empty() && misfit.empty()) misfit = applied.error();
    if (nearest == nullptr || missing.size() < nearest_missing.size()) {
      nearest = &map;
      nearest_missing = std::move(missing);
    }
  }
  if (best != nullptr && tied != nullptr) {
    return Error{rig_name + ": bone maps " + best->name + " and " + tied->name +
                 " both fit this rig; choose one with --map"};
  }
  if (best != nullptr) return chosen;
  if (!misfit.empty()) return Error{misfit};  // the names are known: the reason is the tree's, not a guess
  std::string message = rig_name + ": no bone map knows this rig's bone names";
  if (nearest != nullptr && !nearest_missing.empty()) {
    message += "; the nearest, " + nearest->name + ", lacks ";
    for (size_t i = 0; i < nearest_missing.size() && i < 4; ++i) message += (i > 0 ? ", " : "") + nearest_missing[i];
    if (nearest_missing.size() > 4) message += " and " + std::to_string(nearest_missing.size() - 4) + " more";
  }
  return Error{message + "; give the bones with --map (docs/retargeting.md)"};
}

std::string DescribeBoneMap(const BoneMap& map, const CharacterRig& rig, const Skeleton& skeleton) {
  std::string text = "bone map: " + map.name + "\n";
  size_t width = 0;
  for (const std::string& joint : skeleton.joint_names) width = std::max(width, joint.size());
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const std::string& joint = skeleton.joint_names[j];
    text +=
        "  " + joint + std::string(width - joint.size(), ' ') + "  <- " + rig.bones[map.bone_of_joint[j]].name + "\n";
  }
  return text;
}

}  // namespace keysketch::retarget
