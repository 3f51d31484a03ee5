// What a file's name says it holds.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace keysketch::io {

// The name's extension in lower case, with its dot (".glb"), as formats are chosen by: "" when there is none.
inline std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// A path a file holds relative to its own folder (a project's character, beside the project), as it is opened
// from `folder`: `folder / path`, lexically normal; an absolute path as it is, "" as it is.
inline std::string InFolder(const std::string& path, const std::filesystem::path& folder) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (folder / path).lexically_normal().string();
}

}  // namespace keysketch::io
