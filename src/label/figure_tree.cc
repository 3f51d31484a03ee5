#include "figure_tree.h"

#include <algorithm>

namespace keysketch::label::internal {

Neighbours NeighboursOf(int joints, const std::vector<std::pair<int, int>>& bones) {
  Neighbours neighbours(joints);
  for (size_t b = 0; b < bones.size(); ++b) {
    const auto [p, q] = bones[b];
    if (p < 0 || q < 0 || p >= joints || q >= joints || p == q) continue;
    neighbours[p].emplace_back(q, static_cast<int>(b));
    neighbours[q].emplace_back(p, static_cast<int>(b));
  }
  return neighbours;
}

std::vector<Limb> Limbs(const Neighbours& neighbours, const std::vector<int>& joints) {
  std::vector<Limb> limbs;
  for (int leaf : joints) {
    if (neighbours[leaf].size() != 1) continue;
    Limb limb;
    int at = leaf, from = -1;
    while (true) {
      limb.joints.push_back(at);
      int next = -1, bone = -1;
      for (auto [k, b] : neighbours[at]) {
        if (k != from) next = k, bone = b;
      }
      if (next < 0) break;  // the other end of a chain
      limb.bones.push_back(bone);
      from = at;
      at = next;
      if (neighbours[at].size() >= 3) {
        limb.branch = at;
        break;
      }
    }
    std::reverse(limb.joints.begin(), limb.joints.end());
    std::reverse(limb.bones.begin(), limb.bones.end());
    limbs.push_back(std::move(limb));
  }
  return limbs;
}

}  // namespace keysketch::label::internal
