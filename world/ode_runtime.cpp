#include "world/ode_runtime.hpp"

#include <ode/ode.h>

#include <mutex>

namespace mloco::world {

void ensureOdeReady() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

}  // namespace mloco::world
