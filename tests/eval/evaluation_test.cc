// The evaluation on three of the shared motion-capture clips, judged against their ground truth: what each drawing
// noise must achieve, the simulated user's clicks only ever helping, and the report saying what the tallies say.
#include "keysketch/eval/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "synthetic.h"

namespace keysketch::eval {
namespace {

const std::string kMocap = std::string(KEYSKETCH_SHARED_DATA_DIR) + "/mocap";

EvaluationReport Evaluate(const std::string& noise, const std::vector<std::string>& error_joints = {}) {
  EvaluationOptions o;
  o.error_joints = error_joints;
  o.clips = kMocap;
  o.maps = std::string(KEYSKETCH_SOURCE_DIR) + "/data/mocap_maps";
  o.max_clips = 3;
  o.keyframes = 4;
  o.noise_preset = noise;
  Result<EvaluationReport> report = RunEvaluation(testing::LoadBundled("human"), o);
  EXPECT_TRUE(report.ok()) << report.error();
  return report ? *report : EvaluationReport{};
}

TEST(Evaluation, ThreeSharedClipsAgainstTheirTruth) {
  if (!std::filesystem::is_directory(kMocap)) GTEST_SKIP() << "no shared motion capture in " << kMocap;
  double error_before = 0;
  for (const std::string noise : {"exact", "careful", "sloppy"}) {
    SCOPED_TRACE(noise);
    const EvaluationReport report = Evaluate(noise);
    const Tally& t = report.total;
    ASSERT_EQ(report.clips.size(), 3u);
    ASSERT_EQ(t.keyframes, 3 * 4 * 8);  // 3 clips, 4 keyframes each, from 4 azimuths at 2 elevations
    // The truth's bone directions keep the joint limits: culling never takes the drawn pose away.
    EXPECT_GE(t.truth_survived, 0.97 * t.keyframes);
    // The simulated user clicks a thumbnail only when it brings the pose nearer the truth.
    EXPECT_LE(t.error_chosen, t.error_default);
    // Errors as fractions of the figure's height, mean over keyframes: within what each noise allows (today
    // 1.6%, 4.0% and 6.8% after the choices), and growing with the noise.
    const double after = t.error_chosen / t.keyframes;
    EXPECT_LT(after, noise == "exact" ? 0.025 : noise == "careful" ? 0.05 : 0.08);
    EXPECT_GT(after, error_before);
    error_before = after;
    // The report says what the tallies say.
    const nlohmann::json json = nlohmann::json::parse(report.ToJson());
    EXPECT_DOUBLE_EQ(json["total"]["user_choices_per_keyframe"].get<double>(),
                     static_cast<double>(t.clicks) / t.keyframes);
    EXPECT_DOUBLE_EQ(json["total"]["error_after_choices"].get<double>(), after);
    EXPECT_NE(report.ToMarkdown().find("| **all** | 96 |"), std::string::npos);
  }
}

// The drawings' noise comes from the seed: the same seed, the same report.
TEST(Evaluation, TheSameSeedGivesTheSameTallies) {
  if (!std::filesystem::is_directory(kMocap)) GTEST_SKIP() << "no shared motion capture in " << kMocap;
  const Tally a = Evaluate("careful").total, b = Evaluate("careful").total;
  EXPECT_EQ(a.clicks, b.clicks);
  EXPECT_EQ(a.labeling_cycles, b.labeling_cycles);
  EXPECT_EQ(a.turn_arounds, b.turn_arounds);
  EXPECT_DOUBLE_EQ(a.error_chosen, b.error_chosen);
  EXPECT_DOUBLE_EQ(a.error_optimized, b.error_optimized);
}

// Errors measured on some of the template's joints (`--errors-on stick`, to compare two templates on the same
// joints): every joint listed, in any order, measures as all of them do; another template's joints change the
// errors and the clicks judged by them, never the labeling or the culling; a joint the template lacks is refused.
TEST(Evaluation, ErrorsMeasuredOnChosenJointsChangeOnlyTheMeasures) {
  if (!std::filesystem::is_directory(kMocap)) GTEST_SKIP() << "no shared motion capture in " << kMocap;
  const Skeleton human = testing::LoadBundled("human");
  const Tally all = Evaluate("careful").total;
  std::vector<std::string> reversed(human.joint_names.rbegin(), human.joint_names.rend());
  const Tally listed = Evaluate("careful", reversed).total;
  EXPECT_EQ(listed.clicks, all.clicks);
  EXPECT_NEAR(listed.error_default, all.error_default, 1e-9);
  EXPECT_NEAR(listed.error_chosen, all.error_chosen, 1e-9);
  const Tally on_stick = Evaluate("careful", testing::LoadBundled("stick").joint_names).total;
  EXPECT_EQ(on_stick.labeling_cycles, all.labeling_cycles);
  EXPECT_EQ(on_stick.turn_arounds, all.turn_arounds);
  EXPECT_DOUBLE_EQ(on_stick.culled, all.culled);
  EXPECT_EQ(on_stick.default_right, all.default_right);
  EXPECT_GT(std::abs(on_stick.error_default - all.error_default), 1e-6);
  EvaluationOptions o;
  o.clips = kMocap;
  o.maps = std::string(KEYSKETCH_SOURCE_DIR) + "/data/mocap_maps";
  o.error_joints = {"tail"};
  Result<EvaluationReport> refused = RunEvaluation(human, o);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("template `human` has no joint `tail`"), std::string::npos) << refused.error();
}

}  // namespace
}  // namespace keysketch::eval
