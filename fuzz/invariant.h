// What every harness asserts beyond "no crash, no leak, no hang": an input is either
// refused with an InputError (the one kind of failure a user's bytes may cause, SPEC.md
// exit 2) or accepted into a description whose invariants hold. Anything else (another
// exception, a broken invariant) aborts, and libFuzzer keeps the input as a crash.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "pivotal/models/error.h"

#define PIVOTAL_FUZZ_REQUIRE(cond)                                                          \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "fuzz invariant broken: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)

template <class F>
void only_input_errors(F&& f) {
  try {
    f();
  } catch (const pivotal::InputError&) {
    // refused, as bad input should be
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: an exception other than InputError: %s\n", e.what());
    std::abort();
  }
}
