#include "core/process_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>

namespace mloco::core {
namespace {

double cpuSeconds() {
  return double(std::clock()) / CLOCKS_PER_SEC;
}

TEST(ProcessClock, CountsAtLeastTheCpuTimeTheProcessHasUsed) {
  // Burn 50 ms of CPU: the time since start can be no less than what the process has computed.
  const double until = cpuSeconds() + 0.05;
  volatile double sink = 0.0;
  while (cpuSeconds() < until) sink = sink + 1.0;
  EXPECT_GE(secondsSinceProcessStart(), 0.05);
}

TEST(ProcessClock, TheStartLiesBeforeNowAndNoEarlierThanTheKernelsStamp) {
  const auto before = std::chrono::steady_clock::now();
  const auto start = processStart();
  EXPECT_LE(start, before + std::chrono::milliseconds(1));
  // This test binary has run for well under ten minutes when it gets here.
  EXPECT_LT(std::chrono::duration<double>(before - start).count(), 600.0);
  const double a = secondsSinceProcessStart();
  const double b = secondsSinceProcessStart();
  EXPECT_GE(b, a);
}

}  // namespace
}  // namespace mloco::core
