#include "core/trial_runner.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "core/errors.hpp"

namespace mloco::core {
namespace {

TEST(TrialRunner, ReturnsWhatTheChildComputed) {
  const double base = 2.5;  // inherited by the child like a snapshot in memory
  const auto v = runInChild([&] { return std::vector<double>{base, base * 2.0, -1.0}; });
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], 2.5);
  EXPECT_DOUBLE_EQ(v[1], 5.0);
  EXPECT_DOUBLE_EQ(v[2], -1.0);
}

TEST(TrialRunner, ChildStateDoesNotLeakIntoParent) {
  int counter = 0;
  runInChild([&] {
    counter = 42;
    return std::vector<double>{};
  });
  EXPECT_EQ(counter, 0);
}

TEST(TrialRunner, ChildExceptionComesBackWithItsMessage) {
  try {
    runInChild([]() -> std::vector<double> { throw std::runtime_error("robot fell"); });
    FAIL() << "no exception";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot fell"), std::string::npos);
  }
}

TEST(TrialRunner, SeveralThreadsForkAtOnce) {
  std::vector<double> out(4, 0.0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { out[i] = runInChild([i] { return std::vector<double>{i * 1.5}; })[0]; });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(out[i], i * 1.5);
}

}  // namespace
}  // namespace mloco::core
