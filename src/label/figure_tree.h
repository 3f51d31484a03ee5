#pragma once
// A drawn figure's bones as a tree to walk: each joint's neighbours, and the limbs out to its free ends. Shared by
// the comparison of a drawing with a template and the matching of a rest drawing.

#include <utility>
#include <vector>

namespace keysketch::label::internal {

// For each joint, its (neighbour, bone index) pairs. A bone with a joint out of range, or from a joint to itself,
// is left out.
using Neighbours = std::vector<std::vector<std::pair<int, int>>>;
Neighbours NeighboursOf(int joints, const std::vector<std::pair<int, int>>& bones);

// A limb: the joints from a branch joint (not included) out to a free end, and the bones along it.
struct Limb {
  int branch = -1;  // -1: the piece has no branch joint (a chain)
  std::vector<int> joints, bones;
};

// The limbs that end at the free ends among `joints`, in their order.
std::vector<Limb> Limbs(const Neighbours& neighbours, const std::vector<int>& joints);

}  // namespace keysketch::label::internal
