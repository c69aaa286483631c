// libFuzzer harness: RobotModel::parse on arbitrary bytes must either return a model or throw
// core::Error (never crash, hang, leak or exceed the link budget's memory). Build: MLOCO_FUZZ=ON.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.hpp"
#include "robots/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mloco::robots::RobotModel model = mloco::robots::RobotModel::parse(text, "<fuzz>");
    (void)model.totalMass();
  } catch (const mloco::core::Error&) {
  }
  return 0;
}
