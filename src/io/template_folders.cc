#include "keysketch/io/template_folders.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "keysketch/io/data_folder.h"
#include "keysketch/io/template_file.h"

namespace keysketch::io {
namespace {

// The templates in `folder`, leaving out (with a problem) any named as one in `bundled_dir` or not as its file.
FolderTemplates LoadFolder(const std::string& folder, const std::string& bundled_dir) {
  FolderTemplates out;
  for (const std::string& name : TemplateNamesIn(folder)) {
    const std::string file = folder + "/" + name + ".json";
    if (!bundled_dir.empty() && TemplateIsIn(name, bundled_dir)) {
      out.problems.push_back(file + ": left out: `" + name + "` is a bundled template's name; rename the file");
      continue;
    }
    Result<Skeleton> skeleton = LoadSkeleton(file, folder);
    if (!skeleton) {
      out.problems.push_back(skeleton.error());
    } else if (skeleton->name != name) {
      // A project names its template: that name must find this file again.
      out.problems.push_back(file + ": left out: the template in it is named `" + skeleton->name + "`, not `" + name +
                             "`");
    } else {
      out.templates.push_back(std::move(*skeleton));
    }
  }
  return out;
}

}  // namespace

bool TemplateIsIn(const std::string& name, const std::string& folder) {
  std::error_code ec;
  return std::filesystem::exists(folder + "/" + name + ".json", ec);
}

std::vector<std::string> TemplateNamesIn(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string stem = it->path().stem().string();
    if (it->path().extension() == ".json" && stem.find('.') == std::string::npos && it->is_regular_file(ec)) {
      names.push_back(stem);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

FolderTemplates LoadTemplatesIn(const std::string& folder) { return LoadFolder(folder, ""); }

FolderTemplates LoadUserTemplates(const std::string& template_dir) {
  const std::string folder = UserTemplateFolder();
  return folder.empty() ? FolderTemplates{} : LoadFolder(folder, template_dir);
}

}  // namespace keysketch::io
