// Writes the synthetic recordings of tests/browser/synthetic_recording.hpp for the browser test
// (tests/browser/replay_test.cjs): the swinging ape to argv[1], and with `--walk` the 10 m walk.
#include <cstdio>
#include <exception>
#include <string>

#include "tests/browser/synthetic_recording.hpp"

int main(int argc, char** argv) {
  const bool walk = argc == 3 && std::string(argv[2]) == "--walk";
  if (argc != 2 && !walk) {
    std::fprintf(stderr, "usage: mloco_replay_fixture OUT.bin [--walk]\n");
    return 2;
  }
  try {
    mloco::world::writeRecording(walk ? mloco::testing::syntheticWalker() : mloco::testing::syntheticApe(),
                                 argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mloco_replay_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
