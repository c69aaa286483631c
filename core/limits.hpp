#pragma once
// Resource budgets that every loader checks before it allocates or simulates, so that a hostile or
// careless input is refused in well under a second instead of eating the machine. The defaults are
// documented in README.md ("Limits"); `mloco --limit-NAME VALUE ...` overrides them for one run
// (apps/main.cpp). A refusal is a core::InputError with ExitCode::BadInput that names the budget, the
// number found and the option that raises it.
#include <cstdint>
#include <string>

namespace mloco::core {

struct Limits {
  /// Links of one robot model (URDF), counted before the XML is parsed.
  std::uint64_t links = 256;
  /// Branches of one world, ladder rungs included, counted before they are built.
  std::uint64_t branches = 500;
  /// Physics steps of one episode: duration / timestep.
  std::uint64_t steps = 10'000'000;
  /// Bytes of a text input (URDF, world YAML).
  std::uint64_t text_bytes = 16ull << 20;
  /// Bytes of a binary recording.
  std::uint64_t recording_bytes = 1ull << 30;
};

/// The limits in force for this process (set once by the command line before any work starts).
Limits& limits();

/// Throws InputError(source, field, "... exceeds the budget ...", BadInput) if `value` > `budget`;
/// `what` names the counted thing ("links", "branches"), `option` the override ("--limit-links").
void requireWithinBudget(std::uint64_t value, std::uint64_t budget, const std::string& what,
                         const std::string& option, const std::string& source, const std::string& field);

/// The step budget: refuses an episode of `duration` [s] at `timestep` [s] beyond limits().steps
/// (or with a non-finite or non-positive ratio), naming `source`.
void requireStepBudget(double duration, double timestep, const std::string& source);

}  // namespace mloco::core
