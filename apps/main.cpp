// `mloco`: the command line. Parses the subcommand, runs it, and turns errors into a one-line message
// on stderr plus the exit code of their class.
#include <spdlog/spdlog.h>

#include <iostream>

#include "apps/command.hpp"
#include "core/errors.hpp"

int main(int argc, char** argv) {
  using mloco::core::ExitCode;
  CLI::App app{"mloco: multi-locomotion (brachiation, biped, quadruped) for an ape-like robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mloco 0.1.0");
  mloco::apps::CommandList commands;
  mloco::apps::addInfoCommand(app, commands);
  mloco::apps::addSimCommand(app, commands);
  mloco::apps::addReplayCommand(app, commands);
  mloco::apps::addPlanCommand(app, commands);
  mloco::apps::addBrachiateCommand(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(ExitCode::Usage);
  }
  spdlog::set_pattern("[%l] %v");
  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const mloco::core::Error& e) {
      std::cerr << "mloco " << command.app->get_name() << ": error: " << e.what() << "\n";
      return static_cast<int>(e.code());
    } catch (const std::exception& e) {
      std::cerr << "mloco " << command.app->get_name() << ": internal error: " << e.what() << "\n";
      return static_cast<int>(ExitCode::Internal);
    }
  }
  return static_cast<int>(ExitCode::Usage);
}
