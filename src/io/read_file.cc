#include "keysketch/io/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>

namespace keysketch::io {
namespace {

// Why a file that is not a regular file is refused, or empty when it is one.
std::string NotAFile(const struct stat& s) {
  if (S_ISREG(s.st_mode)) return "";
  if (S_ISDIR(s.st_mode)) return "is a folder, not a file";
  if (S_ISCHR(s.st_mode) || S_ISBLK(s.st_mode)) return "is a device, not a file";
  if (S_ISFIFO(s.st_mode)) return "is a pipe (FIFO), not a file";
  if (S_ISSOCK(s.st_mode)) return "is a socket, not a file";
  return "is not a regular file";
}

std::string TooBig(const std::string& path, std::int64_t size, std::int64_t max_bytes) {
  return path + ": the file is " + std::to_string(size) + " bytes; at most " + std::to_string(max_bytes) + " are read";
}

// Closes the descriptor on every way out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

Result<std::string> ReadFileBounded(const std::string& path, std::int64_t max_bytes) {
  // stat before opening: opening a FIFO for reading blocks until a writer comes, and a device may never end.
  struct stat before {};
  if (::stat(path.c_str(), &before) != 0) {
    const int error = errno;
    if (error == ENOENT) return Error{path + ": cannot open the file"};
    return Error{path + ": cannot open the file (" + std::strerror(error) + ")"};
  }
  if (const std::string why = NotAFile(before); !why.empty()) return Error{path + ": " + why};
  if (before.st_size > max_bytes) return Error{TooBig(path, before.st_size, max_bytes)};
  // O_NONBLOCK: should the name have become a FIFO since the stat, the open returns at once and fstat refuses it.
  Fd in{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK)};
  if (in.fd < 0) return Error{path + ": cannot open the file (" + std::strerror(errno) + ")"};
  struct stat opened {};
  if (::fstat(in.fd, &opened) != 0) return Error{path + ": cannot read the file (" + std::strerror(errno) + ")"};
  if (const std::string why = NotAFile(opened); !why.empty()) return Error{path + ": " + why};
  if (opened.st_size > max_bytes) return Error{TooBig(path, opened.st_size, max_bytes)};
  try {
    std::string bytes;
    bytes.reserve(static_cast<size_t>(opened.st_size));
    // Read until the end, but never more than one byte past the bound: a file that grows while it is read (a log
    // being written, /proc files that report size 0) still cannot take more.
    char buffer[1 << 16];
    for (;;) {
      const std::int64_t room = max_bytes + 1 - static_cast<std::int64_t>(bytes.size());
      const ssize_t n = ::read(in.fd, buffer, static_cast<size_t>(std::min<std::int64_t>(sizeof buffer, room)));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return Error{path + ": cannot read the file (" + std::strerror(errno) + ")"};
      if (n == 0) break;
      bytes.append(buffer, static_cast<size_t>(n));
      if (static_cast<std::int64_t>(bytes.size()) > max_bytes) {
        return Error{path + ": the file grew past " + std::to_string(max_bytes) + " bytes while it was read; at most " +
                     std::to_string(max_bytes) + " are read"};
      }
    }
    return bytes;
  } catch (const std::bad_alloc&) {
    return Error{path + ": out of memory reading the file (" + std::to_string(opened.st_size) + " bytes)"};
  }
}

}  // namespace keysketch::io
