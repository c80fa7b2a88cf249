#include <cmath>
#include <limits>

#include "pivotal/control/controller.h"

namespace pivotal::control {

double output_value(const std::vector<Signal>& outputs, std::string_view name) {
  for (const Signal& s : outputs)
    if (s.name == name) return s.value;
  return std::numeric_limits<double>::quiet_NaN();
}

std::string ClosedLoopOptions::validate() const {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) return "the control period must be positive and finite";
  if (!(end_s >= 0.0) || !std::isfinite(end_s)) return "the end time must be non-negative and finite";
  return {};
}

ClosedLoopResult run_closed_loop(Plant& plant, Controller& controller, const ClosedLoopOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw std::invalid_argument("run_closed_loop: " + why);
  ClosedLoopResult r;
  const long periods = std::lround(std::ceil(o.end_s / o.period_s - 1e-9));
  plant.record(controller.outputs());
  if (o.after_record) o.after_record(plant.time_s());
  try {
    for (long k = 1; k <= periods; ++k) {
      const double t_next = std::min(o.end_s, static_cast<double>(k) * o.period_s);
      plant.actuate(controller.step(plant.sense()));
      ++r.ticks;
      plant.advance_to(t_next);
      plant.record(controller.outputs());
      if (o.after_record) o.after_record(plant.time_s());
      if (o.stop && k < periods && o.stop()) {
        r.stopped = true;
        break;
      }
    }
  } catch (const PlantFailure& e) {
    r.failed = true;
    r.failure = e.what();
    r.failure_t_s = e.time_s();
  }
  return r;
}

}  // namespace pivotal::control
