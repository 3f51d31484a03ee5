#include "keysketch/retarget/shape_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace keysketch::retarget {
namespace {

using Eigen::Vector3d;

struct Extremity {
  std::vector<int> leaves;
  int bone = -1;                    // where the leaves' paths meet (a hand with fingers), or the one leaf
  Vector3d tip = Vector3d::Zero();  // the leaves' mean
};

// The joints of `human` found so far: joint name → rig bone. A failure is the reason, in words.
using Found = std::map<std::string, int>;

// Reads one rig's rest pose; each method finds one part of the body or says why it cannot.
class ShapeReader {
 public:
  explicit ShapeReader(const CharacterRig& rig) : rig_(rig), o_(WorldOf(rig, RestPose(rig)).origin) {
    Eigen::AlignedBox3d box;
    for (const Vector3d& p : o_) box.extend(p);
    size_ = box.diagonal().norm();
  }

  Result<Found> Read() const {
    if (!(size_ > 0)) return Error{"its bones all stand at one point"};
    std::vector<Extremity> ends = Ends();
    if (ends.size() < 5) {
      return Error{"it has " + std::to_string(ends.size()) + (ends.size() == 1 ? " end" : " ends") +
                   ", a body has five"};
    }
    // Feet: the two lowest ends; head: the highest; hands: the two of the rest farthest out to the sides.
    std::sort(ends.begin(), ends.end(), [](const Extremity& a, const Extremity& b) { return a.tip.y() < b.tip.y(); });
    const Extremity feet[2] = {ends[0], ends[1]};
    const Extremity head = ends.back();
    std::vector<Extremity> middle(ends.begin() + 2, ends.end() - 1);
    std::sort(middle.begin(), middle.end(),
              [](const Extremity& a, const Extremity& b) { return std::abs(a.tip.x()) > std::abs(b.tip.x()); });
    const Extremity hands[2] = {middle[0], middle[1]};
    if ((hands[0].tip.x() > 0) == (hands[1].tip.x() > 0)) return Error{"its two arms are on one side"};
    if ((feet[0].tip.x() > 0) == (feet[1].tip.x() > 0)) return Error{"its two legs are on one side"};

    const int chest = rig_.CommonAncestor(hands[0].bone, hands[1].bone);
    int hips = rig_.CommonAncestor(feet[0].bone, feet[1].bone);
    if (chest < 0 || hips < 0) return Error{"its limbs are not in one tree"};
    hips = rig_.CommonAncestor(hips, chest);  // legs may hang from a pelvis bone below the hips (Character Creator)
    if (hips == chest || !rig_.IsAbove(hips, chest)) return Error{"no spine between the legs and the arms"};
    if (!rig_.IsAbove(chest, head.bone)) return Error{"the head does not hang from the chest"};

    Found found{{"pelvis", hips}};
    for (int i = 0; i < 2; ++i) {
      if (Status ok = Leg(hips, feet[i], feet[1 - i], &found); !ok) return Error{ok.error()};
      if (Status ok = Arm(chest, hands[i], &found); !ok) return Error{ok.error()};
    }
    if (Status ok = NeckAndHead(chest, head, &found); !ok) return Error{ok.error()};
    return found;
  }

 private:
  // The bones from just below `from` down to `to`, `to` included.
  std::vector<int> PathBelow(int from, int to) const {
    const std::vector<int> path = rig_.PathFromRoot(to);
    const auto at = std::find(path.begin(), path.end(), from);
    return at == path.end() ? std::vector<int>{} : std::vector<int>(at + 1, path.end());
  }

  double DistanceToPath(const Vector3d& p, int from, int to) const {
    double nearest = (p - o_[to]).norm();
    Vector3d a = o_[from];
    for (int b : PathBelow(from, to)) {
      const Vector3d ab = o_[b] - a;
      const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      nearest = std::min(nearest, (a + t * ab - p).norm());
      a = o_[b];
    }
    return nearest;
  }

  // The body's ends: leaves whose paths meet within a sixth of the body's size are one end (the fingers of a
  // hand); a leaf lying along another leaf's path (a twist bone on a limb) is none when the other reaches farther.
  std::vector<Extremity> Ends() const {
    std::vector<bool> is_leaf(rig_.bone_count(), true);
    for (const RigBone& b : rig_.bones) {
      if (b.parent >= 0) is_leaf[b.parent] = false;
    }
    std::vector<int> leaves;
    for (int b = 0; b < rig_.bone_count(); ++b) {
      if (is_leaf[b]) leaves.push_back(b);
    }
    const auto side_branch = [&](int b) {
      return std::any_of(leaves.begin(), leaves.end(), [&](int other) {
        const int meet = other == b ? -1 : rig_.CommonAncestor(b, other);
        return meet >= 0 && meet != b && DistanceToPath(o_[b], meet, other) < 0.02 * size_ &&
               (o_[other] - o_[meet]).norm() > (o_[b] - o_[meet]).norm() + 0.05 * size_;
      });
    };
    std::vector<Extremity> ends;
    for (int b : leaves) {
      if (side_branch(b)) continue;
      const auto joins = [&](const Extremity& e) {
        const int meet = rig_.CommonAncestor(e.bone, b);
        return meet >= 0 && (o_[meet] - o_[b]).norm() < size_ / 6 && (o_[meet] - e.tip).norm() < size_ / 6;
      };
      const auto it = std::find_if(ends.begin(), ends.end(), joins);
      if (it == ends.end()) {
        ends.push_back({{b}, b, o_[b]});
        continue;
      }
      it->bone = rig_.CommonAncestor(it->bone, b);
      it->leaves.push_back(b);
      const double count = static_cast<double>(it->leaves.size());
      it->tip = (it->tip * (count - 1) + o_[b]) / count;
    }
    return ends;
  }

  // Hip: the leg's first bone away from the hips' origin and not shared with the other leg; ankle: the first bone
  // within an eighth of the leg's height of its lowest point; knee: the bone between them nearest half way down.
  Status Leg(int hips, const Extremity& foot, const Extremity& other, Found* found) const {
    const std::string side = foot.tip.x() > 0 ? "l_" : "r_";
    std::vector<int> path = PathBelow(hips, foot.bone);
    std::erase_if(path, [&](int b) {
      return b == other.bone || rig_.IsAbove(b, other.bone) || (o_[b] - o_[hips]).norm() < 1e-3 * size_;
    });
    if (path.size() < 3) return Error{"a leg of fewer than three bones"};
    double low = std::numeric_limits<double>::max();
    for (int b : path) low = std::min(low, o_[b].y());
    const int hip = path.front();
    size_t ankle = 1;
    while (ankle + 1 < path.size() && o_[path[ankle]].y() - low > 0.12 * (o_[hip].y() - low)) ++ankle;
    if (ankle < 2) return Error{"no knee between the hip and the ankle"};
    const double half = (o_[hip].y() + o_[path[ankle]].y()) / 2;
    size_t knee = 1;
    for (size_t i = 1; i < ankle; ++i) {
      if (std::abs(o_[path[i]].y() - half) < std::abs(o_[path[knee]].y() - half)) knee = i;
    }
    (*found)[side + "hip"] = hip;
    (*found)[side + "knee"] = path[knee];
    (*found)[side + "ankle"] = path[ankle];
    return {};
  }

  // Wrist: where the fingers meet, or a lone fingertip's parent, or a lone hand bone; shoulder and elbow: the pair above it whose lengths
  // go best as the template's clavicle : upper arm : forearm (0.19 : 0.33 : 0.26 in `human`).
  Status Arm(int chest, const Extremity& hand, Found* found) const {
    const std::string side = hand.tip.x() > 0 ? "l_" : "r_";
    int wrist = hand.bone;
    if (hand.leaves.size() == 1 && PathBelow(chest, hand.bone).size() >= 4) {
      // A lone leaf much shorter than the bone before it marks the hand's end (a fingertip); else it is the hand.
      const int parent = rig_.bones[hand.bone].parent, grandparent = rig_.bones[parent].parent;
      if ((o_[hand.bone] - o_[parent]).norm() < 0.5 * (o_[parent] - o_[grandparent]).norm()) wrist = parent;
    }
    const std::vector<int> path = PathBelow(chest, wrist);
    double best = std::numeric_limits<double>::max();
    int shoulder = -1, elbow = -1;
    for (size_t i = 0; i + 2 < path.size(); ++i) {
      for (size_t j = i + 1; j + 1 < path.size(); ++j) {
        const double clavicle = (o_[path[i]] - o_[chest]).norm(), upper = (o_[path[j]] - o_[path[i]]).norm();
        const double fore = (o_[wrist] - o_[path[j]]).norm();
        if (clavicle <= 0 || upper <= 0 || fore <= 0) continue;
        const double score = std::abs(std::log(upper / fore / (0.33 / 0.26))) +
                             std::abs(std::log(clavicle / (upper + fore) / (0.19 / 0.59)));
        if (score < best) best = score, shoulder = path[i], elbow = path[j];
      }
    }
    if (shoulder < 0) return Error{"no shoulder and elbow along an arm"};
    (*found)[side + "shoulder"] = shoulder;
    (*found)[side + "elbow"] = elbow;
    (*found)[side + "wrist"] = wrist;
    return {};
  }

  // Neck: where the head's path leaves the body level with the shoulders (the template hangs its clavicles there;
  // Mixamo hangs them lower, from the chest, and starts its neck bone level with the shoulders). Head: where
  // several leaves meet (face bones), else the lone leaf's parent (the leaf marks the head's top) unless that is
  // the neck.
  Status NeckAndHead(int chest, const Extremity& head, Found* found) const {
    const double shoulders = (o_[found->at("l_shoulder")].y() + o_[found->at("r_shoulder")].y()) / 2;
    std::vector<int> candidates = {chest};
    const std::vector<int> head_path = PathBelow(chest, head.bone);
    candidates.insert(candidates.end(), head_path.begin(), head_path.end());
    if (candidates.size() > 1) candidates.pop_back();  // the head's own bone is not the neck
    int neck = chest;
    for (int b : candidates) {
      if (std::abs(o_[b].y() - shoulders) < std::abs(o_[neck].y() - shoulders)) neck = b;
    }
    int head_bone = head.bone;
    const int parent = rig_.bones[head.bone].parent;
    if (head.leaves.size() == 1 && parent >= 0 && parent != neck) head_bone = parent;
    if (head_bone == neck) return Error{"no head above the neck"};
    (*found)["neck"] = neck;
    (*found)["head"] = head_bone;
    return {};
  }

  const CharacterRig& rig_;
  std::vector<Vector3d> o_;  // rest origins
  double size_ = 0;          // the rest pose's box diagonal
};

}  // namespace

Result<BoneMap> MapBonesByShape(const CharacterRig& rig, const Skeleton& skeleton, const std::string& rig_name) {
  Result<Found> found = ShapeReader(rig).Read();
  if (!found) return Error{rig_name + ": its limbs cannot be told by the tree's shape (" + found.error() + ")"};
  BoneMap map{"by the tree's shape", std::vector<int>(skeleton.joint_count(), -1)};
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const auto it = found->find(skeleton.joint_names[j]);
    if (it == found->end()) {
      return Error{rig_name + ": its limbs cannot be told by the tree's shape (the template's joint " +
                   skeleton.joint_names[j] + " is not one of human's)"};
    }
    map.bone_of_joint[j] = it->second;
  }
  // Through the same checks as a named map, so that a shape read wrongly is refused, not used.
  if (Status ok = CheckBoneMap(rig, skeleton, map, rig_name); !ok) return Error{ok.error()};
  return map;
}

}  // namespace keysketch::retarget
