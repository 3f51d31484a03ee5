// The keysketch subcommands. Each Register* adds its subcommand to the app and returns the action to run when it
// is chosen; the action returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace keysketch::cli {

using Action = std::function<int()>;

// Prints "keysketch: <message>" as one line on stderr and returns 2, the exit status for bad input.
int Fail(const std::string& message);

// `keysketch scan`'s exit status when it read and wrote some of a page's figures and refused others (each a
// warning): the work done is kept, and a script can tell that the page was not read whole.
inline constexpr int kSomeFiguresRefused = 3;

// The command line as typed (set by main), for reports that say how they were made.
std::string& CommandLine();

Action RegisterPoses(CLI::App* app);
Action RegisterExport(CLI::App* app);
Action RegisterReconstruct(CLI::App* app);
Action RegisterEval(CLI::App* app);
Action RegisterFitPrior(CLI::App* app);
Action RegisterScan(CLI::App* app);
Action RegisterTemplate(CLI::App* app);

}  // namespace keysketch::cli
