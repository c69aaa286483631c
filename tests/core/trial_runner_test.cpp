#include "core/trial_runner.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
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

TEST(TrialRunner, RefusesToForkFromAMultiThreadedProcess) {
  bool refused = false;
  std::thread t([&] {
    try {
      runInChild([] { return std::vector<double>{}; });
    } catch (const Error& e) {
      refused = e.code() == ExitCode::Internal;
    }
  });
  t.join();
  EXPECT_TRUE(refused);
}

TEST(TrialServer, ServesSeveralThreadsAtOnceFromTheMemoryItWasForkedWith) {
  double base = 1.5;  // the server sees this value as it was when it was forked
  TrialServer server([&base](const std::vector<double>& r) {
    return std::vector<double>{r[0] * base, -r[0]};
  });
  base = 100.0;
  std::vector<double> out(8, 0.0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i) threads.emplace_back([&, i] { out[i] = server.call({double(i)})[0]; });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(out[i], i * 1.5);
}

TEST(TrialServer, AnExceptionOrADeadChildComesBackAsAnError) {
  TrialServer server([](const std::vector<double>& r) -> std::vector<double> {
    if (r[0] > 1.5) ::_exit(3);  // dies without a result
    if (r[0] > 0.5) throw std::runtime_error("robot fell");
    return {7.0};
  });
  EXPECT_EQ(server.call({0.0}), std::vector<double>{7.0});
  try {
    server.call({1.0});
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot fell"), std::string::npos) << e.what();
  }
  EXPECT_THROW(server.call({2.0}), Error);
  EXPECT_EQ(server.call({0.0}), std::vector<double>{7.0});  // still serving
}

}  // namespace
}  // namespace mloco::core
