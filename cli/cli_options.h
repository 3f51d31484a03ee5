// Options shared by the keysketch subcommands, and turning them into library options.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/output_check.h"
#include "keysketch/solve/sequence.h"

namespace keysketch::cli {

// --template auto: the template the drawings fit, among the bundled ones.
inline constexpr const char* kAutoTemplate = "auto";

struct CommonOptions {
  std::string template_name = kAutoTemplate;
  std::string scale = "auto";        // auto | taylor | robust | a number (pixels per template unit)
  std::string lengths = "template";  // template | longest | a rest-pose figure file
  double drawing_error = ScoringOptions{}.drawing_error;
  double measured_error_share = ScoringOptions{}.measured_error_share;
  double margin_deg = ScoringOptions{}.limit_margin_deg;
  std::string prior = "auto";  // auto | none | a prior file
};

// Adds --template, --scale, --lengths, --drawing-error, --measured-error and --margin to a subcommand.
void AddCommonOptions(CLI::App* command, CommonOptions* options);

// The folder of bundled templates: $KEYSKETCH_TEMPLATES, else the source tree's templates/.
std::string TemplateDir();

// A bundled template by name, or a template file (docs/templates.md).
Result<Skeleton> LoadTemplate(const std::string& name_or_path);
// What a command read with one template: the figures, each with its name for messages and reports.
struct Drawings {
  std::vector<Figure> figures;
  std::vector<std::string> names;
};

// The template for a command's drawings, and the drawings read with it. A named template is loaded and `read`
// runs with it, its errors as they are. With auto, `read` runs with each bundled template in turn (`human`, then
// most joints first) and the first whose drawings all fit its tree is chosen: a page read for the wrong joint count
// fails or gives a tree that does not fit. `options->template_name` becomes the chosen name. None fitting is one
// line: each template and where the drawings differ from it. With `read_closest_last`, `read` then runs once more
// with the closest template, the one the message names, so what it leaves behind (a debug picture) is of that one.
Result<Skeleton> ReadWithTemplate(CommonOptions* options, const std::function<Result<Drawings>(const Skeleton&)>& read,
                                  Drawings* drawings, bool read_closest_last = false);

// "template `stick`: the one the drawings fit", for commands to print when --template auto chose it.
std::string TemplateChosen(const Skeleton& skeleton);

Result<SequenceOptions> ToSequenceOptions(const CommonOptions& options);

// The learned prior to rank with: --prior auto loads the template's io::PriorFilePath when it exists (NAME.prior.json
// beside the template's file); none gives an empty prior; anything else is a prior file.
Result<DirectionPrior> LoadPrior(const CommonOptions& options, const Skeleton& skeleton);

// What a command reads besides its figures, for CheckOutput: the template file, a --lengths rest-pose figure and
// a --prior file (the bundled prior too, when --prior auto would load it).
std::vector<std::string> CommonInputs(const CommonOptions& options);
// The files of `folder` (not below it) ending in `extension`, as a reader of the whole folder reads them.
std::vector<std::string> FilesIn(const std::string& folder, const std::string& extension);

// A number option's check: from `lo` to `hi` and a number. CLI::Range lets NaN by, which is below no bound and
// above none.
CLI::Validator Between(double lo, double hi);

// Adds --force (replace a read-only output) to a subcommand that writes files.
void AddForceOption(CLI::App* command, bool* force);

using io::CheckOutput;  // called by every command before it writes a file

// Refuses a JSON output (`what`: "a figure file") named as something else, a .fbx or a page image: the file would
// not be what its name says, and a scan named for the page would replace it. Empty and "-" (stdout) pass.
// `otherwise` is added to the message: what such a name is for ("an animation is written by ...").
Status CheckJsonName(const std::string& output, const std::string& what, const std::string& otherwise = "");

}  // namespace keysketch::cli
