// Writes the synthetic recording of tests/browser/synthetic_recording.hpp to argv[1] for the
// browser test (tests/browser/replay_test.cjs).
#include <cstdio>
#include <exception>

#include "tests/browser/synthetic_recording.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mloco_replay_fixture OUT.bin\n");
    return 2;
  }
  try {
    mloco::world::writeRecording(mloco::testing::syntheticApe(), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mloco_replay_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
