// A simulated trace made into what a real robot logs: the simulator's own columns removed,
// sensor noise and a wrist bias added, timestamps jittered, the rate decimated to the
// logger's and a few rows lost; optionally force spikes (a wrist sensor's glitches). The
// defaults are the "hardware log" case; everything is drawn from one seed.
//
// Order: decimate (keep every k-th row), drop rows, remove columns, then noise, bias,
// spikes and timestamp jitter on the rows that remain. Each effect draws from its own
// stream derived from the seed, so switching one on or off leaves the others' draws alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "pivotal/models/trace.h"

namespace pivotal::testing {

struct SpikeOptions {
  bool enabled = false;
  // round(fraction x rows) distinct rows each get one spike: one channel among the rh_f*,
  // lh_f* present, chosen uniformly, its reading replaced by +-magnitude (sign 50/50).
  double fraction = 0.02;
  double min_N = 15.0, max_N = 1.0e6;  // magnitude log-uniform in [min_N, max_N]
  // One more spike, in a row without another, of this magnitude: a corrupted sample far
  // beyond any physical force (its square, 1e300, nears the top of the double range).
  bool extreme = false;
  double extreme_N = 1.0e150;
};

struct DegradeOptions {
  // Remove what only a simulator knows: fo_* (floor reaction), vtx_* (its point) and every
  // *_true_* column. Kept columns other than those below are passed through unchanged.
  bool drop_simulator_columns = true;
  // Logger rate: keep every k-th row, k = round(source period x rate) (200 Hz -> 100 Hz:
  // every other row, no filtering, as a logger samples). 0 keeps every row.
  double rate_hz = 100.0;
  double drop_fraction = 0.01;  // round(fraction x rows) rows after decimation, uniformly
  // Object pose (obj_*): Gaussian per axis on the position; orientation q <- exp(r) q with
  // r a rotation vector (world), Gaussian per axis, renormalised.
  double position_noise_m = 0.001;
  double orientation_noise_deg = 0.5;
  // Wrist force/torque sensors: Gaussian per component on rh_f*, lh_f* and, when logged,
  // on the palm couples rh_t*, lh_t*. The couple about the palm point is the sensor's
  // moment less its lever (~0.1 m wrist to palm) cross its force: 0.1 m x 0.5 N = 0.05 N m,
  // above the sensor's own moment noise (~0.01 N m for an HRP-2-class 6-axis sensor).
  double force_noise_N = 0.5;
  double couple_noise_Nm = 0.05;
  // Constant sensor offsets added to each hand's logged force (world), right and left.
  Eigen::Vector3d bias_right_N = Eigen::Vector3d(0.0, 0.0, 1.5);
  Eigen::Vector3d bias_left_N = Eigen::Vector3d::Zero();
  // Timestamp jitter on t, uniform in [-a, a]; a must stay below half the least spacing
  // of the kept rows, which keeps t strictly increasing by construction.
  double time_jitter_s = 0.002;
  SpikeOptions spikes;
  std::uint64_t seed = 1;
};

/// Empty when the options are usable; otherwise what is wrong ("expected ..., got ...").
std::string why_invalid(const DegradeOptions& o);

/// The degraded copy of `sim`. Throws std::invalid_argument for invalid options, a trace
/// without `t` or with t not strictly increasing, a rate that is not the source's divided
/// by a whole number (within 1 %), a jitter too wide for the kept rows' spacing, or spikes
/// asked for on a trace without hand forces.
models::Trace degrade_to_hardware_log(const models::Trace& sim, const DegradeOptions& o = {});

}  // namespace pivotal::testing
