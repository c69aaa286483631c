#include "core/check.hpp"

#include <filesystem>

namespace mloco::core {

Error internalError(const std::string& field, const std::string& reason) {
  return Error(ExitCode::Internal, "internal error: " + field + ": " + reason);
}

void failedCheck(const char* condition, const char* file, int line, const std::string& message) {
  const std::string where = std::filesystem::path(file).filename().string() + ":" + std::to_string(line);
  throw Error(ExitCode::Internal, "internal check failed at " + where + " (" + condition + "): " + message);
}

}  // namespace mloco::core
