// Developer tool: writes a synthetic log with known truth (tests/synthetic.h) for the
// paper scenario, e.g. to look at the margins or identification report of a known case.
//   synthetic_log OUT.csv [--grip N] [--noise N] [--spikes FRACTION] [--mass KG] [--floor] [--zmp] [--seed S]
#include <cstdio>
#include <cstring>
#include <string>

#include "pivotal/models/planner.h"
#include "synthetic.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: synthetic_log OUT.csv [--grip N] [--noise N] [--spikes F] [--mass KG] [--floor] [--zmp] [--seed S]\n");
    return 2;
  }
  pivotal::testing::SyntheticOptions o;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&] { return i + 1 < argc ? std::stod(argv[++i]) : 0.0; };
    if (a == "--grip") o.grip_N = next();
    else if (a == "--noise") o.force_noise_N = next();
    else if (a == "--spikes") o.spike_fraction = next();
    else if (a == "--mass") o.true_mass_kg = next();
    else if (a == "--seed") o.seed = static_cast<std::uint64_t>(next());
    else if (a == "--floor") o.floor_force = true;
    else if (a == "--zmp") o.zmp = true;
    else {
      std::fprintf(stderr, "synthetic_log: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const auto& sc = pivotal::models::paper_scenario();
  pivotal::models::write_trace_file(argv[1], pivotal::testing::synthetic_trace(sc, pivotal::models::plan_pivot(sc), o));
  return 0;
}
