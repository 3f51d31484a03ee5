#include "keysketch/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string_view>
#include <system_error>

namespace keysketch::io {
namespace {

namespace fs = std::filesystem;

// For the interrupted-write tests only (tests/cli/interrupted_write_test.sh): KEYSKETCH_TEST_PAUSE_WRITE=half
// stops after writing half the temporary, =rename after writing all of it but before the rename; either says so
// on stderr and waits to be killed.
void PauseForTest(std::string_view when, const std::string& temporary) {
  const char* pause = std::getenv("KEYSKETCH_TEST_PAUSE_WRITE");
  if (!pause || when != pause) return;
  std::cerr << "keysketch: paused writing " << temporary << " (" << when << ")" << std::endl;
  for (;;) ::pause();
}

// Writes all of `bytes` to `fd`, also after short writes and interrupted calls.
bool WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

std::string Reason(int error) { return std::string(" (") + std::strerror(error) + ")"; }

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  // A link is followed, so the file it names is replaced and the link stays. A device or a pipe (-o /dev/stdout)
  // is written in place: renaming over it would replace it.
  std::error_code ec;
  fs::path target = path;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path resolved = fs::weakly_canonical(path, ec);
    if (!ec) target = resolved;
  }
  const auto status = fs::status(target, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) {
    std::ofstream out(target, std::ios::binary);
    if (!out || !out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) || !out.flush()) {
      return Error{path + ": cannot write the file"};
    }
    return Status::Ok();
  }
  // The temporary sits beside the target so the rename stays on one file system; it is flushed to the disk
  // before the rename and the folder after, so a power cut also leaves the old or the new file.
  const std::string temporary = target.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return Error{path + ": cannot write the file" + Reason(errno)};
  const std::string_view all(bytes);
  bool ok = WriteAll(fd, all.substr(0, all.size() / 2));
  if (ok) PauseForTest("half", temporary);
  ok = ok && WriteAll(fd, all.substr(all.size() / 2));
  int error = ok ? 0 : errno;
  if (ok && ::fsync(fd) != 0 && errno != EINVAL) {  // EINVAL: a file (such as /dev/full) that cannot be synced
    ok = false;
    error = errno;
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (!ok) {
    fs::remove(temporary, ec);
    return Error{path + ": cannot write the file" + Reason(error)};
  }
  PauseForTest("rename", temporary);
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    error = errno;
    fs::remove(temporary, ec);
    return Error{path + ": cannot write the file" + Reason(error)};
  }
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  if (const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return Status::Ok();
}

}  // namespace keysketch::io
