#include "keysketch/label/labeling.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/vf2_sub_graph_iso.hpp>
#include <map>

namespace keysketch {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;

// vf2 copies its callback: the labelings live behind a pointer.
struct Collect {
  std::vector<Labeling>* out;
  int joints;
  template <class FigureToTemplate, class TemplateToFigure>
  bool operator()(FigureToTemplate f, TemplateToFigure) const {
    Labeling labeling(joints);
    for (int j = 0; j < joints; ++j) labeling[j] = static_cast<int>(boost::get(f, j));
    out->push_back(std::move(labeling));
    return static_cast<int>(out->size()) < kMaxLabelings;
  }
};

std::string DegreeSummary(const std::vector<int>& degree) {
  std::map<int, int> count;
  for (int d : degree) ++count[d];
  std::string text;
  for (auto [d, c] : count) {
    if (!text.empty()) text += ", ";
    text += std::to_string(c) + "×" + std::to_string(d);
  }
  return text;
}

}  // namespace

Result<std::vector<Labeling>> EnumerateLabelings(const Skeleton& skeleton, const Figure& figure,
                                                 const std::string& source) {
  const int n = skeleton.joint_count();
  const int drawn = static_cast<int>(figure.joints_px.size());
  if (drawn != n) {
    return Error{source + ": found " + std::to_string(drawn) + " joints, template `" + skeleton.name + "` has " +
                 std::to_string(n)};
  }
  Graph drawn_graph(n), template_graph(n);
  std::vector<int> drawn_degree(n, 0), template_degree(n, 0);
  for (auto [a, b] : figure.bones) {
    boost::add_edge(a, b, drawn_graph);
    ++drawn_degree[a];
    ++drawn_degree[b];
  }
  for (const Bone& bone : skeleton.bones) {
    boost::add_edge(bone.parent_joint, bone.child_joint, template_graph);
    ++template_degree[bone.parent_joint];
    ++template_degree[bone.child_joint];
  }
  std::vector<Labeling> labelings;
  if (figure.bones.size() == skeleton.bones.size()) {
    boost::vf2_graph_iso(drawn_graph, template_graph, Collect{&labelings, n});
  }
  if (labelings.empty()) {
    std::string why = "its bones do not match template `" + skeleton.name + "`";
    std::vector<int> a = drawn_degree, b = template_degree;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b) {
      why += " (bones per joint: drawn " + DegreeSummary(drawn_degree) + "; template " +
             DegreeSummary(template_degree) + ")";
    } else {
      why += " (same bones per joint, joined differently)";
    }
    return Error{source + ": " + why};
  }
  std::sort(labelings.begin(), labelings.end());
  return labelings;
}

std::vector<Eigen::Vector2d> LabeledJoints(const Figure& figure, const Labeling& labeling) {
  std::vector<Eigen::Vector2d> joints(labeling.size());
  for (size_t i = 0; i < labeling.size(); ++i) joints[labeling[i]] = figure.joints_px[i];
  return joints;
}

int ChooseLabeling(const Skeleton& skeleton, const Figure& figure, const std::vector<Labeling>& labelings,
                   const std::vector<Eigen::Vector2d>* previous) {
  auto centred = [](std::vector<Eigen::Vector2d> points) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    for (auto& p : points) p -= mean;
    return points;
  };
  std::vector<Eigen::Vector2d> before;
  if (previous) before = centred(*previous);
  int best = 0;
  double best_cost = 0;
  for (size_t l = 0; l < labelings.size(); ++l) {
    const std::vector<Eigen::Vector2d> joints = LabeledJoints(figure, labelings[l]);
    double cost = 0;
    if (previous) {
      const std::vector<Eigen::Vector2d> now = centred(joints);
      for (size_t j = 0; j < now.size(); ++j) cost += (now[j] - before[j]).squaredNorm();
    } else {
      // Facing the viewer, the figure's left side is on the image's right (larger x).
      for (int j = 0; j < skeleton.joint_count(); ++j) {
        if (skeleton.joint_side[j] == Side::kLeft) cost -= joints[j].x() - joints[skeleton.mirror_joint[j]].x();
      }
    }
    if (l == 0 || cost < best_cost - 1e-9) {
      best = static_cast<int>(l);
      best_cost = cost;
    }
  }
  return best;
}

int NextLabelingNear(const std::vector<Labeling>& labelings, int current, int figure_joint) {
  const int count = static_cast<int>(labelings.size());
  const Labeling& now = labelings[current];
  int best = current, best_changes = 0;
  for (int step = 1; step < count; ++step) {
    const int l = (current + step) % count;
    if (labelings[l][figure_joint] == now[figure_joint]) continue;
    int changes = 0;
    for (size_t j = 0; j < now.size(); ++j) changes += labelings[l][j] != now[j];
    if (best == current || changes < best_changes) {
      best = l;
      best_changes = changes;
    }
  }
  return best;
}

Labeling TurnedAround(const Skeleton& skeleton, const Labeling& labeling) {
  Labeling turned(labeling.size());
  for (size_t j = 0; j < labeling.size(); ++j) turned[j] = skeleton.mirror_joint[labeling[j]];
  return turned;
}

int TurnedAroundIndex(const Skeleton& skeleton, const std::vector<Labeling>& labelings, int current) {
  const Labeling turned = TurnedAround(skeleton, labelings[current]);
  if (turned == labelings[current]) return -1;  // a template without sides
  const auto it = std::find(labelings.begin(), labelings.end(), turned);
  return it == labelings.end() ? -1 : static_cast<int>(it - labelings.begin());
}

}  // namespace keysketch
