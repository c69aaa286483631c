#pragma once
// Runs a trial in a forked child process. ODE keeps global state (its random generator, collision
// scratch), so parallel trials run in processes: the child inherits the parent's memory (the
// snapshot to restore), simulates, sends its numbers back over a pipe and exits.
#include <functional>
#include <vector>

namespace mloco::core {

/// Forks, runs `work` in the child and returns what it returned. Throws Error(Internal) when
/// the child could not be started or died; an exception in `work` comes back as Error with
/// its message. Safe to call from several threads at once.
std::vector<double> runInChild(const std::function<std::vector<double>()>& work);

}  // namespace mloco::core
