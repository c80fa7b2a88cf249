// A controller stepped at its period, the plant it runs against, and the loop that joins
// them (STYLE.md 8: a controller sees only what the robot measures).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pivotal/control/sensors.h"

namespace pivotal::control {

/// One value a controller publishes to the trace (its references, its phase): the column's
/// name beside its value, so that no list of names can drift from a list of values; its
/// unit, frame and meaning document the column (docs/trace-columns.md). The strings are the
/// controller's literals.
struct Signal {
  std::string_view name;
  double value = 0.0;
  std::string_view unit, frame, meaning;
};

/// The value of the output of that name; NaN when there is none.
double output_value(const std::vector<Signal>& outputs, std::string_view name);

class Controller {
 public:
  virtual ~Controller() = default;
  /// One tick: the sensors at s.t_s; the commands hold until the next tick.
  virtual JointCommands step(const Sensors& s) = 0;
  /// What the controller publishes to the trace: the same names in the same order at every
  /// call, with their values after the last step (before the first: their initial values).
  virtual std::vector<Signal> outputs() const { return {}; }
};

/// The plant gave up (an integrator failure, a lost connection): when and why.
class PlantFailure : public std::runtime_error {
 public:
  PlantFailure(double t_s, const std::string& what) : std::runtime_error(what), t_s_(t_s) {}
  double time_s() const { return t_s_; }

 private:
  double t_s_;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual double time_s() const = 0;
  /// What the robot measures now (the plant's sensor model applied).
  virtual Sensors sense() = 0;
  /// Commands that hold from now until the next call.
  virtual void actuate(const JointCommands& commands) = 0;
  /// Runs the plant to time t_s; throws PlantFailure.
  virtual void advance_to(double t_s) = 0;
  /// Ground truth for the trace at the current time, with the controller's outputs beside
  /// it. Never read by a controller.
  virtual void record(const std::vector<Signal>& controller_outputs) = 0;
};

struct ClosedLoopOptions {
  double period_s = 0.005;
  double end_s = 1.0;
  std::function<void(double t_s)> after_record;  // called after each recorded sample
  std::function<bool()> stop;  // asked after each recorded sample: true ends the loop there (an interrupt)
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct ClosedLoopResult {
  bool failed = false;  // the plant gave up; what was recorded up to then stands
  std::string failure;
  double failure_t_s = 0.0;
  bool stopped = false;  // options.stop asked to end before options.end_s
  long ticks = 0;
};

/// Records at t = 0, then each period: sense, step the controller, actuate, advance the
/// plant one period, record; up to options.end_s (the last period may be shorter).
ClosedLoopResult run_closed_loop(Plant& plant, Controller& controller, const ClosedLoopOptions& options);

/// A controller that commands nothing: the plant's servos hold their references.
class HoldController : public Controller {
 public:
  JointCommands step(const Sensors&) override { return {}; }
};

}  // namespace pivotal::control
