#include "cli_options.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "format.h"
#include "keysketch/core/limits.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/message_text.h"
#include "keysketch/io/prior_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/io/template_folders.h"
#include "keysketch/label/template_choice.h"
#include "keysketch/shot/template_for_drawings.h"

namespace keysketch::cli {

void AddCommonOptions(CLI::App* command, CommonOptions* options) {
  command
      ->add_option("-t,--template", options->template_name,
                   "Template skeleton: auto (the template whose tree the drawings have: bundled human, stick or "
                   "quadruped, then your own in ~/.local/share/keysketch/templates), a name, or a template file")
      ->capture_default_str();
  command
      ->add_option("--scale", options->scale,
                   "Pixels per template unit: auto (robust for template lengths, 1 for drawn lengths), taylor "
                   "(max drawn/template ratio), robust (85th percentile ratio), or a number")
      ->capture_default_str();
  command
      ->add_option("--lengths", options->lengths,
                   "Bone lengths: template, longest (longest drawn length over the keyframes), or a rest-pose "
                   "figure file drawn parallel to the image plane")
      ->capture_default_str();
  command
      ->add_option("--drawing-error", options->drawing_error,
                   "How far a drawn joint may be off, as a fraction of the figure's size; widens joint limits")
      ->capture_default_str()
      ->check(Between(0.0, 0.5));
  command
      ->add_option("--measured-error", options->measured_error_share,
                   "The drawing error is at least this share of the figure's own: the mean length by which its "
                   "stretched bones exceed the template's (0: the fixed error alone)")
      ->capture_default_str()
      ->check(Between(0.0, 10.0));
  command->add_option("--margin", options->margin_deg, "Degrees of slack added to every joint limit")
      ->capture_default_str()
      ->check(Between(0.0, 90.0));
  command
      ->add_option("--prior", options->prior,
                   "Learned bone-direction prior: auto (the template's .prior.json when bundled), none, or a file")
      ->capture_default_str();
}

std::string TemplateDir() {
  const char* env = std::getenv("KEYSKETCH_TEMPLATES");
  return env && *env ? std::string(env) : io::DataFolder() + "/templates";
}

Result<Skeleton> LoadTemplate(const std::string& name_or_path) { return io::LoadSkeleton(name_or_path, TemplateDir()); }

Result<Skeleton> ReadWithTemplate(CommonOptions* options, const std::function<Result<Drawings>(const Skeleton&)>& read,
                                  Drawings* drawings, bool read_closest_last) {
  if (options->template_name != kAutoTemplate) {
    Result<Skeleton> skeleton = LoadTemplate(options->template_name);
    if (!skeleton) return skeleton;
    Result<Drawings> drawn = read(*skeleton);
    if (!drawn) return Error{drawn.error()};
    *drawings = std::move(*drawn);
    return skeleton;
  }
  // Bundled templates first, then the artist's own: a drawing whose tree a bundled template has gets it, and the
  // artist's template is the choice for a tree only it has (a tail); one of a bundled tree is chosen by its name.
  // A broken installation stops the command; a broken template of the artist's leaves that one out.
  TemplatesToTry listed = LoadTemplatesToTry(TemplateDir());
  if (!listed.bundled_problems.empty()) return Error{listed.bundled_problems.front()};
  for (const std::string& problem : listed.own_problems) std::cerr << "keysketch: warning: " << problem << "\n";
  std::vector<Skeleton> candidates = std::move(listed.templates);
  if (candidates.empty()) return Error{"--template auto: no templates in " + TemplateDir()};
  // Failing all, the nearest is said: the one whose joint count is closest to the drawings' (a drawing that does
  // not read with a template is farthest), and where the drawings differ from it.
  std::string nearest_misfit;
  std::string nearest_name;
  size_t nearest = 0, nearest_distance = SIZE_MAX;
  std::vector<std::string> names, errors;
  for (Skeleton& candidate : candidates) {
    names.push_back(candidate.name);
    Result<Drawings> drawn = read(candidate);
    const std::string misfit = drawn ? TemplateMisfit(candidate, drawn->figures, drawn->names) : drawn.error();
    if (misfit.empty()) {
      *drawings = std::move(*drawn);
      options->template_name = candidate.name;
      return std::move(candidate);
    }
    errors.push_back(misfit);
    size_t distance = SIZE_MAX - 1;
    if (drawn) {
      distance = 0;
      for (const Figure& f : drawn->figures) {
        distance += static_cast<size_t>(std::abs(static_cast<int>(f.joints_px.size()) - candidate.joint_count()));
      }
    }
    if (distance < nearest_distance) {
      nearest = names.size() - 1;
      nearest_distance = distance;
      nearest_misfit = misfit;
      nearest_name = candidate.name;
    }
  }
  std::string all;
  for (const std::string& name : names) all += (all.empty() ? "" : ", ") + name;
  // A file that cannot be read fails alike for every template: that is the message.
  if (std::all_of(errors.begin(), errors.end(), [&](const std::string& e) { return e == errors[0]; })) {
    return Error{errors[0]};
  }
  if (read_closest_last && nearest + 1 != candidates.size()) {
    [[maybe_unused]] const Result<Drawings> again = read(candidates[nearest]);  // its error is the one above
  }
  return Error{"the drawings fit none of the templates (" + all + "); the closest, `" + nearest_name +
               "`: " + nearest_misfit};
}

std::string TemplateChosen(const Skeleton& skeleton) {
  return "template `" + skeleton.name + "`: the one the drawings fit";
}

Result<DirectionPrior> LoadPrior(const CommonOptions& options, const Skeleton& skeleton) {
  if (options.prior == "none") return DirectionPrior{};
  std::string path = options.prior;
  if (options.prior == "auto") {
    path = io::PriorFilePath(options.template_name, TemplateDir());
    if (!std::filesystem::exists(path)) return DirectionPrior{};
  }
  Result<DirectionPrior> prior = io::ReadPrior(path, skeleton);
  if (!prior) return Error{"--prior: " + prior.error()};
  return prior;
}

Result<SequenceOptions> ToSequenceOptions(const CommonOptions& options) {
  SequenceOptions out;
  out.scoring.drawing_error = options.drawing_error;
  out.scoring.measured_error_share = options.measured_error_share;
  out.scoring.limit_margin_deg = options.margin_deg;
  if (options.lengths == "template") {
    out.lengths = LengthSource::kTemplate;
  } else if (options.lengths == "longest") {
    out.lengths = LengthSource::kLongestDrawn;
  } else {
    Result<Figure> rest = io::ReadFigure(options.lengths);
    if (!rest) return Error{"--lengths: " + rest.error()};
    out.lengths = LengthSource::kRestDrawing;
    out.rest_drawing = std::move(*rest);
  }
  if (options.scale == "taylor") {
    out.scale = ScaleOptions{ScaleMode::kTaylor};
  } else if (options.scale == "robust") {
    out.scale = ScaleOptions{ScaleMode::kRobust};
  } else if (options.scale != "auto") {
    char* end = nullptr;
    const double s = std::strtod(options.scale.c_str(), &end);
    if (end == options.scale.c_str() || *end != '\0' || !(s > 0) || !std::isfinite(s)) {
      return Error{"--scale: " + io::QuoteForMessage(options.scale) +
                   " is not auto, taylor, robust or a positive number"};
    }
    if (s < kMinScale || s > kMaxScale) {
      return Error{"--scale: " + io::ForMessage(options.scale) + " pixels per template unit is out of range (" +
                   Format("%g", kMinScale) + " to " + Format("%g", kMaxScale) + ")"};
    }
    out.scale = ScaleOptions{ScaleMode::kGiven, s};
  }
  return out;
}

std::vector<std::string> CommonInputs(const CommonOptions& options) {
  std::vector<std::string> templates = {options.template_name};
  if (options.template_name == kAutoTemplate) {
    templates = io::TemplateNamesIn(TemplateDir());
    for (const std::string& own : io::TemplateNamesIn(io::UserTemplateFolder())) templates.push_back(own);
  }
  std::vector<std::string> inputs;
  for (const std::string& name : templates) inputs.push_back(io::TemplateFilePath(name, TemplateDir()));
  if (options.lengths != "template" && options.lengths != "longest") inputs.push_back(options.lengths);
  if (options.prior == "auto") {
    for (const std::string& name : templates) inputs.push_back(io::PriorFilePath(name, TemplateDir()));
  } else if (options.prior != "none") {
    inputs.push_back(options.prior);
  }
  return inputs;
}

std::vector<std::string> FilesIn(const std::string& folder, const std::string& extension) {
  std::vector<std::string> files;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == extension) files.push_back(it->path().string());
  }
  return files;
}

Status CheckJsonName(const std::string& output, const std::string& what, const std::string& otherwise) {
  return io::CheckOutputName(output, ".json", "not a name for " + what + ", which is JSON (.json)" + otherwise);
}

CLI::Validator Between(double lo, double hi) {
  std::ostringstream range;
  range << lo << " to " << hi;
  const std::string bounds = range.str();
  return CLI::Validator(
      [lo, hi, bounds](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
          return "Value " + text + " not in range " + bounds;
        }
        return "";
      },
      "NUMBER from " + bounds);
}

void AddForceOption(CLI::App* command, bool* force) {
  command->add_flag("--force", *force, "Replace an output file even when it is read-only");
}

}  // namespace keysketch::cli
