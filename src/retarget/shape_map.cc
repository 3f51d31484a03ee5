#include "keysketch/retarget/shape_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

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

// Reads one rig standing in a pose; each method finds one part of the body or says why it cannot.
class ShapeReader {
 public:
  // `origins`: the rig's bone origins in a pose where it stands, turned to stand Y up, facing +Z.
  ShapeReader(const CharacterRig& rig, std::vector<Vector3d> origins) : rig_(rig), o_(std::move(origins)) {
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

    const int chest = rig_.CommonAncestor(hands[0].bone, hands[1].bone);
    int hips = rig_.CommonAncestor(feet[0].bone, feet[1].bone);
    if (chest < 0 || hips < 0) return Error{"its limbs are not in one tree"};
    hips = rig_.CommonAncestor(hips, chest);  // legs may hang from a pelvis bone below the hips (Character Creator)
    if (hips == chest || !rig_.IsAbove(hips, chest)) return Error{"no spine between the legs and the arms"};
    if (!rig_.IsAbove(chest, head.bone)) return Error{"the head does not hang from the chest"};
    // A hand raised above the head is not the head: the head's chain from the chest is the shorter.
    if (ChainLength(chest, head.bone) >=
        std::min(ChainLength(chest, hands[0].bone), ChainLength(chest, hands[1].bone))) {
      return Error{"what stands highest reaches as far from the chest as an arm"};
    }

    // Sides by where the limbs leave the body, which holds still while hands and feet cross over.
    const bool left_hand[2] = {SideOf(chest, hands[0].bone) > 0, SideOf(chest, hands[1].bone) > 0};
    const bool left_foot[2] = {SideOf(hips, feet[0].bone) > 0, SideOf(hips, feet[1].bone) > 0};
    if (left_hand[0] == left_hand[1]) return Error{"its two arms are on one side"};
    if (left_foot[0] == left_foot[1]) return Error{"its two legs are on one side"};

    Found found{{"pelvis", hips}};
    for (int i = 0; i < 2; ++i) {
      if (Status ok = Leg(hips, feet[i], feet[1 - i], left_foot[i], &found); !ok) return Error{ok.error()};
      if (Status ok = Arm(chest, hands[i], left_hand[i], &found); !ok) return Error{ok.error()};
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

  // Left (> 0) or right: the x of the first joint below `from` on the way to `to` that stands off the body's
  // middle.
  double SideOf(int from, int to) const {
    for (int b : PathBelow(from, to)) {
      if (std::abs(o_[b].x()) > 0.02 * size_) return o_[b].x();
    }
    return o_[to].x();
  }

  // Along the bones from `from`'s origin down to `to`'s.
  double ChainLength(int from, int to) const {
    double length = 0;
    Vector3d a = o_[from];
    for (int b : PathBelow(from, to)) {
      length += (o_[b] - a).norm();
      a = o_[b];
    }
    return length;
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

  // The body's ends: leaves whose chains meet within a sixth of the body's size are one end (the fingers of a
  // hand); a leaf hung from a bone of another leaf's path and lying along it (a twist bone on a limb) is none when
  // the other reaches farther.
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
        if (meet != rig_.bones[b].parent) return false;  // a twist bone hangs from the limb it lies along
        return meet >= 0 && meet != b && DistanceToPath(o_[b], meet, other) < 0.02 * size_ &&
               (o_[other] - o_[meet]).norm() > (o_[b] - o_[meet]).norm() + 0.05 * size_;
      });
    };
    std::vector<Extremity> ends;
    for (int b : leaves) {
      if (side_branch(b)) continue;
      // Along the bones, not straight: fists held at the chin are near each other, but not a chain apart.
      const auto joins = [&](const Extremity& e) {
        const int meet = rig_.CommonAncestor(e.bone, b);
        if (meet < 0 || ChainLength(meet, b) >= size_ / 6) return false;
        return std::all_of(e.leaves.begin(), e.leaves.end(),
                           [&](int leaf) { return ChainLength(meet, leaf) < size_ / 6; });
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

  // Hip: the leg's first bone away from the hips' origin and not shared with the other leg; knee and ankle: the
  // pair below it whose lengths go best as thigh : shin : foot do in a body (1 : 1 in `human`, the foot, ankle to
  // toe tip, about 0.3 of the two). Lengths, not heights, so that a leg kicking or a foot on tiptoe reads the same.
  Status Leg(int hips, const Extremity& foot, const Extremity& other, bool left, Found* found) const {
    const std::string side = left ? "l_" : "r_";
    std::vector<int> path = PathBelow(hips, foot.bone);
    std::erase_if(path, [&](int b) {
      return b == other.bone || rig_.IsAbove(b, other.bone) || (o_[b] - o_[hips]).norm() < 1e-3 * size_;
    });
    if (path.size() < 3) return Error{"a leg of fewer than three bones"};
    const int hip = path.front();
    double best = std::numeric_limits<double>::max();
    int knee = -1, ankle = -1;
    for (size_t k = 1; k + 1 < path.size(); ++k) {
      for (size_t a = k + 1; a < path.size(); ++a) {
        const double thigh = (o_[path[k]] - o_[hip]).norm(), shin = (o_[path[a]] - o_[path[k]]).norm();
        if (thigh <= 0 || shin <= 0) continue;
        // A leg that ends at its ankle has no foot: that reading loses to any with one, and stands when alone.
        const double foot = ChainLength(path[a], path.back());
        const double score =
            std::abs(std::log(thigh / shin)) + std::abs(std::log(std::max(foot, 1e-3 * size_) / (thigh + shin) / 0.3));
        if (score < best) best = score, knee = path[k], ankle = path[a];
      }
    }
    if (knee < 0) return Error{"no knee between the hip and the ankle"};
    (*found)[side + "hip"] = hip;
    (*found)[side + "knee"] = knee;
    (*found)[side + "ankle"] = ankle;
    return {};
  }

  // Wrist: where the fingers meet, or a lone fingertip's parent, or a lone hand bone; shoulder and elbow: the pair
  // above it whose lengths go best as the template's clavicle : upper arm : forearm (0.19 : 0.33 : 0.26 in
  // `human`).
  Status Arm(int chest, const Extremity& hand, bool left, Found* found) const {
    const std::string side = left ? "l_" : "r_";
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
        // Every rig family hangs its clavicle bone from the chest and its upper arm from the clavicle: the second
        // bone down is the shoulder unless the lengths say otherwise.
        const double score = std::abs(std::log(upper / fore / (0.33 / 0.26))) +
                             std::abs(std::log(clavicle / (upper + fore) / (0.19 / 0.59))) + (i == 1 ? 0 : 0.6);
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

// The body read standing up along each of the six axes (glTF: +Y alone, as the format has it), turned about it in
// steps of 15°: the reading whose head is highest above its ankles kept, and among its turns the one whose toes
// reach farthest forward (within 7.5° of the way it faces, enough to tell left from right). Without toes to tell,
// a glTF character faces +Z, its format's convention; a BVH skeleton, which has none, is refused.
struct Reading {
  Found found;
  bool as_is = false;  // standing Y up, facing +Z, untouched
  double height = 0;   // head above the ankles, over the body's size
  double toes = 0;     // the feet's reach forward, over the body's size
};

// The body read from the rig stood up as `standing`, its height and its toes' reach (over `size`, the body's).
Result<Reading> ReadOne(const CharacterRig& rig, const std::vector<Vector3d>& standing, double size, bool as_is) {
  Result<Found> found = ShapeReader(rig, standing).Read();
  if (!found) return Error{found.error()};
  Reading r;
  r.as_is = as_is;
  r.found = std::move(*found);
  const double ankles = (standing[r.found.at("l_ankle")].y() + standing[r.found.at("r_ankle")].y()) / 2;
  r.height = (standing[r.found.at("head")].y() - ankles) / size;
  for (const char* ankle : {"l_ankle", "r_ankle"}) {
    const int a = r.found.at(ankle);
    for (int b = 0; b < rig.bone_count(); ++b) {
      if (rig.IsAbove(a, b)) r.toes = std::max(r.toes, (standing[b] - standing[a]).z() / size);
    }
  }
  return r;
}

Result<Found> ReadStanding(const CharacterRig& rig, std::vector<Vector3d> pose, Facing facing) {
  // Sides are told from the root: a capture's first frame stands wherever the actor stood.
  Vector3d root = Vector3d::Zero();
  int roots = 0;
  for (int b = 0; b < rig.bone_count(); ++b) {
    if (rig.bones[b].parent < 0) root += pose[b], ++roots;
  }
  for (Vector3d& p : pose) p -= root / std::max(roots, 1);
  Eigen::AlignedBox3d box;
  for (const Vector3d& p : pose) box.extend(p);
  const double size = box.diagonal().norm();
  if (!(size > 0)) return Error{"its bones all stand at one point"};
  constexpr int kTurns = 24;
  std::vector<Reading> readings;
  std::string as_is_error;
  for (int up_axis = 0; up_axis < 3; ++up_axis) {
    for (double up_sign : {1.0, -1.0}) {
      if (facing == Facing::kPlusZ && !(up_axis == 1 && up_sign > 0)) continue;  // glTF is Y up
      const Vector3d up = up_sign * Vector3d::Unit(up_axis);
      const Vector3d across = Vector3d::Unit((up_axis + 1) % 3);  // +Z for Y up, so turn 0 faces +Z
      for (int turn = 0; turn < kTurns; ++turn) {
        const Vector3d forward = Eigen::AngleAxisd(2 * std::numbers::pi * turn / kTurns, up) * across;
        Eigen::Matrix3d to_standing;
        to_standing.row(0) = up.cross(forward);  // the body's left, to +X
        to_standing.row(1) = up;
        to_standing.row(2) = forward;
        std::vector<Vector3d> standing;
        for (const Vector3d& p : pose) standing.push_back(to_standing * p);
        const bool as_is = up_axis == 1 && up_sign > 0 && turn == 0;
        Result<Reading> reading = ReadOne(rig, standing, size, as_is);
        if (reading) {
          readings.push_back(std::move(*reading));
        } else if (as_is) {
          as_is_error = reading.error();
        }
      }
    }
  }
  if (readings.empty()) return Error{as_is_error.empty() ? "no way of standing it up gives a body" : as_is_error};
  double tallest = 0;
  for (const Reading& r : readings) tallest = std::max(tallest, r.height);
  // Within a hundredth of the tallest: the same up, turned (a turn changes heights only by rounding).
  std::erase_if(readings, [&](const Reading& r) { return r.height < tallest - 0.01; });
  const auto most_forward = std::max_element(readings.begin(), readings.end(),
                                             [](const Reading& a, const Reading& b) { return a.toes < b.toes; });
  if (most_forward->toes > 0.02) return most_forward->found;
  if (facing == Facing::kFromFeet) return Error{"its feet have no toes to tell its front from its back"};
  for (const Reading& r : readings) {
    if (r.as_is) return r.found;  // glTF's convention, when standing as it is reads as tall as any
  }
  return Error{"it does not stand up along +Y, and its feet have no toes to tell which way it faces"};
}

}  // namespace

Result<BoneMap> MapBonesByShape(const CharacterRig& rig, const Skeleton& skeleton, const std::string& rig_name,
                                Facing facing, const std::vector<Eigen::Vector3d>& pose) {
  Result<Found> found = ReadStanding(rig, pose.empty() ? WorldOf(rig, RestPose(rig)).origin : pose, facing);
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
