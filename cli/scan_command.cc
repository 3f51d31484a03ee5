// keysketch scan IMAGE: read the stick figures on a scanned or photographed page and write them as figure files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli_options.h"
#include "commands.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/scan/scan.h"
#include "scan_input.h"

namespace keysketch::cli {

namespace fs = std::filesystem;

void AddMaxPixelsOption(CLI::App* command, std::int64_t* max_pixels) {
  command
      ->add_option("--max-pixels", *max_pixels,
                   "Page images with more pixels (width x height) are refused before decoding (docs/limits.md)")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{1}, scan::kMaxPixelsLimit));
}

Result<ScannedPage> ScanPage(const std::string& path, const Skeleton& skeleton, const PageOptions& page_options) {
  scan::Page page = scan::Page::FromFile(path);
  return ScanPage(&page, path, skeleton, page_options);
}

Result<ScannedPage> ScanPage(scan::Page* opened, const std::string& path, const Skeleton& skeleton,
                             const PageOptions& page_options) {
  const std::string& ink = page_options.ink;
  scan::ScanOptions options;
  options.joint_count = skeleton.joint_count();
  options.template_name = skeleton.name;
  options.debug_path = page_options.debug_path;
  options.max_pixels = page_options.max_pixels;
  options.max_pixels_setting = "--max-pixels";
  options.label_with = &skeleton;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  scan::ScanPageInfo info;
  options.page_info = &info;
  if (!ink.empty()) {
    Result<double> hue = scan::ParseInkHue(ink);
    if (!hue) return Error{hue.error()};
    options.ink_hue_deg = *hue;
  }
  Result<std::vector<Figure>> figures = opened->Read(options);
  if (!figures) return Error{figures.error()};  // one line: the error alone, without the page's warnings
  for (const std::string& w : warnings) std::cerr << "keysketch: warning: " << w << "\n";
  ScannedPage page;
  page.figures = std::move(*figures);
  page.refused = static_cast<int>(info.refused.size());
  if (info.rectified) {
    std::ostringstream note;
    note << path << ": a photo at an angle: the page's corners";
    for (const auto& c : info.corners_px) note << " (" << std::lround(c[0]) << ", " << std::lround(c[1]) << ")";
    note << " mapped to a " << info.width_px << " × " << info.height_px << " px page, whose pixels the joints are in";
    page.rectified = note.str();
  }
  for (size_t k = 0; k < page.figures.size(); ++k) {
    const int place = info.places > 1 ? info.positions[k] + 1 : 0;
    page.places.push_back(place);
    page.names.push_back(place == 0 ? path : path + "#" + std::to_string(place));
  }
  return page;
}

namespace {

struct ScanCommandOptions {
  CommonOptions common;
  std::string image;
  std::string output;
  PageOptions page;
  bool force = false;
  bool strict = false;
};

// The files named as `output`'s figures (out.json, out-1.json, out-2.json...) in its folder that are not in
// `written`: left by an earlier scan of another page, they would be read as this one's.
std::vector<std::string> EarlierFigureFiles(const std::string& output, const std::vector<std::string>& written) {
  const fs::path p(output);
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string stem = p.stem().string(), extension = p.extension().string();
  std::vector<std::string> earlier;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    bool ours = name == p.filename().string();
    if (!ours && name.size() > stem.size() + 1 + extension.size() && name.rfind(stem + "-", 0) == 0 &&
        name.compare(name.size() - extension.size(), extension.size(), extension) == 0) {
      const std::string number = name.substr(stem.size() + 1, name.size() - stem.size() - 1 - extension.size());
      // A figure's number: 1 to 999 as OutputPath writes it (a sheet holds a few dozen at most; out-2024.json is not one).
      ours = number.size() <= 3 && number[0] != '0' &&
             std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; });
    }
    const std::string path = (p.parent_path() / name).string();
    if (ours &&
        std::none_of(written.begin(), written.end(), [&](const std::string& w) { return io::SameFile(w, path); })) {
      earlier.push_back(path);
    }
  }
  std::sort(earlier.begin(), earlier.end());
  return earlier;
}

// out.json for a page of one figure; out-k.json for the figure in place k (ScannedPage::places) of several.
std::string OutputPath(const std::string& output, int place) {
  if (place == 0) return output;
  const std::filesystem::path p(output);
  return (p.parent_path() / (p.stem().string() + "-" + std::to_string(place) + p.extension().string())).string();
}

int RunScan(const ScanCommandOptions& o) {
  std::vector<std::string> inputs = CommonInputs(o.common);
  inputs.push_back(o.image);
  for (const std::string& output : {o.output, o.page.debug_path}) {
    if (Status ok = CheckOutput(output, inputs, o.force); !ok) return Fail(ok.error());
  }
  if (Status ok = CheckJsonName(o.output, "a figure file"); !ok) return Fail(ok.error());
  if (io::SameFile(o.output, o.page.debug_path)) {
    return Fail(o.output + ": given for both -o and --debug; give each its own file");
  }
  std::error_code absent_before;
  const std::string& debug = o.page.debug_path;
  const auto before = fs::last_write_time(debug, absent_before);  // the picture is drawn only once the page is decoded
  CommonOptions common = o.common;
  Drawings drawn;
  std::optional<ScannedPage> page;
  scan::Page opened = scan::Page::FromFile(o.image);  // decoded once, read for each template tried
  Result<Skeleton> skeleton = ReadWithTemplate(
      &common,
      [&](const Skeleton& skeleton) -> Result<Drawings> {
        Result<ScannedPage> read = ScanPage(&opened, o.image, skeleton, o.page);
        if (!read) return Error{read.error()};
        page = *read;
        return Drawings{read->figures, read->names};
      },
      &drawn, /*read_closest_last=*/!debug.empty());
  if (!skeleton) {
    std::error_code missing;
    const auto after = fs::last_write_time(debug, missing);
    const bool drawn_picture = !debug.empty() && !missing && (absent_before || after != before);
    // One line still: where to look is part of it.
    return Fail(skeleton.error() + (drawn_picture ? " (what was found is drawn in " + debug + ")" : ""));
  }
  const size_t count = page->figures.size();
  if (o.strict && page->refused > 0) {
    return Fail(o.image + ": " + std::to_string(page->refused) + " of " + std::to_string(count + page->refused) +
                " figures could not be read (the warnings above say why); --strict writes none");
  }
  if (o.output == "-") {
    if (count != 1) return Fail(o.image + ": the page holds " + std::to_string(count) + " figures; give -o FILE.json");
    std::cout << io::FigureToJson(page->figures[0]);
    return 0;
  }
  // Several figures write NAME-1.json, NAME-2.json...: each is checked before any is written, and none may be the
  // debug picture just drawn.
  for (size_t k = 0; !o.output.empty() && k < count; ++k) {
    const std::string path = OutputPath(o.output, page->places[k]);
    if (Status ok = CheckOutput(path, inputs, o.force); !ok) return Fail(ok.error());
    if (io::SameFile(path, debug)) {
      return Fail(path + ": is also the --debug picture; give each its own file");
    }
  }
  if (!page->rectified.empty()) std::cout << page->rectified << "\n";
  if (o.common.template_name == kAutoTemplate) std::cout << TemplateChosen(*skeleton) << "\n";
  for (size_t k = 0; k < count; ++k) {
    std::cout << page->names[k] << ": " << page->figures[k].joints_px.size() << " joints, "
              << page->figures[k].bones.size() << " bones";
    if (!o.output.empty()) {
      const std::string path = OutputPath(o.output, page->places[k]);
      if (Status written = io::WriteFileAtomically(path, io::FigureToJson(page->figures[k])); !written) {
        return Fail(written.error());
      }
      std::cout << " -> " << path;
    }
    std::cout << "\n";
  }
  if (!debug.empty()) std::cout << "what was found is drawn in " << debug << "\n";
  if (!o.output.empty()) {
    std::vector<std::string> written;
    for (size_t k = 0; k < count; ++k) written.push_back(OutputPath(o.output, page->places[k]));
    if (const std::vector<std::string> earlier = EarlierFigureFiles(o.output, written); !earlier.empty()) {
      std::string list;
      for (const std::string& e : earlier) list += (list.empty() ? "" : ", ") + e;
      std::cerr << "keysketch: warning: " << list << (earlier.size() == 1 ? " is" : " are")
                << " not from this page (an earlier scan's, or a refused figure's number): remove "
                << (earlier.size() == 1 ? "it" : "them") << " before reading these figure files together\n";
    }
  }
  return page->refused > 0 ? kSomeFiguresRefused : 0;
}

}  // namespace

Action RegisterScan(CLI::App* app) {
  auto options = std::make_shared<ScanCommandOptions>();
  CLI::App* command = app->add_subcommand(
      "scan",
      "Read the stick figures on a scanned or photographed page (thick dots at the joints, thin lines "
      "between them; docs/scanning.md) and write each as a figure file, in reading order. Exit status: 0 every "
      "figure read; 3 some read and written, others refused (a warning each); 2 none read, or bad input.");
  command->add_option("image", options->image, "Page image: PNG, JPEG, TIFF or BMP")->required();
  command
      ->add_option("-t,--template", options->common.template_name,
                   "Template: auto (the one the figures fit: bundled human, stick or quadruped, then your own; "
                   "docs/templates.md), a name or a file: how many joints each figure has, and its labels")
      ->capture_default_str();
  command->add_option("-o,--output", options->output,
                      "Figure file to write (.json, docs/figures.md); several figures: NAME-1.json, NAME-2.json..., "
                      "numbered as the warnings number them; - for stdout");
  command->add_option("--debug", options->page.debug_path,
                      "Draw the ink, joints, bones and labels found over the page (PNG)");
  command->add_option("--ink", options->page.ink,
                      "Read only ink of this colour: red, orange, yellow, green, cyan, blue, purple, magenta or a "
                      "hue in degrees (default: dark ink)");
  AddMaxPixelsOption(command, &options->page.max_pixels);
  command->add_flag("--strict", options->strict,
                    "Refuse the page, writing nothing, when any figure on it cannot be read (default: write the "
                    "figures read, warn for the others and exit 3)");
  AddForceOption(command, &options->force);
  return [options] { return RunScan(*options); };
}

}  // namespace keysketch::cli
