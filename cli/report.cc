#include "report.h"

#include <cmath>
#include <cstdio>

#include "format.h"

namespace keysketch::cli {

void PrintKeyframe(std::ostream& out, const Skeleton& skeleton, const Keyframe& key, const std::string& source,
                   bool flips, const std::vector<Eigen::Vector3d>* optimized) {
  const SearchResult& s = key.search;
  const double total = std::ldexp(1.0, skeleton.bone_count());
  out << source << ": template " << skeleton.name << ", labeling " << key.labeling + 1 << " of " << key.labelings.size()
      << ", scale " << Format("%.4g", key.reconstruction.scale) << " px/unit\n";
  out << Format("  valid poses: %.0f of %.0f (%.1f%% culled)\n", s.valid_count, total,
                100.0 * (1.0 - s.valid_count / total));
  const std::vector<int> stretched = key.reconstruction.StretchedBones();
  if (!stretched.empty()) {
    out << "  drawn longer than the template (depth 0, length stretched):";
    for (int b : stretched) out << " " << skeleton.bones[b].name;
    out << "\n";
  }
  out << "  best pose: " << (s.best.within_limits ? "within joint limits" : "VIOLATES joint limits (least-violating)")
      << Format(", preference %.3g", std::exp(s.best.score.log_preference))
      << (optimized ? "; joints and depths after the optimization\n" : "\n");
  const std::vector<Eigen::Vector3d> joints = optimized ? *optimized : key.JointPositions(skeleton);
  out << Format("    %-14s %-7s %8s   %-12s %9s %9s %9s\n", "bone", "points", "depth", "joint", "X", "Y", "Z");
  for (int b = 0; b < skeleton.bone_count(); ++b) {
    const Bone& bone = skeleton.bones[b];
    const double dz = key.reconstruction.depth_offset[b];
    std::string pin = key.pins[b] == Pin::kFree ? "" : " (pinned)";
    const Eigen::Vector3d& p = joints[bone.child_joint];
    // The child's depth minus the parent's: as chosen (±|dZ|), or as optimized.
    const double depth = optimized ? p.z() - joints[bone.parent_joint].z() : (s.best.signs[b] ? dz : -dz);
    out << Format("    %-14s %-7s %8.3f   %-12s %9.3f %9.3f %9.3f%s\n", bone.name.c_str(),
                  dz == 0 ? "in-plane" : (s.best.signs[b] ? "toward" : "away"), depth,
                  skeleton.joint_names[bone.child_joint].c_str(), p.x(), p.y(), p.z(), pin.c_str());
  }
  if (!flips) return;
  out << "  single-bone flips (click one to pin it):\n";
  out << Format("    %-14s %-9s %10s   %s\n", "flip", "limits", "preference", "also changes");
  for (const FlipSuggestion& f : s.flips) {
    std::string also;
    for (int b = 0; b < skeleton.bone_count(); ++b) {
      if (b != f.bone && f.pose.signs[b] != s.best.signs[b])
        also += (also.empty() ? "" : ", ") + skeleton.bones[b].name;
    }
    const bool no_op = key.reconstruction.depth_offset[f.bone] == 0;
    out << Format("    %-14s %-9s %10.3g   %s\n", skeleton.bones[f.bone].name.c_str(),
                  no_op ? "in-plane" : (f.pose.within_limits ? "ok" : "violates"),
                  std::exp(f.pose.score.log_preference), also.empty() ? "-" : also.c_str());
  }
}

}  // namespace keysketch::cli
