#include "keyframes_fixture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>

#include "synthetic.h"

namespace keysketch::testing {

Result<std::vector<Keyframe>> ReconstructWithTrueSigns(
    const Skeleton& skeleton, const Poses& poses, const DrawOptions& options, std::mt19937* random,
    const std::function<void(int keyframe, std::vector<Eigen::Vector2d>* joints_px)>& edit) {
  std::normal_distribution<double> normal;
  std::vector<Figure> figures;
  std::vector<std::string> sources;
  std::vector<KeyframeChoice> choices;
  for (size_t k = 0; k < poses.size(); ++k) {
    Figure f = Draw(skeleton, poses[k], options.scale_px);
    const double sigma = options.jitter * FigureHeightPx(f);
    for (auto& p : f.joints_px) {
      const double dx = normal(*random), dy = normal(*random);  // in sequence: argument order is unspecified
      p += sigma * Eigen::Vector2d(dx, dy);
    }
    if (edit) edit(static_cast<int>(k), &f.joints_px);
    figures.push_back(std::move(f));
    sources.push_back("keyframe " + std::to_string(k + 1));
    KeyframeChoice choice;
    for (bool toward : TrueSigns(skeleton, poses[k])) choice.pins.push_back(toward ? Pin::kToward : Pin::kAway);
    choices.push_back(std::move(choice));
  }
  SequenceOptions sequence;
  sequence.scale =
      options.robust_scale ? ScaleOptions{ScaleMode::kRobust} : ScaleOptions{ScaleMode::kGiven, options.scale_px};
  return ReconstructSequence(skeleton, figures, sources, choices, sequence);
}

std::vector<Eigen::Vector3d> PoseFromDirections(const Skeleton& skeleton, const Eigen::Vector3d& root,
                                                const std::vector<Eigen::Vector3d>& directions) {
  std::vector<Eigen::Vector3d> joints(skeleton.joint_count(), root);
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    joints[bone.child_joint] = joints[bone.parent_joint] + bone.rest_length * directions[b].normalized();
  }
  return joints;
}

std::vector<Eigen::Vector3d> StandingDirections(const Skeleton& human) {
  std::vector<Eigen::Vector3d> d(human.bone_count());
  for (int b = 0; b < human.bone_count(); ++b) {
    const Bone& bone = human.bones[b];
    const double side = human.joint_side[bone.child_joint] == Side::kLeft ? 1 : -1;
    const std::string& name = bone.name;
    if (name == "spine")
      d[b] = {0, 1, -0.05};
    else if (name == "neck")
      d[b] = {0, 1, 0.15};
    else if (name.find("clavicle") != std::string::npos)
      d[b] = {side, 0.1, -0.1};
    else if (name.find("upper_arm") != std::string::npos)
      d[b] = {0.2 * side, -1, 0.2};
    else if (name.find("forearm") != std::string::npos)
      d[b] = {0.05 * side, -1, 0.4};
    else if (name.find("pelvis") != std::string::npos)
      d[b] = {side, -0.3, 0.05};
    else if (name.find("thigh") != std::string::npos)
      d[b] = {0.05 * side, -1, 0.2};
    else
      d[b] = {0, -1, -0.2};  // shins
  }
  return d;
}

Eigen::Vector3d MiddleJoint(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double a, double b,
                            const Eigen::Vector3d& hint) {
  const Eigen::Vector3d axis = end - start;
  const double d = axis.norm();
  const Eigen::Vector3d u = axis / d;
  const double along = (a * a - b * b + d * d) / (2 * d);
  const double across = std::sqrt(std::max(0.0, a * a - along * along));
  const Eigen::Vector3d v = (hint - hint.dot(u) * u).normalized();
  return start + along * u + across * v;
}

Poses SmoothMotion(const Skeleton& human, int count, uint32_t seed) {
  std::mt19937 random(seed);
  constexpr int kSpan = 4;
  std::vector<std::vector<Eigen::Vector3d>> anchors;
  for (int a = 0; a <= count / kSpan + 1; ++a) {
    const auto pose = RandomStandingHuman(human, &random, 0.6);
    std::vector<Eigen::Vector3d> dirs;
    for (const Bone& bone : human.bones)
      dirs.push_back((pose[bone.child_joint] - pose[bone.parent_joint]).normalized());
    anchors.push_back(dirs);
  }
  Poses poses;
  for (int k = 0; k < count; ++k) {
    const int a = k / kSpan;
    const double t = static_cast<double>(k % kSpan) / kSpan;
    std::vector<Eigen::Vector3d> dirs;
    for (int b = 0; b < human.bone_count(); ++b) {
      const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(anchors[a][b], anchors[a + 1][b]);
      dirs.push_back(Eigen::Quaterniond::Identity().slerp(t, turn) * anchors[a][b]);
    }
    poses.push_back(PoseFromDirections(human, {0.02 * k, 0, 0.01 * k}, dirs));
  }
  return poses;
}

double FigureHeight(const std::vector<Keyframe>& keyframes) {
  std::vector<double> heights;
  for (const Keyframe& key : keyframes) {
    double lo = key.joints_px[0].y(), hi = lo;
    for (const auto& p : key.joints_px) {
      lo = std::min(lo, p.y());
      hi = std::max(hi, p.y());
    }
    heights.push_back((hi - lo) / key.reconstruction.scale);
  }
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  return heights[heights.size() / 2];
}

}  // namespace keysketch::testing
