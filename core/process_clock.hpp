#pragma once
// When this process started, on the steady clock: what a stopwatch started with the command sees.
// The dynamic loader and the static initialisers run before `main` (about 30 ms of CPU for `mloco`,
// most of it binding the symbols of the libraries it links), so a budget counted from `main`
// overruns by that much as measured from outside. Budgets that a user times from outside count from
// here instead.
#include <chrono>

namespace mloco::core {

/// Time elapsed since this process started [s]: a lower bound, never an overestimate. It is the
/// largest of the process's CPU time so far (which misses time spent waiting for a core), the
/// calling thread's time on and waiting for a core (/proc/thread-self/schedstat: exact until the
/// thread first sleeps) and the kernel's start stamp (/proc/self/stat, whole clock ticks) taken one
/// tick late; 0 where none can be read. Call it from the main thread early, before it blocks.
double secondsSinceProcessStart();

/// The steady clock's reading when this process started, from secondsSinceProcessStart().
std::chrono::steady_clock::time_point processStart();

}  // namespace mloco::core
