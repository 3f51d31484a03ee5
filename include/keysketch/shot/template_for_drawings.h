// A project whose template follows its drawings (io::Project::template_auto): which template that is, and moving
// the project onto it.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"
#include "keysketch/io/project_file.h"

namespace keysketch {

// The templates the automatic choice tries, in order: the bundled ones in `template_dir`, then the artist's own
// (io::UserTemplateFolder()), each in TriedBefore order. A template that does not load is left out, with its
// reason in `bundled_problems` (a broken installation) or `own_problems` (a file of the artist's).
struct TemplatesToTry {
  std::vector<Skeleton> templates;
  size_t bundled_count = 0;  // the first this many are bundled
  std::vector<std::string> bundled_problems, own_problems;
};
TemplatesToTry LoadTemplatesToTry(const std::string& template_dir);

// The project's own template while every whole figure (one tree: ValidateFigure) fits it; else the first of
// `candidates` (tried in TriedBefore order) that every whole figure fits; else the project's own, for the canvas to
// mark where the drawings differ from it. A figure still being drawn (in pieces) decides nothing. Templates that
// fit the same figures have one tree and so one joint count: of those, the first in `candidates` wins (the app
// lists the bundled templates before the artist's).
std::string TemplateForDrawings(const io::Project& project, const std::vector<const Skeleton*>& candidates);

// Moves `project` onto the template `name`, bundled or, with `file`, the artist's own (io::Project::template_file):
// the labelings and pins, one per joint and bone of the old template, are dropped. Following the drawings no
// keyframe loses a choice it could keep: a keyframe that fits the new template did not fit the old one, so it had
// no pose to label or pin.
void MoveToTemplate(io::Project* project, const std::string& name, const std::string& file = "");

}  // namespace keysketch
