// keysketch eval CLIPS: the evaluation on motion capture (docs/evaluation.md).
#include <filesystem>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/eval/evaluation.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_file.h"

namespace keysketch::cli {
namespace {

constexpr const char* kLeaveOneOut = "leave-one-out";

struct EvalOptions {
  std::string template_name = "human";
  eval::EvaluationOptions eval;
  std::string selection = "extremes";
  std::string lengths = "skeleton";
  std::string preferences = "both";
  std::string prior = kLeaveOneOut;
  std::string errors_on;
  std::string json;
  std::string markdown;
  bool quiet = false;
  bool force = false;
};

int RunEval(EvalOptions o, const std::string& command_line) {
  // The clips (a clip, or a folder whose .bvh files are read), the maps, the template and a given prior are read.
  std::vector<std::string> inputs = FilesIn(o.eval.maps, ".json");
  inputs.push_back(o.eval.clips);
  inputs.push_back(io::TemplateFilePath(o.template_name, TemplateDir()));
  const std::string prior_path = o.prior == "shipped" ? io::PriorFilePath(o.template_name, TemplateDir()) : o.prior;
  if (o.prior != kLeaveOneOut) inputs.push_back(prior_path);
  for (const std::string& output : {o.json, o.markdown}) {
    if (Status ok = CheckOutput(output, inputs, o.force); !ok) return Fail(ok.error());
  }
  if (io::SameFile(o.json, o.markdown))
    return Fail(o.json + ": given for both --json and --markdown; give each its own file");
  Result<Skeleton> skeleton = LoadTemplate(o.template_name);
  if (!skeleton) return Fail(skeleton.error());
  if (o.selection == "even") {
    o.eval.selection = eval::KeyframeSelection::kEven;
  } else if (o.selection != "extremes") {
    return Fail("--keyframe-selection: '" + o.selection + "' is not extremes or even");
  }
  if (o.lengths == "longest") {
    o.eval.lengths = eval::LengthChoice::kLongest;
  } else if (o.lengths != "skeleton") {
    return Fail("--lengths: '" + o.lengths + "' is not skeleton or longest");
  }
  if (o.preferences == "paper") {
    o.eval.learned_prior = false;
  } else if (o.preferences == "prior") {
    o.eval.scoring.preferred_weight = 0;
    o.eval.scoring.balance_weight = 0;
  } else if (o.preferences == "none") {
    o.eval.learned_prior = false;
    o.eval.scoring.preferred_weight = 0;
    o.eval.scoring.balance_weight = 0;
  } else if (o.preferences != "both") {
    return Fail("--preferences: '" + o.preferences + "' is not both, paper, prior or none");
  }
  if (o.prior != kLeaveOneOut) {
    if (!o.eval.learned_prior) {
      return Fail("--prior " + o.prior + ": --preferences " + o.preferences +
                  " ranks without a prior; use both or prior");
    }
    if (o.prior == "shipped" && !std::filesystem::exists(prior_path)) {
      return Fail("--prior shipped: template `" + skeleton->name + "` ships no prior (no " + prior_path + ")");
    }
    Result<DirectionPrior> prior = io::ReadPrior(prior_path, *skeleton);
    if (!prior) return Fail("--prior: " + prior.error());
    o.eval.prior = std::move(*prior);
  }
  if (!o.errors_on.empty()) {
    Result<Skeleton> on = LoadTemplate(o.errors_on);
    if (!on) return Fail("--errors-on: " + on.error());
    for (const std::string& joint : on->joint_names) {
      if (skeleton->FindJoint(joint) < 0) {
        return Fail("--errors-on " + o.errors_on + ": template `" + skeleton->name + "` has no joint `" + joint +
                    "`; it must have every joint of `" + on->name + "`");
      }
    }
    o.eval.error_joints = on->joint_names;
  }
  if (!o.quiet) o.eval.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  Result<eval::EvaluationReport> report = eval::RunEvaluation(*skeleton, o.eval);
  if (!report) return Fail(report.error());
  report->command = command_line;
  std::cout << report->ToMarkdown();
  for (const auto& [path, text] : {std::pair{o.json, report->ToJson()}, std::pair{o.markdown, report->ToMarkdown()}}) {
    if (path.empty()) continue;
    if (Status written = io::WriteFileAtomically(path, text); !written) return Fail(written.error());
  }
  return 0;
}

}  // namespace

Action RegisterEval(CLI::App* app) {
  auto o = std::make_shared<EvalOptions>();
  o->eval.maps = io::DataFolder() + "/data/mocap_maps";
  CLI::App* command = app->add_subcommand(
      "eval",
      "Measure KeySketch on motion capture: draw each clip's keyframes from several views with drawing "
      "error, reconstruct them, and let a simulated user click thumbnails until no click helps; print a "
      "report like the paper's table 2 (docs/evaluation.md).");
  command->add_option("clips", o->eval.clips, "A folder of BVH clips (read recursively) or one clip")->required();
  command->add_option("-t,--template", o->template_name, "Template skeleton")->capture_default_str();
  command->add_option("--maps", o->eval.maps, "Folder of joint maps (docs/mocap-maps.md)")->capture_default_str();
  command->add_option("-k,--keyframes", o->eval.keyframes, "Keyframes per clip")->capture_default_str();
  command->add_option("--keyframe-selection", o->selection, "extremes (most different poses) or even")
      ->capture_default_str();
  command->add_option("--azimuths", o->eval.azimuths_deg, "View azimuths about the vertical, degrees")
      ->capture_default_str()
      ->check(Between(-360.0, 360.0));
  command->add_option("--elevations", o->eval.elevations_deg, "View elevations, degrees")
      ->capture_default_str()
      ->check(Between(-90.0, 90.0));
  command->add_option("--noise", o->eval.noise_preset, "Drawing noise: exact, careful or sloppy")
      ->capture_default_str();
  command->add_option("--lengths", o->lengths, "Template lengths: skeleton (the clip's own) or longest (drawn)")
      ->capture_default_str();
  command->add_option("--seed", o->eval.seed, "Random seed for the drawing noise")->capture_default_str();
  command->add_option("--max-clips", o->eval.max_clips, "Evaluate only the first N clips (0: all)")
      ->capture_default_str();
  command->add_option("--drawing-error", o->eval.scoring.drawing_error, "As for poses")
      ->capture_default_str()
      ->check(Between(0.0, 0.5));
  command->add_option("--measured-error", o->eval.scoring.measured_error_share, "As for poses")
      ->capture_default_str()
      ->check(Between(0.0, 10.0));
  command->add_option("--margin", o->eval.scoring.limit_margin_deg, "As for poses")
      ->capture_default_str()
      ->check(Between(0.0, 90.0));
  command
      ->add_option("--preferences", o->preferences,
                   "Ranking: both (the paper's preferences and a learned prior), paper (preferred angle, balance, "
                   "coherence), prior (learned prior and coherence) or none (coherence only)")
      ->capture_default_str();
  command->add_option("--coherence", o->eval.scoring.coherence_weight, "Weight of coherence with the previous keyframe")
      ->capture_default_str();
  command->add_option("--prior-weight", o->eval.scoring.prior_weight, "Weight of the learned prior")
      ->capture_default_str();
  command
      ->add_option("--prior", o->prior,
                   "The learned prior: leave-one-out (fitted for each clip on the other clips, so that no clip is "
                   "ranked by what was learned from it), shipped (the template's own .prior.json, as users get it; "
                   "docs/evaluation.md says which clips it was fitted on) or a prior file")
      ->capture_default_str();
  command->add_option("--errors-on", o->errors_on,
                      "Measure every error, and judge the simulated user's clicks, on the joints of this template "
                      "only (e.g. -t human --errors-on stick, to compare human with stick on the same joints)");
  command->add_flag("!--no-turn-around", o->eval.turn_around,
                    "The simulated user fixes a labeling with right-clicks only, never turning the figure around");
  command->add_option("--json", o->json, "Also write the report as JSON here");
  command->add_option("--markdown", o->markdown, "Also write the Markdown report here");
  command->add_flag("-q,--quiet", o->quiet, "No progress lines");
  AddForceOption(command, &o->force);
  return [o] { return RunEval(*o, CommandLine()); };
}

}  // namespace keysketch::cli
