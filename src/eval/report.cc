// Evaluation reports as a Markdown table shaped like the paper's table 2, and as JSON.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "keysketch/eval/evaluation.h"

namespace keysketch::eval {
namespace {

std::string Row(const std::string& name, const Tally& t) {
  const double k = std::max(1, t.keyframes);
  const double steps = std::max(1, t.steps);
  char line[640];
  std::snprintf(line, sizeof line,
                "| %s | %d | %d | %.2f | %d | %d | %.2f | %.0f%% | %.1f%% | %.1f%% | %.2f%% | %.2f%% | %.2f%% | "
                "%.2f%% → %.2f%% | %.2f |\n",
                name.c_str(), t.keyframes, t.clicks, t.clicks / k, t.labeling_cycles, t.turn_arounds,
                (t.clicks + t.labeling_cycles + t.turn_arounds) / k, 100 * t.default_right / k, 100 * t.culled / k,
                100 * t.truth_survived / k, 100 * t.error_default / k, 100 * t.error_chosen / k,
                100 * t.error_optimized / k, 100 * t.jitter_chosen / steps, 100 * t.jitter_optimized / steps,
                1000 * t.seconds / k);
  return line;
}

nlohmann::json ToJson(const Tally& t) {
  const double k = std::max(1, t.keyframes);
  return {{"keyframes", t.keyframes},
          {"user_choices", t.clicks},
          {"user_choices_per_keyframe", t.clicks / k},
          {"labelings_cycled", t.labeling_cycles},
          {"keyframes_mislabeled", t.mislabeled},
          {"turn_arounds", t.turn_arounds},
          {"actions_per_keyframe", (t.clicks + t.labeling_cycles + t.turn_arounds) / k},
          {"default_pose_right", t.default_right / k},
          {"culled_share", t.culled / k},
          {"truth_survived", t.truth_survived / k},
          {"error_default", t.error_default / k},
          {"error_after_choices", t.error_chosen / k},
          {"error_after_optimization", t.error_optimized / k},
          {"depth_jitter_before_optimization", t.jitter_chosen / std::max(1, t.steps)},
          {"depth_jitter_after_optimization", t.jitter_optimized / std::max(1, t.steps)},
          {"views_not_optimized", t.optimizations_failed},
          {"seconds_per_keyframe", t.seconds / k}};
}

}  // namespace

std::string EvaluationReport::ToMarkdown() const {
  std::string text;
  if (!command.empty()) text += "`" + command + "`\n\n";
  text +=
      "| clip | keyframes | user choices | per keyframe | labelings cycled | turn arounds | actions per keyframe | "
      "default pose right | culled of 2^n | truth survives culling | joint error, default | after choices | after "
      "optimization | depth jitter, before → after optimization | ms per keyframe |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ClipResult& c : clips) text += Row(c.name, c.tally);
  text += Row("**all**", total);
  text +=
      "\nJoint error: mean distance between reconstructed and true joints after centring both, as a share of the "
      "figure's height. Depth jitter: the mean error of each joint's depth change between consecutive keyframes "
      "(depths "
      "centred per keyframe), same units. Optimization: docs/optimization.md, squashiness 0.3. A user choice is one "
      "thumbnail click; a labeling cycle is one right-click; a turn around (left and right swapped) is one action; "
      "actions are the three together.\n";
  return text;
}

std::string EvaluationReport::ToJson() const {
  nlohmann::json j;
  j["keysketch_evaluation"] = 1;
  j["command"] = command;
  j["total"] = eval::ToJson(total);
  j["clips"] = nlohmann::json::array();
  for (const ClipResult& c : clips) {
    nlohmann::json clip = eval::ToJson(c.tally);
    clip["clip"] = c.name;
    clip["map"] = c.map;
    j["clips"].push_back(clip);
  }
  return j.dump(1) + "\n";
}

}  // namespace keysketch::eval
