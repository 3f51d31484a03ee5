#include "keysketch/io/output_check.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <filesystem>
#include <optional>

namespace keysketch::io {

Status CheckOutputName(const std::string& output, const std::string& extension, const std::string& refusal) {
  if (output.empty() || output == "-") return Status::Ok();
  std::error_code ec;
  const auto status = std::filesystem::status(output, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_directory(status)) {
    return Status::Ok();
  }
  std::string has = std::filesystem::path(output).extension().string();
  for (char& c : has) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (has == extension) return Status::Ok();
  return Error{output + ": " + refusal};
}

bool SameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty() || a == "-" || b == "-") return false;
  // Links followed as far as the names exist: two names of one file to be written, through a linked folder too.
  const auto canonical = [](const std::string& name) -> std::optional<std::filesystem::path> {
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(name, ec);
    if (ec || absolute.empty()) return std::nullopt;  // no working folder to resolve it in
    std::filesystem::path resolved = std::filesystem::weakly_canonical(absolute, ec);
    if (ec) return std::nullopt;
    return resolved;
  };
  const auto canonical_a = canonical(a), canonical_b = canonical(b);
  if (!canonical_a || !canonical_b) return false;
  if (canonical_a == canonical_b) return true;
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

Status CheckOutput(const std::string& output, const std::vector<std::string>& inputs, bool force) {
  if (output.empty() || output == "-") return Status::Ok();
  struct stat s {};
  if (::stat(output.c_str(), &s) != 0) {
    // Nothing there yet. A folder that is missing is said now, not after the work (the write would say it too).
    const std::filesystem::path folder = std::filesystem::path(output).parent_path();
    std::error_code ec;
    if (errno == ENOENT && !folder.empty() && !std::filesystem::exists(folder, ec) && !ec) {
      return Error{output + ": the folder " + folder.string() + " does not exist"};
    }
    return Status::Ok();  // or unreachable: the write says why
  }
  if (S_ISDIR(s.st_mode)) return Error{output + ": is a folder; give a file name"};
  if (!S_ISREG(s.st_mode)) return Status::Ok();  // a device or a pipe is written to
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (std::filesystem::equivalent(output, input, ec) && !ec) {
      const std::string same = input == output ? "" : " (" + input + ")";
      return Error{output + ": is also an input" + same + "; writing it would replace what is read"};
    }
  }
  // Mode bits, not access(2): as root access(W_OK) always succeeds, yet a 0444 file says "do not replace me".
  const bool read_only =
      (s.st_mode & 0222) == 0 || (::geteuid() != 0 && ::access(output.c_str(), W_OK) != 0 && errno == EACCES);
  if (read_only && !force) return Error{output + ": is read-only; pass --force to replace it"};
  return Status::Ok();
}

}  // namespace keysketch::io
