#include "keysketch/io/data_folder.h"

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

}  // namespace keysketch::io
