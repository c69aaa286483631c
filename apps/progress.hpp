#pragma once
// A one-line progress indicator on stderr, shown only when stderr is a terminal.
#include <chrono>
#include <string>

namespace mloco::apps {

class Progress {
 public:
  Progress(std::string label, long total);
  /// Redraws at most ten times a second.
  void update(long done);
  void message(const std::string& text);  ///< replaces the line's text (tty only)
  void finish();

 private:
  std::string label_;
  long total_;
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace mloco::apps
