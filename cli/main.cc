// keysketch: from drawn stick figures to ranked 3D poses, on the command line.
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "commands.h"

int main(int argc, char** argv) {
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (const CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
  return 1;
}
