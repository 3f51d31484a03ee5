// The folders templates are found in: the bundled templates' (DataFolder()/templates) and the artist's own
// (UserTemplateFolder()). A name is looked up in that order (TemplateFilePath).
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Whether `folder` holds a template named `name` (folder/NAME.json). A bundled one keeps its name: the artist's
// of that name is left out, and not made.
bool TemplateIsIn(const std::string& name, const std::string& folder);
// The names of the templates in `folder` (NAME.json beside its optional NAME.prior.json), sorted.
std::vector<std::string> TemplateNamesIn(const std::string& folder);
// Every template in `folder`, by name; those that do not load are left out, each with its reason in `problems` (a
// program that needs them all fails on the first).
struct FolderTemplates {
  std::vector<Skeleton> templates;
  std::vector<std::string> problems;
};
FolderTemplates LoadTemplatesIn(const std::string& folder);
// The artist's own templates, from UserTemplateFolder(). One named as a bundled template in `template_dir` is left
// out with a problem that says so: a name means one template, and the bundled one keeps it.
FolderTemplates LoadUserTemplates(const std::string& template_dir);
}  // namespace keysketch::io
