#pragma once
// ODE's process-wide set-up: dInitODE2 once per process and per-thread data once per thread.

namespace mloco::world {

/// Safe to call any number of times from any thread; every World calls it.
void ensureOdeReady();

}  // namespace mloco::world
