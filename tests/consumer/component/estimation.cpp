// The identification alone (find_package(pivotal COMPONENTS estimation)): Ceres linked and
// loaded, no simulator. The paper run's reference trace (the path is the first argument;
// tests/data/paper_reference_trace.csv, a simulation of the 3 kg box) identified through
// the installed library: the mass within 3 sigma of the simulated box's 3 kg.
#include <cmath>
#include <cstdio>

#include "pivotal/estimation/identify.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto& sc = pivotal::models::paper_scenario();
  pivotal::models::TraceReadOptions read;
  read.required = pivotal::estimation::identify_required_columns();
  const pivotal::models::Trace log = pivotal::models::read_trace_file(argv[1], read);
  const pivotal::estimation::IdentifySummary r = pivotal::estimation::identify_object(log, sc);
  const auto& m = r.robust.mass;  // the answer summary.json reports
  const bool ok = m.identifiable && m.value && std::abs(*m.value - sc.object.mass_kg) <= 3.0 * m.std;
  std::printf("estimation consumer: mass %.5f +- %.5f kg (simulated %.1f kg), %s\n", m.value.value_or(NAN), m.std,
              sc.object.mass_kg, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
