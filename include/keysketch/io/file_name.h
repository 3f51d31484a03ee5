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

}  // namespace keysketch::io
