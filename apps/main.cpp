// `mloco`: the command line. Parses the subcommand, runs it, and turns errors into a one-line message
// on stderr plus the exit code of their class.
#include <spdlog/spdlog.h>

#include <cctype>
#include <cmath>
#include <iostream>

#include "apps/command.hpp"
#include "core/errors.hpp"
#include "core/limits.hpp"

namespace {

/// Refuses "nan", "inf" and numbers that overflow to them in every numeric option, so that e.g.
/// `--duration nan` is a usage error (a NaN passes CLI11's Range checks, as every comparison with it
/// is false).
CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string lowered;
        for (unsigned char c : text) lowered += static_cast<char>(std::tolower(c));
        if (lowered.find("nan") != std::string::npos || lowered.find("inf") != std::string::npos)
          return "'" + text + "' is not a finite number";
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && *end == '\0' && !std::isfinite(value))
          return "'" + text + "' is out of range";
        return {};
      },
      "FINITE", "finite number");
}

void requireFiniteNumbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    if (type.find("FLOAT") != std::string::npos || type.find("INT") != std::string::npos ||
        type.find("UINT") != std::string::npos)
      option->check(finiteNumber());
  }
  for (CLI::App* sub : app.get_subcommands({})) requireFiniteNumbers(*sub);
}

/// The resource budgets of core/limits.hpp, overridable for one run (README.md, "Limits").
void addLimitOptions(CLI::App& app) {
  auto& l = mloco::core::limits();
  const auto megabytes = [](std::uint64_t& bytes) {
    return [&bytes](const std::uint64_t& mb) { bytes = mb << 20; };
  };
  app.add_option("--limit-links", l.links, "most links (and joints) of a robot model")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 24))
      ->capture_default_str();
  app.add_option("--limit-branches", l.branches, "most branches (ladder rungs included) of a world")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 24))
      ->capture_default_str();
  app.add_option("--limit-steps", l.steps, "most physics steps (duration / timestep) of an episode")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40))
      ->capture_default_str();
  app.add_option_function<std::uint64_t>("--limit-text-mb", megabytes(l.text_bytes),
                                         "largest URDF or world file [MiB] (default 16)")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 20));
  app.add_option_function<std::uint64_t>("--limit-recording-mb", megabytes(l.recording_bytes),
                                         "largest recording file [MiB] (default 1024)")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 24));
}

}  // namespace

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
  mloco::apps::addWalkCommand(app, commands);
  mloco::apps::addCalibrateCommand(app, commands);
  mloco::apps::addTraverseCommand(app, commands);
  mloco::apps::addTransitionCommand(app, commands);
  addLimitOptions(app);
  // The limits may also follow the subcommand: `mloco sim --limit-steps N ...`.
  for (CLI::App* sub : app.get_subcommands({})) sub->fallthrough();
  requireFiniteNumbers(app);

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
