#include "keysketch/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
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
// on stderr, naming the temporary, and waits to be killed.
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

// The process's umask, read without changing it (umask(2) can only set it, which would race with other threads
// creating files); 022 where /proc does not say.
mode_t CurrentUmask() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::strtoul(line.c_str() + 6, nullptr, 8));
  }
  return 022;
}

// The folder of `target` and the prefix of its temporaries there: "dir/.name." (hidden, and named for the target
// so a leftover says whose it was).
std::string TemporaryPrefix(const fs::path& target) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return (folder / ("." + target.filename().string() + ".")).string();
}

}  // namespace

std::string TemporaryPattern(const std::string& path) { return TemporaryPrefix(path) + "XXXXXX"; }

namespace {

// A link is followed, so the file it names is replaced and the link stays.
fs::path WriteTarget(const std::string& path) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path resolved = fs::weakly_canonical(path, ec);
    if (!ec) return resolved;
  }
  return path;
}

// The new file gets the old one's permissions (and owner, where we may), or what a new file would get under the
// umask; mkostemp made it 0600. 0, or the errno that stopped it.
int TakePermissions(int fd, const fs::path& target) {
  struct stat old {};
  if (::stat(target.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
    // The owner first: fchown may clear set-user-ID bits that fchmod then sets back.
    if (old.st_uid != ::geteuid() || old.st_gid != ::getegid()) (void)!::fchown(fd, old.st_uid, old.st_gid);
    return ::fchmod(fd, old.st_mode & 07777) == 0 ? 0 : errno;
  }
  return ::fchmod(fd, 0666 & ~CurrentUmask()) == 0 ? 0 : errno;
}

// Writes `bytes` to `fd` and flushes them to the disk, then closes it: 0, or the errno that stopped it.
int WriteAndClose(int fd, const std::string& bytes, const std::string& temporary) {
  const std::string_view all(bytes);
  bool ok = WriteAll(fd, all.substr(0, all.size() / 2));
  if (ok) PauseForTest("half", temporary);
  ok = ok && WriteAll(fd, all.substr(all.size() / 2));
  int error = ok ? 0 : errno;
  if (ok && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const fs::path target = WriteTarget(path);
  // A device or a pipe (-o /dev/stdout) is written in place: renaming over it would replace it.
  std::error_code ec;
  const auto status = fs::status(target, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) {
    std::ofstream out(target, std::ios::binary);
    if (!out || !out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) || !out.flush()) {
      return Error{path + ": cannot write the file"};
    }
    return Status::Ok();
  }
  // The temporary sits beside the target so the rename stays on one file system. Its name is new for every write
  // (mkostemp: O_CREAT | O_EXCL, so nothing planted under it, a link included, is ever opened or followed), so
  // two writers to one target never share one and whichever renames last leaves its whole file. It is flushed to
  // the disk before the rename and the folder after, so a power cut also leaves the old or the new file.
  std::string temporary = TemporaryPattern(target.string());
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);
  if (fd < 0) return Error{path + ": cannot write the file" + Reason(errno)};
  int error = TakePermissions(fd, target);
  if (error != 0) {
    ::close(fd);
  } else {
    error = WriteAndClose(fd, bytes, temporary);
  }
  if (error != 0) {
    ::unlink(temporary.c_str());
    return Error{path + ": cannot write the file" + Reason(error)};
  }
  PauseForTest("rename", temporary);
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    error = errno;
    ::unlink(temporary.c_str());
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
