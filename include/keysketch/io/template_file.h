// Template files (docs/templates.md): JSON → RawTemplate → Skeleton.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "keysketch/core/raw_template.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Parses a template file. Unknown fields are errors (a typo must not silently drop a limit).
Result<RawTemplate> ReadTemplate(const std::string& path);
Result<RawTemplate> ParseTemplate(const std::string& json_text, const std::string& name);

// A template by name ("human": <template_dir>/human.json, else the artist's own in UserTemplateFolder()) or by
// path (anything containing '/' or ending in .json), read and validated.
Result<Skeleton> LoadSkeleton(const std::string& name_or_path, const std::string& template_dir);
// A template's name: letters, digits, '_' and '-' only (at most 64), so that a name cannot point at another file.
bool IsTemplateName(const std::string& name);
// A template file's name ends in .json, in any case: what a project's template_file, the app's Template File…
// and --template take for a file rather than a name.
bool IsTemplateFileName(const std::string& path);

// A bone the character has beyond its base template's tree (a tail), with the joint at its end: both are `name`.
struct ExtraBone {
  std::string name;
  std::string parent;  // the joint it hangs from: the base's, or an earlier extra bone's
  double length = 0;
  Eigen::Vector3d rest_direction = Eigen::Vector3d::Zero();  // in the rest pose, template axes (unit)
};

// The template file at `base_path` made another character's: `name`, `description`, and each bone's length from
// `lengths` (by bone name, every bone); joints, frames, limits and rest pose are kept as they are, in the base's
// order. `extra` bones and joints follow the base's, with their rest directions and no limits. The text is
// checked by parsing it back.
Result<std::string> TemplateWithLengths(const std::string& base_path, const std::string& name,
                                        const std::string& description, const std::map<std::string, double>& lengths,
                                        const std::vector<ExtraBone>& extra = {});

// The file LoadSkeleton reads for `name_or_path`: the value itself when it is a path; for a name the bundled
// template, else the artist's own of that name, else (for the message) where the bundled one would be.
std::string TemplateFilePath(const std::string& name_or_path, const std::string& template_dir);
// Where a template's learned prior is looked for: beside its file, NAME.json → NAME.prior.json.
std::string PriorFilePath(const std::string& name_or_path, const std::string& template_dir);

}  // namespace keysketch::io
