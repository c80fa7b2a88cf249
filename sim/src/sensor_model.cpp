#include "sensor_model.h"

namespace pivotal::sim {

SensorModel::SensorModel(const SensorModelOptions& options) : o_(options), rng_(options.seed) {}

const control::Sensors& SensorModel::measure(const Observation& truth) {
  sensed_.t_s = truth.t_s;
  // Ankle sensors: [right, left] in control's order, from the soles' [left, right].
  for (std::size_t foot : {control::kRight, control::kLeft}) {
    const SoleTruth& sole = truth.soles[foot == control::kRight ? 1 : 0];
    sensed_.f_S_W_N[foot] = sole.f_W_N;
    sensed_.tau_S_W_Nm[foot] = sole.tau_W_Nm;
  }
  sensed_.X_WB = truth.X_WB;
  if (truth.with_box) {
    for (std::size_t h = 0; h < 2; ++h)
      for (int k = 0; k < 3; ++k)
        sensed_.f_H_W_N[h][k] = truth.f_H_W_N[h][k] + (o_.wrist_force_noise_N > 0 ? o_.wrist_force_noise_N * normal_(rng_) : 0.0);
    sensed_.tau_H_W_Nm = truth.tau_H_W_Nm;
  }
  sensed_.q_rad = truth.q_rad;
  sensed_.v_radps = truth.v_radps;
  return sensed_;
}

}  // namespace pivotal::sim
