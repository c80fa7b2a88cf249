// Always-on checks for programmer errors (Drake's DRAKE_DEMAND): on in every build type,
// Release included. A broken internal invariant aborts with the file, line and condition.
// Never for user input: a user's bad value is an InputError (exit 2) raised by the code
// that reads it, or an Options::validate() message turned into one (STYLE.md 4).
#pragma once

namespace pivotal::detail {
[[noreturn]] void demand_failed(const char* condition, const char* file, int line, const char* message);
}  // namespace pivotal::detail

#define PIVOTAL_DEMAND(condition)                                                   \
  do {                                                                              \
    if (!(condition)) ::pivotal::detail::demand_failed(#condition, __FILE__, __LINE__, nullptr); \
  } while (false)

#define PIVOTAL_DEMAND_MSG(condition, message)                                      \
  do {                                                                              \
    if (!(condition)) ::pivotal::detail::demand_failed(#condition, __FILE__, __LINE__, message); \
  } while (false)
