// libFuzzer harness: decodeRecording on arbitrary bytes must either return a valid recording (which
// then encodes again) or throw core::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.hpp"
#include "world/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const mloco::world::Recording r = mloco::world::decodeRecording(bytes, "<fuzz>");
    (void)mloco::world::encodeRecording(r);
  } catch (const mloco::core::Error&) {
  }
  return 0;
}
