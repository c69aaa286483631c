#pragma once
// Runs trials in forked child processes. ODE keeps global state (its random generator, collision
// scratch), so parallel trials run in processes: a child inherits the memory of the process it was
// forked from (the snapshot to restore), simulates, sends its numbers back over a pipe and exits.
//
// fork() from a multi-threaded process is unsafe (the child may inherit a lock another thread
// held), so children are never forked by the caller's threads: a TrialServer is forked once while
// the caller is still single-threaded, and it forks one child per request. The caller's threads
// then send requests to it concurrently.
#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace mloco::core {

/// Number of threads of this process (from /proc/self/task).
int threadCount();

/// Forks, runs `work` in the child and returns what it returned. Throws Error(Internal) when the
/// child could not be started or died; an exception in `work` comes back as Error with its
/// message. Only from a single-threaded process (checked).
std::vector<double> runInChild(const std::function<std::vector<double>()>& work);

class TrialServer {
 public:
  /// Computes one result from one request, in a child process of the server.
  using Work = std::function<std::vector<double>(const std::vector<double>& request)>;

  /// Forks the server. The calling process must be single-threaded (checked): the server and
  /// every child see its memory as it is now.
  explicit TrialServer(Work work);
  /// Lets the server finish the requests under way, then reaps it.
  ~TrialServer();
  TrialServer(const TrialServer&) = delete;
  TrialServer& operator=(const TrialServer&) = delete;

  /// Runs work(request) in a new child of the server and returns its result; thread-safe. Throws
  /// Error(Internal) when the child died, with the child's message when `work` threw.
  std::vector<double> call(const std::vector<double>& request);

 private:
  struct Reply {
    bool ok = false;
    std::vector<double> values;
    std::string error;
  };
  void readReplies();

  pid_t server_ = -1;
  int requests_ = -1;  ///< write end, to the server
  int replies_ = -1;   ///< read end, from the server
  std::mutex mutex_;
  std::condition_variable ready_;
  std::uint64_t next_id_ = 0;
  std::map<std::uint64_t, Reply> done_;
  bool server_gone_ = false;
  std::thread reader_;
};

}  // namespace mloco::core
