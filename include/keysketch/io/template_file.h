// Template files (docs/templates.md): JSON → RawTemplate → Skeleton.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/raw_template.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Parses a template file. Unknown fields are errors (a typo must not silently drop a limit).
Result<RawTemplate> ReadTemplate(const std::string& path);
Result<RawTemplate> ParseTemplate(const std::string& json_text, const std::string& name);

// A template by name ("human": <template_dir>/human.json) or by path (anything containing '/' or ending in
// .json), read and validated.
Result<Skeleton> LoadSkeleton(const std::string& name_or_path, const std::string& template_dir);
// The names of the templates in `template_dir` (NAME.json beside its optional NAME.prior.json), sorted.
std::vector<std::string> BundledTemplateNames(const std::string& template_dir);
// The file LoadSkeleton reads for `name_or_path`: the value itself when it is a path, else the bundled template.
std::string TemplateFilePath(const std::string& name_or_path, const std::string& template_dir);

}  // namespace keysketch::io
