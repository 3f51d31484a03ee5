// keysketch: from drawn stick figures to ranked 3D poses, on the command line.
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"

int keysketch::cli::Fail(const std::string& message) {
  std::cerr << "keysketch: " << message << "\n";
  return 2;
}

std::string& keysketch::cli::CommandLine() {
  static std::string line;
  return line;
}

int main(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    keysketch::cli::CommandLine() += (i ? " " : "") + std::string(i ? argv[i] : "keysketch");
  }
  CLI::App app{"keysketch: turn 2D stick-figure drawings into 3D poses.\n"
               "Each drawn bone may point towards or away from the viewer; keysketch culls the impossible poses\n"
               "with joint limits, ranks the rest and suggests one single-bone flip per bone."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "keysketch 0.1.0");
  std::map<const CLI::App*, keysketch::cli::Action> actions;
  auto add = [&](keysketch::cli::Action action) { actions[app.get_subcommands({}).back()] = std::move(action); };
  add(keysketch::cli::RegisterPoses(&app));
  add(keysketch::cli::RegisterExport(&app));
  add(keysketch::cli::RegisterReconstruct(&app));
  add(keysketch::cli::RegisterEval(&app));
  add(keysketch::cli::RegisterFitPrior(&app));
  add(keysketch::cli::RegisterScan(&app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    // Like every other error: one line, "keysketch: " first.
    std::string message = e.what();
    for (char& c : message) c = c == '\n' ? ' ' : c;
    std::string help = "keysketch";
    for (const CLI::App* sub : app.get_subcommands()) help += " " + sub->get_name();
    std::cerr << "keysketch: " << message << " (see " << help << " --help)\n";
    return e.get_exit_code();
  }
  for (const CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
  return 1;
}
