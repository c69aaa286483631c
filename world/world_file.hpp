#pragma once
// Reading world files (format: docs/world-format.md) into a validated WorldSpec, with ladders expanded
// into branches. Every rejected value throws core::InputError naming the file, the field path
// (e.g. "branches[2].radius") and the reason; a missing file has ExitCode::MissingFile.
#include "world/world_spec.hpp"

#include <string>

namespace mloco::world {

/// Reads and validates the world file at `path`; WorldSpec::source is `path`.
WorldSpec loadWorldFile(const std::string& path);

/// Parses and validates world YAML text; `source` names it in errors and becomes WorldSpec::source.
WorldSpec parseWorld(const std::string& yaml_text, const std::string& source);

/// The world embedded in the binary (world/default_world.yaml), source "<default>".
WorldSpec defaultWorld();

/// The YAML text of the embedded default world, e.g. for `mloco` to print or save as a template.
std::string defaultWorldText();

}  // namespace mloco::world
