#include "apps/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace mloco::apps {

Progress::Progress(std::string label, long total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::update(long done) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  drawn_ = true;
  const int percent = total_ > 0 ? static_cast<int>(100 * done / total_) : 100;
  std::fprintf(stderr, "\r%s %3d%%", label_.c_str(), percent);
  std::fflush(stderr);
}

void Progress::message(const std::string& text) {
  if (!tty_) return;
  drawn_ = true;
  std::fprintf(stderr, "\r\033[K%s %s", label_.c_str(), text.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_ && drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

}  // namespace mloco::apps
