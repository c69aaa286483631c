#include "core/trial_runner.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "core/check.hpp"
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

/// Message framing: int64 n >= 0 then n doubles, or -(len + 1) then an error text of len bytes.
std::string frame(const std::function<std::vector<double>()>& work) {
  std::string out;
  const auto put = [&out](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  try {
    const std::vector<double> v = work();
    const std::int64_t n = static_cast<std::int64_t>(v.size());
    put(&n, sizeof n);
    if (!v.empty()) put(v.data(), v.size() * sizeof(double));
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    const std::int64_t n = -static_cast<std::int64_t>(msg.size()) - 1;
    put(&n, sizeof n);
    put(msg.data(), msg.size());
  }
  return out;
}

/// Decodes a framed message; false when it is incomplete.
bool unframe(const std::string& bytes, std::vector<double>& values, std::string& error) {
  std::int64_t n = 0;
  if (bytes.size() < sizeof n) return false;
  std::memcpy(&n, bytes.data(), sizeof n);
  const std::size_t body =
      n >= 0 ? static_cast<std::size_t>(n) * sizeof(double) : static_cast<std::size_t>(-n - 1);
  if (bytes.size() != sizeof n + body) return false;
  if (n >= 0) {
    values.resize(static_cast<std::size_t>(n));
    if (body > 0) std::memcpy(values.data(), bytes.data() + sizeof n, body);
  } else {
    error.assign(bytes.data() + sizeof n, body);
    if (error.empty()) error = "trial failed";
  }
  return true;
}

std::string readToEnd(int fd) {
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t r = ::read(fd, buffer, sizeof buffer);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    out.append(buffer, static_cast<std::size_t>(r));
  }
  return out;
}

/// The server's loop: read requests (id, n, n doubles), fork a child for each, forward each
/// child's framed result as (id, bytes length, bytes); exit when the requests end and no child is
/// left. Single-threaded, so forking here is safe.
[[noreturn]] void serve(int requests, int replies, const TrialServer::Work& work) {
  struct Child {
    pid_t pid;
    std::uint64_t id;
    int fd;
    std::string bytes;
  };
  std::vector<Child> children;
  bool open = true;
  while (open || !children.empty()) {
    std::vector<pollfd> fds;
    if (open) fds.push_back({requests, POLLIN, 0});
    for (const auto& c : children) fds.push_back({c.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      ::_exit(1);
    }
    std::size_t k = open ? 1 : 0;  // the children follow the request pipe in `fds`
    for (std::size_t c = 0; c < children.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP))) {
        ++c;
        continue;
      }
      Child& child = children[c];
      child.bytes += readToEnd(child.fd);  // the child writes its whole result, then exits
      ::close(child.fd);
      int status = 0;
      while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
      }
      const std::uint64_t length = child.bytes.size();
      writeAll(replies, &child.id, sizeof child.id);
      writeAll(replies, &length, sizeof length);
      writeAll(replies, child.bytes.data(), child.bytes.size());
      children.erase(children.begin() + static_cast<std::ptrdiff_t>(c));
    }
    // Requests after the children: a child forked now has no entry in this poll.
    if (open && (fds[0].revents & (POLLIN | POLLHUP))) {
      std::uint64_t id = 0;
      std::int64_t n = 0;
      if (!readAll(requests, &id, sizeof id) || !readAll(requests, &n, sizeof n) || n < 0) {
        open = false;
      } else {
        std::vector<double> request(static_cast<std::size_t>(n));
        readAll(requests, request.data(), request.size() * sizeof(double));
        int pipe_fds[2];
        if (::pipe(pipe_fds) != 0) ::_exit(1);
        const pid_t pid = ::fork();
        if (pid == 0) {
          ::close(pipe_fds[0]);
          const std::string out = frame([&] { return work(request); });
          writeAll(pipe_fds[1], out.data(), out.size());
          ::_exit(0);
        }
        ::close(pipe_fds[1]);
        if (pid < 0)
          ::close(pipe_fds[0]);
        else
          children.push_back({pid, id, pipe_fds[0], {}});
      }
    }
  }
  ::_exit(0);
}

}  // namespace

int threadCount() {
  std::error_code ec;
  int n = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/task", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++n;
  return n;
}

std::vector<double> runInChild(const std::function<std::vector<double>()>& work) {
  MLOCO_DEMAND(threadCount() <= 1, "runInChild from a multi-threaded process");
  int fds[2];
  if (::pipe(fds) != 0) throw Error(ExitCode::Internal, std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(ExitCode::Internal, std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    const std::string out = frame(work);
    writeAll(fds[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  const std::string bytes = readToEnd(fds[0]);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::vector<double> values;
  std::string error;
  if (!unframe(bytes, values, error)) throw Error(ExitCode::Internal, "trial process died without a result");
  if (!error.empty()) throw Error(ExitCode::Internal, "trial process: " + error);
  return values;
}

TrialServer::TrialServer(Work work) {
  MLOCO_DEMAND(threadCount() <= 1, "a TrialServer must be started while the process is single-threaded");
  int to_server[2], from_server[2];
  if (::pipe(to_server) != 0 || ::pipe(from_server) != 0)
    throw Error(ExitCode::Internal, std::string("pipe: ") + std::strerror(errno));
  server_ = ::fork();
  if (server_ < 0) throw Error(ExitCode::Internal, std::string("fork: ") + std::strerror(errno));
  if (server_ == 0) {
    ::close(to_server[1]);
    ::close(from_server[0]);
    serve(to_server[0], from_server[1], work);
  }
  ::close(to_server[0]);
  ::close(from_server[1]);
  requests_ = to_server[1];
  replies_ = from_server[0];
  reader_ = std::thread([this] { readReplies(); });
}

TrialServer::~TrialServer() {
  ::close(requests_);  // the server finishes what is under way and exits
  if (reader_.joinable()) reader_.join();
  ::close(replies_);
  int status = 0;
  while (::waitpid(server_, &status, 0) < 0 && errno == EINTR) {
  }
}

void TrialServer::readReplies() {
  for (;;) {
    std::uint64_t id = 0, length = 0;
    if (!readAll(replies_, &id, sizeof id) || !readAll(replies_, &length, sizeof length)) break;
    std::string bytes(length, '\0');
    if (!readAll(replies_, bytes.data(), bytes.size())) break;
    Reply reply;
    if (!unframe(bytes, reply.values, reply.error)) reply.error = "trial process died without a result";
    reply.ok = reply.error.empty();
    std::lock_guard<std::mutex> lock(mutex_);
    done_[id] = std::move(reply);
    ready_.notify_all();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  server_gone_ = true;
  ready_.notify_all();
}

std::vector<double> TrialServer::call(const std::vector<double>& request) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t id = next_id_++;
  const std::int64_t n = static_cast<std::int64_t>(request.size());
  if (server_gone_ || !writeAll(requests_, &id, sizeof id) || !writeAll(requests_, &n, sizeof n) ||
      !writeAll(requests_, request.data(), request.size() * sizeof(double)))
    throw Error(ExitCode::Internal, "the trial server is gone");
  ready_.wait(lock, [&] { return done_.count(id) > 0 || server_gone_; });
  const auto it = done_.find(id);
  if (it == done_.end()) throw Error(ExitCode::Internal, "the trial server died");
  Reply reply = std::move(it->second);
  done_.erase(it);
  if (!reply.ok) throw Error(ExitCode::Internal, "trial process: " + reply.error);
  return reply.values;
}

}  // namespace mloco::core
