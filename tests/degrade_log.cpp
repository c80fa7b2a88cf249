// Developer tool: a simulated trace made into a hardware-like log (tests/degrade.h, its
// defaults: the "hardware log" case), e.g. to run margins or identify on what a robot logs.
//   degrade_log IN.csv OUT.csv [--seed S] [--spikes] [--extreme-spike] [--keep-sim-columns]
#include <cstdio>
#include <exception>
#include <string>

#include "degrade.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: degrade_log IN.csv OUT.csv [--seed S] [--spikes] [--extreme-spike] [--keep-sim-columns]\n");
    return 2;
  }
  pivotal::testing::DegradeOptions o;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) o.seed = std::stoull(argv[++i]);
    else if (a == "--spikes") o.spikes.enabled = true;
    else if (a == "--extreme-spike") o.spikes.enabled = o.spikes.extreme = true;
    else if (a == "--keep-sim-columns") o.drop_simulator_columns = false;
    else {
      std::fprintf(stderr, "degrade_log: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const auto sim = pivotal::models::read_trace_file(argv[1]);
    pivotal::models::write_trace_file(argv[2], pivotal::testing::degrade_to_hardware_log(sim, o));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "degrade_log: %s\n", e.what());
    return 2;
  }
  return 0;
}
