#include "core/errors.hpp"

#include <filesystem>
#include <fstream>

namespace mloco::core {

void requireReadableFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path, "", "file does not exist", ExitCode::MissingFile);
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a directory, not a file", ExitCode::MissingFile);
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot be opened for reading", ExitCode::MissingFile);
}

}  // namespace mloco::core
