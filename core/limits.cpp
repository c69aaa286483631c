#include "core/limits.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"

namespace mloco::core {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

Limits& limits() {
  static Limits instance;
  return instance;
}

void requireWithinBudget(std::uint64_t value, std::uint64_t budget, const std::string& what,
                         const std::string& option, const std::string& source, const std::string& field) {
  if (value <= budget) return;
  throw InputError(source, field,
                   std::to_string(value) + " " + what + " exceed the budget of " + std::to_string(budget) +
                       " " + what + " (raise it with `mloco " + option + " N ...`)");
}

void requireStepBudget(double duration, double timestep, const std::string& source) {
  if (!std::isfinite(duration) || duration < 0.0)
    throw Error(ExitCode::Usage, "the duration must be a finite number of seconds >= 0");
  if (!std::isfinite(timestep) || !(timestep > 0.0))
    throw InputError(source, "timestep", "must be a positive finite number of seconds");
  const double steps = std::ceil(duration / timestep);
  if (!(steps <= static_cast<double>(limits().steps)))
    throw InputError(source, "timestep",
                     "an episode of " + number(duration) + " s at a timestep of " + number(timestep) +
                         " s needs " + number(steps) + " steps, more than the budget of " +
                         std::to_string(limits().steps) + " (raise it with `mloco --limit-steps N ...`)");
}

}  // namespace mloco::core
