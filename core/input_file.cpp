#include "core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/errors.hpp"
#include "core/file_kind.hpp"

namespace mloco::core {
namespace {

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string readInputFile(const std::string& path, std::uint64_t max_bytes, const std::string& what,
                          const std::string& option) {
  if (path.empty()) throw InputError(path, "", "no file name given", ExitCode::MissingFile);
  // O_NONBLOCK: opening a FIFO without a writer must not wait for one (it is refused below).
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (fd.get() < 0) {
    const int e = errno;
    throw InputError(
        path, "", e == ENOENT ? "file does not exist" : std::string("cannot be opened: ") + std::strerror(e),
        ExitCode::MissingFile);
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    throw InputError(path, "", std::string("cannot be examined: ") + std::strerror(errno),
                     ExitCode::MissingFile);
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "", "is " + fileKind(st.st_mode) + ", not a regular file", ExitCode::MissingFile);
  const auto tooLarge = [&](const std::string& size) {
    return InputError(path, "",
                      "the " + what + " file holds " + size + " bytes, more than the limit of " +
                          std::to_string(max_bytes) + " bytes (raise it with `mloco " + option + " MB ...`)");
  };
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) throw tooLarge(std::to_string(st.st_size));
  // Back to blocking reads (a regular file never blocks; the flag only mattered for open).
  ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", std::string("read error: ") + std::strerror(errno), ExitCode::MissingFile);
    }
    // A file in /proc reports size 0 and may be longer; one that grows while read is cut here.
    if (bytes.size() + static_cast<std::size_t>(n) > max_bytes)
      throw tooLarge("more than " + std::to_string(max_bytes));
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace mloco::core
