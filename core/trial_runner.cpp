#include "core/trial_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>

#include "core/errors.hpp"

namespace mloco::core {
namespace {

bool writeAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool readAll(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace

std::vector<double> runInChild(const std::function<std::vector<double>()>& work) {
  int fds[2];
  if (::pipe(fds) != 0)
    throw Error(ExitCode::Internal, std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(ExitCode::Internal, std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    // Message framing: int64 n >= 0 then n doubles, or -len then an error text of len bytes.
    try {
      const std::vector<double> v = work();
      const std::int64_t n = static_cast<std::int64_t>(v.size());
      writeAll(fds[1], &n, sizeof n);
      writeAll(fds[1], v.data(), v.size() * sizeof(double));
    } catch (const std::exception& e) {
      const std::string msg = e.what();
      const std::int64_t n = -static_cast<std::int64_t>(msg.size()) - 1;
      writeAll(fds[1], &n, sizeof n);
      writeAll(fds[1], msg.data(), msg.size());
    }
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::int64_t n = 0;
  const bool got = readAll(fds[0], &n, sizeof n);
  std::vector<double> v;
  std::string error;
  if (got && n >= 0) {
    v.resize(static_cast<std::size_t>(n));
    if (!readAll(fds[0], v.data(), v.size() * sizeof(double))) error = "short result";
  } else if (got) {
    error.resize(static_cast<std::size_t>(-n - 1));
    readAll(fds[0], error.data(), error.size());
    if (error.empty()) error = "trial failed";
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!got) throw Error(ExitCode::Internal, "trial process died without a result");
  if (!error.empty()) throw Error(ExitCode::Internal, "trial process: " + error);
  return v;
}

}  // namespace mloco::core
