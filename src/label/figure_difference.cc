#include "keysketch/label/figure_difference.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "figure_tree.h"

namespace keysketch {
namespace {

using label::internal::Limb;
using label::internal::Limbs;
using label::internal::Neighbours;
using label::internal::NeighboursOf;

struct Piece {
  std::vector<int> joints, bones;
};

std::vector<Piece> Pieces(const Neighbours& adjacency) {
  std::vector<int> piece_of(adjacency.size(), -1);
  std::vector<Piece> pieces;
  for (size_t start = 0; start < adjacency.size(); ++start) {
    if (piece_of[start] >= 0) continue;
    Piece piece;
    std::vector<int> stack = {static_cast<int>(start)};
    piece_of[start] = static_cast<int>(pieces.size());
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      piece.joints.push_back(j);
      for (auto [k, b] : adjacency[j]) {
        if (j < k) piece.bones.push_back(b);
        if (piece_of[k] < 0) {
          piece_of[k] = piece_of[start];
          stack.push_back(k);
        }
      }
    }
    pieces.push_back(std::move(piece));
  }
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const Piece& a, const Piece& b) { return a.joints.size() > b.joints.size(); });
  return pieces;
}

// "l_wrist" → "wrist": the name without its side.
std::string Plain(std::string name) {
  for (const char* prefix : {"left_", "right_", "l_", "r_", "L_", "R_"}) {
    if (name.rfind(prefix, 0) == 0 && name.size() > std::string(prefix).size())
      return name.substr(std::string(prefix).size());
  }
  for (const char* suffix : {"_l", "_r", ".L", ".R", "_L", "_R"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return name.substr(0, name.size() - s.size());
  }
  return name;
}

std::string Words(const std::vector<std::string>& items) {
  std::string text;
  for (size_t i = 0; i < items.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  }
  return text;
}

std::string Joints(size_t n) { return std::to_string(n) + (n == 1 ? " joint" : " joints"); }

// The branch joints of a piece, heaviest first (most limbs), then from the top of the figure down.
std::vector<int> Branches(const Neighbours& adjacency, const std::vector<int>& joints,
                          const std::vector<double>& height) {
  std::vector<int> branches;
  for (int j : joints) {
    if (adjacency[j].size() >= 3) branches.push_back(j);
  }
  std::sort(branches.begin(), branches.end(), [&](int a, int b) {
    return std::make_tuple(-adjacency[a].size(), -height[a], a) < std::make_tuple(-adjacency[b].size(), -height[b], b);
  });
  return branches;
}

// A stroke or joint not joined to the largest piece, the body, for each piece after the first.
void AddDetachedPieces(const std::vector<Piece>& pieces, std::vector<FigureDifference>* differences) {
  for (size_t p = 1; p < pieces.size(); ++p) {
    differences->push_back(
        {pieces[p].joints.size() == 1
             ? "this joint is not joined to the figure"
             : "this stroke is not joined to the figure: start or end it on one of the figure's joints",
         pieces[p].joints, pieces[p].bones});
  }
}

// Heights, to tell branch joints of equal weight apart: drawn y is down, a template's rest pose y is up.
std::vector<double> DrawnHeights(const Figure& figure) {
  std::vector<double> height(figure.joints_px.size());
  for (size_t j = 0; j < height.size(); ++j) height[j] = -figure.joints_px[j].y();
  return height;
}

std::vector<double> RestHeights(const Skeleton& skeleton) {
  std::vector<double> height(skeleton.joint_count(), 0.0);
  if (!skeleton.has_rest_pose) return height;
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {  // bones come parents first: heights down the tree
    const Bone& bone = skeleton.bones[b];
    height[bone.child_joint] =
        height[bone.parent_joint] + std::max(bone.rest_length, 1.0) * skeleton.rest_pose.direction[b].y();
  }
  return height;
}

// The two trees side by side: the drawn figure's largest piece and the template.
struct Trees {
  const Skeleton& skeleton;
  std::string name;  // "template `human`"
  const Piece& body;
  std::vector<int> drawn_branches, model_branches;
  std::vector<Limb> drawn_limbs, model_limbs;
};

// Limbs meet at a different number of joints than the template's.
FigureDifference BranchCountDifference(const Trees& t) {
  std::vector<std::string> where;
  for (int j : t.model_branches) where.push_back(t.skeleton.joint_names[j]);
  FigureDifference d;
  d.joints = t.drawn_branches;
  d.message = t.drawn_branches.empty()
                  ? "the figure does not branch yet; " + t.name + "'s limbs meet at " + Words(where)
                  : "limbs meet at " + Joints(t.drawn_branches.size()) + " of the figure; " + t.name + "'s meet at " +
                        std::to_string(t.model_branches.size()) + ": " + Words(where);
  if (t.drawn_branches.empty()) {
    d.message += " (the figure has " + Joints(t.body.joints.size()) + ", " + t.name + " " +
                 Joints(t.skeleton.joint_count()) + ")";
  }
  return d;
}

// At the drawn branch joint `d` and the template's `m`: the limbs paired shortest to shortest, and those of
// different lengths said. Mismatched limbs are grouped by what they should be: a left and a right arm drawn alike
// are said once.
void AddLimbDifferences(const Trees& t, int d, int m, std::vector<FigureDifference>* differences) {
  std::vector<const Limb*> dl, ml;
  for (const Limb& l : t.drawn_limbs) {
    if (l.branch == d) dl.push_back(&l);
  }
  for (const Limb& l : t.model_limbs) {
    if (l.branch == m) ml.push_back(&l);
  }
  if (dl.size() != ml.size()) {
    differences->push_back({std::to_string(dl.size()) + (dl.size() == 1 ? " limb starts" : " limbs start") +
                                " at this joint; at " + t.name + "'s " + t.skeleton.joint_names[m] + " " +
                                std::to_string(ml.size()) + (ml.size() == 1 ? " does" : " do"),
                            {d},
                            {}});
    return;
  }
  auto shorter = [](const Limb* a, const Limb* b) { return a->joints.size() < b->joints.size(); };
  std::stable_sort(dl.begin(), dl.end(), shorter);
  std::stable_sort(ml.begin(), ml.end(), shorter);
  struct Group {
    int count = 0;
    size_t model_joints = 0;
    std::string end;  // the template limb's last joint, without its side: "wrist"
    FigureDifference difference;
  };
  std::map<std::pair<std::string, size_t>, Group> groups;
  for (size_t l = 0; l < dl.size(); ++l) {
    if (dl[l]->joints.size() == ml[l]->joints.size()) continue;
    std::vector<std::string> names;
    for (int j : ml[l]->joints) names.push_back(Plain(t.skeleton.joint_names[j]));
    Group& g = groups[{Words(names), dl[l]->joints.size()}];
    ++g.count;
    g.model_joints = ml[l]->joints.size();
    g.end = names.back();
    g.difference.joints.insert(g.difference.joints.end(), dl[l]->joints.begin(), dl[l]->joints.end());
    g.difference.bones.insert(g.difference.bones.end(), dl[l]->bones.begin(), dl[l]->bones.end());
  }
  for (auto& [key, g] : groups) {
    const bool one = g.count == 1;
    g.difference.message = (one ? "the limb ending in the " + g.end + " has " + Joints(key.second) + "; "
                                : "the " + std::to_string(g.count) + " limbs ending in the " + g.end + "s have " +
                                      Joints(key.second) + " each; ") +
                           t.name + "'s " + (one ? "has " : "have ") + std::to_string(g.model_joints) + ": " +
                           key.first;
    differences->push_back(std::move(g.difference));
  }
}

// Limbs alike but joint counts not: what is left is the body between the joints where limbs meet.
FigureDifference BodyDifference(const Trees& t, int drawn_count) {
  std::vector<int> in_limbs(drawn_count, 0);
  for (const Limb& l : t.drawn_limbs) {
    for (int j : l.joints) in_limbs[j] = 1;
  }
  FigureDifference d;
  for (int j : t.body.joints) {
    if (!in_limbs[j]) d.joints.push_back(j);
  }
  d.message = "the body, where the limbs meet, has " + Joints(d.joints.size()) + "; " + t.name + "'s has " +
              Joints(t.skeleton.joint_count() - (t.body.joints.size() - d.joints.size()));
  return d;
}

}  // namespace

std::vector<FigureDifference> CompareWithTemplate(const Skeleton& skeleton, const Figure& figure) {
  std::vector<FigureDifference> differences;
  const int drawn_count = static_cast<int>(figure.joints_px.size());
  const Neighbours drawn = NeighboursOf(drawn_count, figure.bones);
  std::vector<std::pair<int, int>> template_bones;
  for (const Bone& b : skeleton.bones) template_bones.emplace_back(b.parent_joint, b.child_joint);
  const Neighbours model = NeighboursOf(skeleton.joint_count(), template_bones);

  const std::vector<Piece> pieces = Pieces(drawn);
  if (pieces.empty()) return {{"nothing is drawn yet", {}, {}}};
  AddDetachedPieces(pieces, &differences);
  const Piece& body = pieces.front();
  if (body.bones.size() >= body.joints.size()) {
    differences.push_back(
        {"these bones close a loop; a stick figure's bones branch but never meet again", body.joints, body.bones});
    return differences;
  }
  std::vector<int> all_model(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) all_model[j] = j;
  const Trees t{skeleton,
                "template `" + skeleton.name + "`",
                body,
                Branches(drawn, body.joints, DrawnHeights(figure)),
                Branches(model, all_model, RestHeights(skeleton)),
                Limbs(drawn, body.joints),
                Limbs(model, all_model)};
  if (t.drawn_branches.size() != t.model_branches.size()) {
    differences.push_back(BranchCountDifference(t));
    return differences;
  }
  if (t.drawn_branches.empty()) {  // both are chains
    if (body.joints.size() != static_cast<size_t>(skeleton.joint_count())) {
      differences.push_back({"the figure is a chain of " + Joints(body.joints.size()) + "; " + t.name +
                                 " is a chain of " + Joints(skeleton.joint_count()),
                             body.joints, body.bones});
    }
    return differences;
  }
  // Branch joints paired in order.
  for (size_t i = 0; i < t.drawn_branches.size(); ++i) {
    AddLimbDifferences(t, t.drawn_branches[i], t.model_branches[i], &differences);
  }
  if (differences.empty() && body.joints.size() != static_cast<size_t>(skeleton.joint_count())) {
    differences.push_back(BodyDifference(t, drawn_count));
  }
  return differences;
}

}  // namespace keysketch
