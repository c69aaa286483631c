// libFuzzer harness: parseWorld on arbitrary bytes must either return a world or throw core::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.hpp"
#include "world/world_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mloco::world::WorldSpec world = mloco::world::parseWorld(text, "<fuzz>");
    (void)world.branches.size();
  } catch (const mloco::core::Error&) {
  }
  return 0;
}
