#pragma once
// Checks of mloco's own invariants (after Drake's DEMAND): a failed check is a bug in the calling
// code, not bad input, so it throws core::Error(ExitCode::Internal) naming the condition and where
// it failed. User input is checked with core::InputError instead.
#include <string>

#include "core/errors.hpp"

namespace mloco::core {

/// The error for a caller that broke an API's contract (a bad argument from code, not from a file):
/// core::Error(Internal) reading "internal error: FIELD: REASON".
Error internalError(const std::string& field, const std::string& reason);

[[noreturn]] void failedCheck(const char* condition, const char* file, int line, const std::string& message);

}  // namespace mloco::core

/// Throws core::Error(Internal) unless `condition` holds; `message` says what the caller got wrong.
#define MLOCO_DEMAND(condition, message)                                                     \
  do {                                                                                       \
    if (!(condition)) ::mloco::core::failedCheck(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
