#include "keysketch/shot/template_for_drawings.h"

#include <algorithm>

#include "keysketch/io/template_folders.h"
#include "keysketch/label/template_choice.h"

namespace keysketch {

TemplatesToTry LoadTemplatesToTry(const std::string& template_dir) {
  io::FolderTemplates bundled = io::LoadTemplatesIn(template_dir);
  io::FolderTemplates own = io::LoadUserTemplates(template_dir);
  std::stable_sort(bundled.templates.begin(), bundled.templates.end(), TriedBefore);
  std::stable_sort(own.templates.begin(), own.templates.end(), TriedBefore);
  TemplatesToTry out{std::move(bundled.templates), 0, std::move(bundled.problems), std::move(own.problems)};
  out.bundled_count = out.templates.size();
  for (Skeleton& s : own.templates) out.templates.push_back(std::move(s));
  return out;
}

std::string TemplateForDrawings(const io::Project& project, const std::vector<const Skeleton*>& candidates) {
  std::vector<Figure> whole;
  std::vector<std::string> names;
  for (size_t k = 0; k < project.keyframes.size(); ++k) {
    const Figure& figure = project.keyframes[k].figure;
    if (figure.joints_px.size() < 2 || !ValidateFigure(figure, "").ok()) continue;
    whole.push_back(figure);
    names.push_back("keyframe " + std::to_string(k + 1));
  }
  if (whole.empty()) return project.template_name;
  auto own = std::find_if(candidates.begin(), candidates.end(),
                          [&](const Skeleton* s) { return s->name == project.template_name; });
  if (own != candidates.end() && TemplateMisfit(**own, whole, names).empty()) return project.template_name;
  std::vector<const Skeleton*> tried = candidates;
  std::stable_sort(tried.begin(), tried.end(),
                   [](const Skeleton* a, const Skeleton* b) { return TriedBefore(*a, *b); });
  Result<int> chosen = ChooseTemplate(tried, whole, names);
  return chosen ? tried[*chosen]->name : project.template_name;
}

void MoveToTemplate(io::Project* project, const std::string& name, const std::string& file) {
  if (project->template_name == name && project->template_file == file) return;
  project->template_name = name;
  project->template_file = file;
  for (io::ProjectKeyframe& k : project->keyframes) {
    k.labeling.reset();
    k.pins.clear();
  }
}

}  // namespace keysketch
