// The simulated robot's sensors: what the controller is given of the ground truth
// (STYLE.md 8: a controller sees only what the robot measures). HRP-2's sensors as the
// paper's controllers read them: joint encoders, the base pose (the robot's state
// estimate), the ankle force/torque sensors, and the wrist force/torque sensors, whose
// force reading carries white Gaussian noise of the scenario's standard deviation
// (simulation.sensor_noise), drawn from a generator seeded by the scenario (a run is
// reproducible). The filtering is the controller's (control/force_filter.h), not the
// sensor's.
#pragma once

#include <random>

#include "observation.h"
#include "pivotal/control/sensors.h"

namespace pivotal::sim {

struct SensorModelOptions {
  double wrist_force_noise_N = 0.0;  // standard deviation per axis; 0: exact readings
  unsigned seed = 1;
};

class SensorModel {
 public:
  explicit SensorModel(const SensorModelOptions& options);
  /// The readings at the observation's time. The wrist forces are read only with the box
  /// (before it, they keep their last, zero, reading); noise is drawn right hand first,
  /// x, y, z.
  const control::Sensors& measure(const Observation& truth);
  /// The readings of the last measure() (all zero before the first).
  const control::Sensors& last() const { return sensed_; }
  const SensorModelOptions& options() const { return o_; }

 private:
  SensorModelOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  control::Sensors sensed_;
};

}  // namespace pivotal::sim
