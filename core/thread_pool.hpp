#pragma once
// A fixed set of worker threads that runs batches of independent, indexed tasks. Results belong
// in caller storage indexed by task, so a batch's outcome does not depend on the thread count.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mloco::core {

class ThreadPool {
 public:
  /// `jobs` >= 1 workers; jobs = 1 runs every task on the calling thread.
  explicit ThreadPool(int jobs);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int jobs() const { return jobs_; }

  /// Runs task(i) for i in [0, count) and waits for all. If tasks throw, every task still runs
  /// and the exception of the lowest index is rethrown.
  void run(std::size_t count, const std::function<void(std::size_t)>& task);

 private:
  void work();

  int jobs_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::vector<std::exception_ptr> errors_;
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  std::size_t finished_ = 0;
  std::size_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace mloco::core
