#include "core/thread_pool.hpp"

#include "core/check.hpp"

#include "core/errors.hpp"

namespace mloco::core {

ThreadPool::ThreadPool(int jobs) : jobs_(jobs) {
  if (jobs_ < 1) throw internalError("jobs", "must be at least 1, got " + std::to_string(jobs));
  if (jobs_ > 1)
    for (int i = 0; i < jobs_; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::run(std::size_t count, const std::function<void(std::size_t)>& task) {
  std::vector<std::exception_ptr> errors(count);
  if (workers_.empty()) {
    for (std::size_t i = 0; i < count; ++i) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  } else {
    std::unique_lock<std::mutex> lock(mutex_);
    task_ = &task;
    errors_.swap(errors);
    count_ = count;
    next_ = 0;
    finished_ = 0;
    ++generation_;
    wake_.notify_all();
    done_.wait(lock, [this] { return finished_ == count_; });
    task_ = nullptr;
    errors_.swap(errors);
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void ThreadPool::work() {
  std::size_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (generation_ != seen && next_ < count_); });
    if (stop_) return;
    while (next_ < count_) {
      const std::size_t i = next_++;
      lock.unlock();
      std::exception_ptr error;
      try {
        (*task_)(i);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      if (error) errors_[i] = error;
      if (++finished_ == count_) done_.notify_all();
    }
    seen = generation_;
  }
}

}  // namespace mloco::core
