// keysketch: from drawn stick figures to ranked 3D poses, on the command line.
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <map>
#include <new>
#include <streambuf>
#include <string>

#include "commands.h"
#include "keysketch/io/message_text.h"
#include "keysketch/version.h"

int keysketch::cli::Fail(const std::string& message) {
  // The readers quote what they show of a file short and escaped; this holds for every message whatever it says
  // (a path or an option value as typed, too): one line, of bounded length.
  std::cerr << "keysketch: " << keysketch::io::ForMessage(message, keysketch::kMaxMessageChars) << "\n";
  return 2;
}

std::string& keysketch::cli::CommandLine() {
  static std::string line;
  return line;
}

namespace {

// A standard stream the caller closed (`>&-`) gets /dev/null opened the wrong way round in its place: writes fail
// with EBADF as they would on the closed descriptor, and the first file keysketch opens cannot become descriptor 1
// and receive what is printed.
void KeepStandardStreamsClosed() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int null = ::open("/dev/null", (fd == 0 ? O_WRONLY : O_RDONLY) | O_CLOEXEC);
    if (null >= 0 && null != fd) {
      ::dup2(null, fd);
      ::close(null);
    }
  }
}

// Standard output for std::cout, written with write(2) so the first error is kept with its errno: stdio's own
// buffer loses why a write failed by the time the failure shows. After an error nothing more is written.
class StdoutBuffer : public std::streambuf {
 public:
  StdoutBuffer() { setp(buffer_, buffer_ + sizeof buffer_); }
  int error() const { return error_; }

 protected:
  int overflow(int c) override {
    if (!Flush()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Flush() ? 0 : -1; }

 private:
  bool Flush() {
    // A name from the command line or a file (a page called "\x1b[31m.png") must not drive the terminal: control
    // bytes but line breaks and tabs are written as escapes, as messages write them. Nothing printed here is binary
    // (files, and /dev/stdout as -o, are written by WriteFileAtomically), and JSON escapes its own.
    std::string shown;
    shown.reserve(static_cast<size_t>(pptr() - pbase()));
    for (const char* c = pbase(); c < pptr(); ++c) {
      const auto byte = static_cast<unsigned char>(*c);
      if ((byte < 0x20 && byte != '\n' && byte != '\t') || byte == 0x7f) {
        static const char kHex[] = "0123456789abcdef";
        shown += {'\\', 'x', kHex[byte >> 4], kHex[byte & 15]};
      } else {
        shown += *c;
      }
    }
    const char* p = shown.data();
    size_t n = shown.size();
    setp(buffer_, buffer_ + sizeof buffer_);
    while (n > 0 && error_ == 0) {
      const ssize_t written = ::write(STDOUT_FILENO, p, n);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {
        error_ = written < 0 ? errno : EIO;
        break;
      }
      p += written;
      n -= static_cast<size_t>(written);
    }
    return error_ == 0;
  }

  char buffer_[1 << 16];
  int error_ = 0;
};

// Whatever a command printed must have reached standard output: `keysketch reconstruct ... -o - > /dev/full` once
// exited 0 having written nothing. Status 2 and one line when it did not (unless the command failed already: its
// own line is the one to read).
int CheckStandardOutput(int code, const StdoutBuffer& out) {
  std::cout.flush();
  if (out.error() == 0 || (code != 0 && code != keysketch::cli::kSomeFiguresRefused)) return code;
  return keysketch::cli::Fail(std::string("cannot write to standard output (") + std::strerror(out.error()) + ")");
}

}  // namespace

int main(int argc, char** argv) {
  KeepStandardStreamsClosed();
  // Never destroyed: std::cout is flushed at exit, after main's statics are gone.
  auto* const out = new StdoutBuffer;
  std::cout.rdbuf(out);
  for (int i = 0; i < argc; ++i) {
    keysketch::cli::CommandLine() += (i ? " " : "") + std::string(i ? argv[i] : "keysketch");
  }
  CLI::App app{
      "keysketch: turn 2D stick-figure drawings into 3D poses.\n"
      "Each drawn bone may point towards or away from the viewer; keysketch culls the impossible poses\n"
      "with joint limits, ranks the rest and suggests one single-bone flip per bone."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "keysketch " KEYSKETCH_VERSION);
  std::map<const CLI::App*, keysketch::cli::Action> actions;
  auto add = [&](keysketch::cli::Action action) { actions[app.get_subcommands({}).back()] = std::move(action); };
  add(keysketch::cli::RegisterPoses(&app));
  add(keysketch::cli::RegisterExport(&app));
  add(keysketch::cli::RegisterReconstruct(&app));
  add(keysketch::cli::RegisterEval(&app));
  add(keysketch::cli::RegisterFitPrior(&app));
  add(keysketch::cli::RegisterScan(&app));
  add(keysketch::cli::RegisterTemplate(&app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    // Like every other error: one line, "keysketch: " first.
    std::string message = e.what();
    for (char& c : message) c = c == '\n' ? ' ' : c;
    std::string help = "keysketch";
    for (const CLI::App* sub : app.get_subcommands()) help += " " + sub->get_name();
    if (app.get_subcommands().empty() && message.find("A subcommand is required") != std::string::npos) {
      std::string commands;
      for (const CLI::App* sub : app.get_subcommands({})) commands += (commands.empty() ? "" : ", ") + sub->get_name();
      const std::string first = argc > 1 ? argv[1] : "";
      message = !first.empty() && first[0] != '-' ? "'" + first + "' is not a command; the commands are " + commands
                                                  : "give a command: " + commands;
    }
    std::cerr << "keysketch: " << message << " (see " << help << " --help)\n";
    return 2;  // bad input, as every other refusal: CLI11's own codes (105, 106...) mean nothing to a script
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    // Every reader is bounded, but a bound is not a promise that memory is there: running out is one line and
    // status 2 like any other failure, never an abort with std::bad_alloc.
    int code = 2;
    try {
      code = actions.at(sub)();
    } catch (const std::bad_alloc&) {
      code = keysketch::cli::Fail("out of memory while running `keysketch " + sub->get_name() + "`");
    }
    return CheckStandardOutput(code, *out);
  }
  return 1;
}
