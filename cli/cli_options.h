// Options shared by the keysketch subcommands, and turning them into library options.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::cli {

struct CommonOptions {
  std::string template_name = "human";
  std::string scale = "auto";      // auto | taylor | robust | a number (pixels per template unit)
  std::string lengths = "template";  // template | longest | a rest-pose figure file
  double drawing_error = ScoringOptions{}.drawing_error;
  double margin_deg = ScoringOptions{}.limit_margin_deg;
  std::string prior = "auto";  // auto | none | a prior file
};

// Adds --template, --scale, --lengths, --drawing-error and --margin to a subcommand.
void AddCommonOptions(CLI::App* command, CommonOptions* options);

// The folder of bundled templates: $KEYSKETCH_TEMPLATES, else the source tree's templates/.
std::string TemplateDir();

// A bundled template by name, or a template file (docs/templates.md).
Result<Skeleton> LoadTemplate(const std::string& name_or_path);
Result<SequenceOptions> ToSequenceOptions(const CommonOptions& options);

// The learned prior to rank with: --prior auto loads <template dir>/<template>.prior.json for a bundled template
// when it exists; none gives an empty prior; anything else is a prior file.
Result<DirectionPrior> LoadPrior(const CommonOptions& options, const Skeleton& skeleton);

}  // namespace keysketch::cli
