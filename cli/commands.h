// The keysketch subcommands. Each Register* adds its subcommand to the app and returns the action to run when it
// is chosen; the action returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace keysketch::cli {

using Action = std::function<int()>;

Action RegisterPoses(CLI::App* app);
Action RegisterExport(CLI::App* app);
Action RegisterReconstruct(CLI::App* app);

}  // namespace keysketch::cli
