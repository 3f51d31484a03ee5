// keysketch poses FIGURE.json: one keyframe's best pose, valid count and single-bone flips.
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/poses_file.h"
#include "keysketch/shot/pose_drawings.h"
#include "keysketch/shot/shot_poses.h"
#include "report.h"

namespace keysketch::cli {
namespace {

struct PosesOptions {
  CommonOptions common;
  std::string figure;
  std::vector<std::string> pins;
  bool json = false;
};

int RunPoses(const PosesOptions& o) {
  CommonOptions common = o.common;
  Drawings drawn;
  Result<Skeleton> skeleton = ReadWithTemplate(
      &common,
      [&](const Skeleton&) -> Result<Drawings> {
        Result<Figure> figure = io::ReadFigure(o.figure);
        if (!figure) return Error{figure.error()};
        return Drawings{{std::move(*figure)}, {o.figure}};
      },
      &drawn);
  if (!skeleton) return Fail(skeleton.error());
  const Figure& figure = drawn.figures[0];
  Result<SequenceOptions> options = ToSequenceOptions(common);
  if (!options) return Fail(options.error());
  Result<DirectionPrior> prior = LoadPrior(common, *skeleton);
  if (!prior) return Fail(prior.error());
  options->prior = &*prior;
  std::vector<KeyframeChoice> choices(1);
  if (!o.pins.empty()) {
    choices[0].pins.assign(skeleton->bone_count(), Pin::kFree);
    for (const std::string& pin : o.pins) {
      const size_t eq = pin.find('=');
      const int bone = eq == std::string::npos ? -1 : skeleton->FindBone(pin.substr(0, eq));
      const std::string direction = eq == std::string::npos ? "" : pin.substr(eq + 1);
      if (bone < 0 || (direction != "toward" && direction != "away")) {
        return Fail("--pin '" + pin + "': expected BONE=toward or BONE=away with a bone of template `" +
                    skeleton->name + "`");
      }
      choices[0].pins[bone] = direction == "toward" ? Pin::kToward : Pin::kAway;
    }
  }
  Result<PosedDrawings> posed = PoseDrawings(*skeleton, {figure}, {o.figure}, choices, *options, std::nullopt);
  if (!posed) return Fail(posed.error());
  const std::vector<Keyframe>& keys = posed->keyframes;
  if (o.json) {
    Result<std::string> json =
        io::PosedKeyframeToJson(*skeleton, ToPosedKeyframe(*skeleton, keys[0], o.figure), "the pose");
    if (!json) return Fail(json.error());
    std::cout << *json << "\n";
  } else {
    PrintKeyframe(std::cout, *skeleton, keys[0], o.figure, true);
  }
  return 0;
}

}  // namespace

Action RegisterPoses(CLI::App* app) {
  auto options = std::make_shared<PosesOptions>();
  CLI::App* command =
      app->add_subcommand("poses",
                          "One drawn keyframe: print the best 3D pose, how many poses pass the joint limits, and the "
                          "best pose with each single bone flipped.");
  command->add_option("figure", options->figure, "Figure file (docs/figures.md)")->required();
  AddCommonOptions(command, &options->common);
  command->add_option("--pin", options->pins, "Pin a bone's direction, e.g. --pin l_forearm=toward (repeatable)");
  command->add_flag("--json", options->json, "Print JSON (docs/poses.md) instead of tables");
  return [options] { return RunPoses(*options); };
}

}  // namespace keysketch::cli
