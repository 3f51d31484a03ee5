// Runs the built keysketch program as a user does, for the command-line tests: exit code, stdout and stderr, and
// the contract every bad input meets.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace keysketch::cli_testing {

struct Output {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `keysketch <args>` in `dir` with the bundled templates and, for the artist's own, `dir`/user-data/keysketch/
// templates (XDG_DATA_HOME), never the real home's; stdout through popen, stderr through a file.
// `wrapper` goes before the program, e.g. "timeout 20" for a run that must not block.
inline Output Keysketch(const testing::TempDir& dir, const std::string& args, const std::string& wrapper = "") {
  const std::string err_file = dir / ".stderr";
  const std::string command =
      "cd " + Quoted(dir.path().string()) + " && KEYSKETCH_TEMPLATES=" + Quoted(KEYSKETCH_TEMPLATE_DIR) +
      " XDG_DATA_HOME=" + Quoted(dir / "user-data") + " " + wrapper + (wrapper.empty() ? "" : " ") +
      Quoted(KEYSKETCH_CLI) + " " + args + " 2>" + Quoted(err_file);
  Output result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "cannot run " << command;
    return result;
  }
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = ReadText(err_file);
  std::filesystem::remove(err_file);
  return result;
}

// Checks the contract for a bad input: non-zero exit, nothing on stdout, one line on stderr starting with
// "keysketch: " that contains each of `parts`.
inline void ExpectOneLineError(const Output& o, const std::vector<std::string>& parts) {
  EXPECT_NE(o.exit_code, 0);
  EXPECT_THAT(o.out, ::testing::IsEmpty());
  EXPECT_THAT(o.err, ::testing::StartsWith("keysketch: "));
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_FALSE(o.err.empty() || o.err.back() != '\n') << o.err;
  for (const std::string& part : parts) EXPECT_THAT(o.err, ::testing::HasSubstr(part));
}

}  // namespace keysketch::cli_testing
