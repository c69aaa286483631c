#pragma once
// Writing output files without ever destroying a file the user did not name (README.md, "Output
// files"). Every writer of mloco (recordings, HTML replays, pictures, plots, CSV and JSON reports) goes
// through writeOutputFile:
//  - the bytes go to a temporary file with an unpredictable name in the target's directory, created
//    with O_CREAT|O_EXCL|O_NOFOLLOW (an existing file or symbolic link of that name is never opened),
//    every write, the fsync and the close are checked, and only a complete file is renamed over the
//    target;
//  - only a regular file is ever replaced. A directory, a device (/dev/null, /dev/full), a FIFO, a
//    socket, or a path on a kernel pseudo file system (/proc, /sys) is refused with
//    ExitCode::BadInput. A symbolic link to a regular file is written through: the file it points to
//    is replaced (keeping its permission bits) and the link stays; a link to anything else, or a
//    dangling one, is refused.
// Commands call checkOutputFile / checkOutputDirectory before any heavy work, so that a bad output
// name fails at once; these also refuse an output that is one of the command's input files.
#include <string>
#include <vector>

namespace mloco::core {

/// Writes `bytes` to `path` as described above. Throws InputError(path, "", reason, BadInput).
void writeOutputFile(const std::string& path, const std::string& bytes);

/// Checks, without writing it, that `path` can be written by writeOutputFile: its directory exists
/// and takes a new file (probed by creating and removing a temporary file), the path is absent or a
/// regular file (or a link to one), and it is none of `inputs`. Throws InputError(path, field, reason,
/// BadInput); `field` names the option (e.g. "--record").
void checkOutputFile(const std::string& path, const std::vector<std::string>& inputs = {},
                     const std::string& field = "");

/// The same for an output directory that will receive the files `names`: `dir` is a directory (or a
/// link to one) or does not exist yet and its nearest existing ancestor is a writable directory; each
/// existing `dir/name` is a regular file and none is one of `inputs`.
void checkOutputDirectory(const std::string& dir, const std::vector<std::string>& names,
                          const std::vector<std::string>& inputs = {}, const std::string& field = "");

/// Creates `dir` and missing parents (as create_directories); failures are InputError(dir, field, ...,
/// BadInput) instead of std::filesystem errors.
void createOutputDirectory(const std::string& dir, const std::string& field = "");

}  // namespace mloco::core
