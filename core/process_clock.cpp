#include "core/process_clock.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace mloco::core {
namespace {

double clockSeconds(clockid_t id) {
  timespec ts{};
  if (clock_gettime(id, &ts) != 0) return -1.0;
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// Seconds since start from the kernel's stamp (field 22 of /proc/self/stat, clock ticks since
/// boot), counting the start as one tick later than stamped; -1 if it cannot be read.
double sinceStartStamp() {
  std::ifstream in("/proc/self/stat");
  std::string text;
  if (!std::getline(in, text)) return -1.0;
  const std::size_t close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(close + 1));
  std::string field;
  for (int i = 3; i < 22 && fields >> field; ++i) {
  }
  unsigned long long ticks = 0;
  if (!(fields >> ticks)) return -1.0;
  const long hz = sysconf(_SC_CLK_TCK);
  const double boot = clockSeconds(CLOCK_BOOTTIME);
  if (hz <= 0 || boot < 0.0) return -1.0;
  return boot - double(ticks + 1) / double(hz);
}

/// Seconds this thread has run on a core plus waited for one (/proc/thread-self/schedstat, in ns):
/// for the main thread before it first sleeps, the time since the process started, waits for a
/// busy machine's cores included; -1 if it cannot be read.
double runAndWaitSeconds() {
  std::ifstream in("/proc/thread-self/schedstat");
  unsigned long long run = 0, wait = 0;
  if (!(in >> run >> wait)) return -1.0;
  return 1e-9 * double(run + wait);
}

}  // namespace

double secondsSinceProcessStart() {
  return std::max({0.0, clockSeconds(CLOCK_PROCESS_CPUTIME_ID), runAndWaitSeconds(), sinceStartStamp()});
}

std::chrono::steady_clock::time_point processStart() {
  const auto now = std::chrono::steady_clock::now();
  return now - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(secondsSinceProcessStart()));
}

}  // namespace mloco::core
