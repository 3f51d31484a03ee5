#include "keysketch/io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace keysketch::io {

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  // A device, a pipe or a link (-o /dev/stdout) is written in place: renaming over it would replace it.
  std::error_code status_error;
  const auto status = std::filesystem::symlink_status(path, status_error);
  if (!status_error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_directory(std::filesystem::status(path, status_error))) {
    std::ofstream out(path, std::ios::binary);
    if (!out || !out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) || !out.flush()) {
      return Error{path + ": cannot write the file"};
    }
    return Status::Ok();
  }
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out || !out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) || !out.flush()) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return Error{path + ": cannot write the file"};
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return Error{path + ": cannot write the file (" + ec.message() + ")"};
  }
  return Status::Ok();
}

}  // namespace keysketch::io
