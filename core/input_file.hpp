#pragma once
// Reading an input file whole, safely: only regular files are read (a FIFO, a device such as
// /dev/zero, a directory or a socket is refused without blocking), and at most `max_bytes` are read
// (a file that is or grows larger is refused), so no input can hang the command or exhaust memory.
#include <cstdint>
#include <string>

namespace mloco::core {

/// The contents of `path`. Throws InputError(path, "", reason): ExitCode::MissingFile if it does not
/// exist, is not a regular file or cannot be read; ExitCode::BadInput if it holds more than
/// `max_bytes` (`what` names the kind of file in that message, e.g. "URDF", and `option` the
/// command-line override of the limit).
std::string readInputFile(const std::string& path, std::uint64_t max_bytes, const std::string& what,
                          const std::string& option);

}  // namespace mloco::core
