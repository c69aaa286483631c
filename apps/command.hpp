#pragma once
// The `mloco` subcommands. Each one adds itself to the CLI11 app and returns what to run when chosen;
// apps/main.cpp lists them and maps errors to exit codes (core/errors.hpp).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace mloco::apps {

struct Command {
  CLI::App* app = nullptr;   ///< the subcommand inside the top-level app
  std::function<int()> run;  ///< returns the process exit code
};

using CommandList = std::vector<Command>;

// One function per subcommand, each defined in apps/<name>_command.cpp.
void addInfoCommand(CLI::App& app, CommandList& commands);
void addSimCommand(CLI::App& app, CommandList& commands);
void addReplayCommand(CLI::App& app, CommandList& commands);
void addPlanCommand(CLI::App& app, CommandList& commands);
void addBrachiateCommand(CLI::App& app, CommandList& commands);
void addWalkCommand(CLI::App& app, CommandList& commands);
void addCalibrateCommand(CLI::App& app, CommandList& commands);
void addTraverseCommand(CLI::App& app, CommandList& commands);
void addTransitionCommand(CLI::App& app, CommandList& commands);

}  // namespace mloco::apps
