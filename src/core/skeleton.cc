#include "keysketch/core/skeleton.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace keysketch {

int Skeleton::FindJoint(const std::string& name) const {
  auto it = std::find(joint_names.begin(), joint_names.end(), name);
  return it == joint_names.end() ? -1 : static_cast<int>(it - joint_names.begin());
}

int Skeleton::FindBone(const std::string& name) const {
  for (int b = 0; b < bone_count(); ++b) {
    if (bones[b].name == name) return b;
  }
  return -1;
}

bool Skeleton::HasRestLengths() const {
  return std::all_of(bones.begin(), bones.end(), [](const Bone& b) { return b.rest_length > 0; });
}

double Skeleton::Diameter(const std::vector<double>& lengths) const {
  // Two passes of "farthest joint" find a tree's longest path. Every reconstruction reads it: the neighbours are
  // laid out flat (each joint's in bone order), not in a list per joint.
  const int n = joint_count();
  std::vector<int> first(n + 1, 0);
  for (const Bone& bone : bones) ++first[bone.parent_joint + 1], ++first[bone.child_joint + 1];
  for (int j = 0; j < n; ++j) first[j + 1] += first[j];
  std::vector<std::pair<int, double>> adjacent(first[n]);
  {
    std::vector<int> next(first.begin(), first.end() - 1);
    for (int b = 0; b < bone_count(); ++b) {
      adjacent[next[bones[b].parent_joint]++] = {bones[b].child_joint, lengths[b]};
      adjacent[next[bones[b].child_joint]++] = {bones[b].parent_joint, lengths[b]};
    }
  }
  std::vector<double> dist(n);
  std::vector<int> stack;
  stack.reserve(n);
  auto farthest = [&](int start) {
    std::fill(dist.begin(), dist.end(), -1.0);
    stack.assign(1, start);
    dist[start] = 0;
    int best = start;
    while (!stack.empty()) {
      int j = stack.back();
      stack.pop_back();
      if (dist[j] > dist[best]) best = j;
      for (int i = first[j]; i < first[j + 1]; ++i) {
        const auto [k, len] = adjacent[i];
        if (dist[k] < 0) {
          dist[k] = dist[j] + len;
          stack.push_back(k);
        }
      }
    }
    return std::pair{best, dist[best]};
  };
  return farthest(farthest(root_joint).first).second;
}

JointVector Skeleton::Path(int from, int to) const {
  // Up from `from` to the lowest common ancestor (child → parent steps, sign −1), then down to `to` (sign +1).
  auto ancestors = [&](int j) {
    std::vector<int> chain{j};
    while (bone_into_joint[chain.back()] >= 0) chain.push_back(bones[bone_into_joint[chain.back()]].parent_joint);
    return chain;
  };
  const std::vector<int> a = ancestors(from), b = ancestors(to);
  size_t ia = 0, ib = 0;
  for (; ia < a.size(); ++ia) {
    auto it = std::find(b.begin(), b.end(), a[ia]);
    if (it != b.end()) {
      ib = static_cast<size_t>(it - b.begin());
      break;
    }
  }
  JointVector v{from, to, {}};
  for (size_t i = 0; i < ia; ++i) v.path.push_back({bone_into_joint[a[i]], -1});
  for (size_t i = ib; i-- > 0;) v.path.push_back({bone_into_joint[b[i]], +1});
  return v;
}

}  // namespace keysketch
