#include "keysketch/io/data_folder.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace keysketch::io {

std::string DataFolder() {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = program.parent_path().parent_path() / "share" / "keysketch";
    if (fs::is_directory(installed / "templates", error)) return installed.string();
  }
  return KEYSKETCH_SOURCE_DIR;
}

std::string UserTemplateFolder() {
  const char* data = std::getenv("XDG_DATA_HOME");
  // The XDG rule: a relative XDG_DATA_HOME is invalid and is ignored.
  if (data && data[0] == '/') return std::string(data) + "/keysketch/templates";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.local/share/keysketch/templates";
  return "";
}

}  // namespace keysketch::io
