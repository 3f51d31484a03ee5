// A template's tree as chains, and a drawing's centre lines matched onto it (scan_internal.h, ChainsOf).
#include <algorithm>
#include <functional>
#include <set>
#include <string>

#include "scan_internal.h"

namespace keysketch::scan::internal {

TemplateChains ChainsOf(const Skeleton& skeleton) {
  const size_t n = skeleton.joint_names.size();
  std::vector<std::vector<int>> next(n);
  for (const Bone& b : skeleton.bones) {
    next[b.parent_joint].push_back(b.child_joint);
    next[b.child_joint].push_back(b.parent_joint);
  }
  TemplateChains chains;
  std::vector<int> node(n, -1);
  for (size_t j = 0; j < n; ++j) {
    if (next[j].size() == 2) continue;
    node[j] = static_cast<int>(chains.joints.size());
    chains.joints.push_back(static_cast<int>(j));
  }
  for (const int j : chains.joints) {
    for (int to : next[j]) {
      TemplateChains::Link link{node[j], -1, 0};
      for (int from = j; node[to] < 0; ++link.between) {
        const int on = next[to][0] == from ? next[to][1] : next[to][0];
        from = to, to = on;
      }
      link.b = node[to];
      if (link.a < link.b) chains.links.push_back(link);
    }
  }
  return chains;
}

std::set<std::vector<int>> JointsAlongLines(const CentreLines& lines, const TemplateChains& chains, int head_node,
                                            int head_link_node) {
  const size_t n = lines.nodes.size();
  std::set<std::vector<int>> answers;
  if (n != chains.joints.size() || lines.edges.size() != chains.links.size()) return answers;
  std::vector<std::vector<std::pair<int, int>>> tpl(n), fig(n);  // neighbour, link / edge index
  for (size_t l = 0; l < chains.links.size(); ++l) {
    const TemplateChains::Link& link = chains.links[l];
    tpl[link.a].push_back({link.b, static_cast<int>(l)});
    tpl[link.b].push_back({link.a, static_cast<int>(l)});
  }
  for (size_t e = 0; e < lines.edges.size(); ++e) {
    const auto& edge = lines.edges[e];
    fig[edge.a].push_back({edge.b, static_cast<int>(e)});
    fig[edge.b].push_back({edge.a, static_cast<int>(e)});
  }
  std::vector<int> order{0}, parent{-1}, map(n, -1);
  std::vector<bool> used(n, false), seen(n, false);
  seen[0] = true;
  for (size_t k = 0; k < order.size(); ++k) {
    for (const auto& [to, e] : fig[order[k]]) {
      if (!seen[to]) seen[to] = true, order.push_back(to), parent.push_back(order[k]);
    }
  }
  if (order.size() != n) return answers;
  const auto answer = [&] {
    std::vector<int> along(lines.edges.size(), 0);
    for (size_t e = 0; e < lines.edges.size(); ++e) {
      const int a = map[lines.edges[e].a], b = map[lines.edges[e].b];
      for (const auto& [t, l] : tpl[a]) along[e] = t == b ? chains.links[l].between : along[e];
    }
    return along;
  };
  int steps = 0;
  std::function<void(size_t)> extend = [&](size_t k) {
    if (++steps > 100000) return;
    if (k == n) {
      answers.insert(answer());
      return;
    }
    const int f = order[k];
    for (size_t t = 0; t < n; ++t) {
      if (used[t] || tpl[t].size() != fig[f].size()) continue;
      if (head_node >= 0 && head_link_node >= 0 && (f == head_node) != (static_cast<int>(t) == head_link_node))
        continue;
      const bool linked = k == 0 || std::any_of(tpl[map[parent[k]]].begin(), tpl[map[parent[k]]].end(),
                                                [&](const auto& link) { return link.first == static_cast<int>(t); });
      if (!linked) continue;
      used[t] = true, map[f] = static_cast<int>(t);
      extend(k + 1);
      used[t] = false, map[f] = -1;
    }
  };
  extend(0);
  return answers;
}

std::string TreeMismatch(const CentreLines& lines, const TemplateChains& chains, const std::string& template_name) {
  const auto ends_of = [](const std::vector<int>& degree) {
    return static_cast<int>(std::count(degree.begin(), degree.end(), 1));
  };
  std::vector<int> drawn(lines.nodes.size(), 0), wanted(chains.joints.size(), 0);
  for (const CentreLines::Edge& e : lines.edges) ++drawn[e.a], ++drawn[e.b];
  for (const auto& link : chains.links) ++wanted[link.a], ++wanted[link.b];
  const int ends = ends_of(drawn), template_ends = ends_of(wanted);
  return "its lines end in " + std::to_string(ends) + " places and branch in " +
         std::to_string(static_cast<int>(drawn.size()) - ends) + "; template `" + template_name + "`'s limbs end in " +
         std::to_string(template_ends) + " and branch in " +
         std::to_string(static_cast<int>(wanted.size()) - template_ends);
}

int HeadLinkNode(const Skeleton& skeleton, const TemplateChains& chains) {
  const auto head = std::find(skeleton.joint_names.begin(), skeleton.joint_names.end(), "head");
  const auto at = std::find(chains.joints.begin(), chains.joints.end(), head - skeleton.joint_names.begin());
  return head == skeleton.joint_names.end() || at == chains.joints.end() ? -1
                                                                         : static_cast<int>(at - chains.joints.begin());
}

}  // namespace keysketch::scan::internal
