#include "pivotal/control/pivot_laws.h"

#include <algorithm>
#include <cmath>

#include "pivotal/control/sensors.h"
#include "pivotal/mechanics/pivot_statics.h"
#include "pivotal/models/phase.h"

namespace pivotal::control {

static_assert(kPhaseCount == models::kPhaseNames.size(), "one name per phase (models/phase.h)");

const char* to_string(Phase p) {
  const auto k = static_cast<std::size_t>(p);
  return k < models::kPhaseNames.size() ? models::kPhaseNames[k].data() : "?";  // the names are literals: NUL-terminated
}

Phase next_phase(double t_next, int pause, double approach_s, double run_end_s, double sequence_start_s, bool both_closed) {
  if (t_next <= approach_s) return Phase::Approach;
  if (pause >= 0) return Phase::Step;
  if (t_next > run_end_s) return Phase::Hold;
  if (t_next > sequence_start_s) return Phase::Sequence;
  // A hand still closing when the sequence starts keeps closing (as before the phases
  // were named): the sequence's start is a time, not an event.
  return both_closed ? Phase::Settle : Phase::Close;
}

namespace {

ImpedanceGripOptions law_options(const GripHandOptions& o) {
  ImpedanceGripOptions g = o.impedance_law;
  g.force_N = o.grip_force_N;
  g.period_s = o.period_s;
  return g;
}

}  // namespace

GripHand::GripHand(const GripHandOptions& o) : o_(o), law_(law_options(o)), depth_m_(-o.pre_grasp_m) {}

double GripHand::step(double t_next, double f_start_N, double f_now_N, double f_vertical_N) {
  if (t_next > o_.approach_s && !closed_ && o_.close_admittance_m_per_Ns > 0.0)
    dz_m_ = std::clamp(dz_m_ - o_.close_admittance_m_per_Ns * f_vertical_N * o_.period_s, -o_.max_dz_m, o_.max_dz_m);
  if (t_next <= o_.approach_s) {
    depth_m_ = -o_.pre_grasp_m + (o_.pre_grasp_m - o_.approach_end_m) * models::step_profile(t_next / o_.approach_s);
  } else if (!closed_) {
    if (f_start_N >= o_.grip_force_N || depth_m_ >= o_.max_squeeze_m) {
      closed_ = true;
      short_ = f_start_N < o_.grip_force_N && f_start_N >= o_.settle_min_force_N;
      closed_depth_m_ = depth_m_;
    } else {
      depth_m_ += o_.close_speed_mps * o_.period_s;
    }
  } else if (o_.impedance) {
    // Eq. (1) on the filtered normal force: the hand's offset from where it closed.
    depth_m_ = closed_depth_m_ + law_.step(f_now_N);
  } else if (short_ && t_next <= o_.settle_until_s) {
    depth_m_ = std::clamp(depth_m_ + o_.settle_admittance_m_per_Ns * (o_.grip_force_N - f_start_N) * o_.period_s, closed_depth_m_,
                          std::max(closed_depth_m_, o_.max_settle_depth_m));
  }
  return depth_m_;
}

double LiftGuard::step(double carried_N) {
  const double excess = carried_N - (1.0 - o_.min_floor_share) * o_.object_weight_N;
  if (excess > 0.0) dz_m_ -= o_.gain_m_per_Ns * excess * o_.period_s;
  else dz_m_ -= dz_m_ * o_.period_s / o_.return_s;
  dz_m_ = std::clamp(dz_m_, -o_.max_m, 0.0);
  return dz_m_;
}

Eigen::Vector3d static_hand_force_N(const Eigen::Vector3d& r_R, const Eigen::Vector3d& r_L, const Eigen::Vector3d& r_g, double weight_N,
                                    const Eigen::Vector3d* couple_axis) {
  Eigen::Vector3d m = mechanics::weight_moment_Nm(r_g, weight_N);
  if (couple_axis != nullptr) m = mechanics::both_hands_net_moment_Nm(m, *couple_axis);
  return mechanics::net_hand_force_N(m, 0.5 * (r_R + r_L));
}

std::array<double, 2> static_hand_lift_N(const Eigen::Vector3d& r_R, const Eigen::Vector3d& r_L, const Eigen::Vector3d& r_g,
                                         double weight_N) {
  const double F_z = static_hand_force_N(r_R, r_L, r_g, weight_N).z();
  return {0.5 * F_z, 0.5 * F_z};
}

void HandShare::step(bool active, bool on_vertex, const std::array<double, 2>& wanted_z_N, const Eigen::Vector3d& t_W,
                     const std::array<Eigen::Vector3d, 2>& f_W_N) {
  if (!active) return;
  Eigen::Vector3d t(t_W.x(), t_W.y(), 0.0);
  const double t_norm = t.norm();
  for (std::size_t h = 0; h < 2; ++h) {
    Eigen::Vector3d& d = offset_m_[h];
    if (on_vertex) {
      d.z() = std::clamp(d.z() - o_.vertical_gain_m_per_Ns * (f_W_N[h].z() - wanted_z_N[h]) * o_.period_s, -o_.max_vertical_m,
                         o_.max_vertical_m);
    } else if (t_norm > 0.0) {
      const Eigen::Vector3d u = t / t_norm;
      Eigen::Vector3d xy(d.x(), d.y(), 0.0);
      xy -= o_.tangential_gain_m_per_Ns * f_W_N[h].dot(u) * o_.period_s * u;
      if (xy.norm() > o_.max_m) xy *= o_.max_m / xy.norm();
      d.x() = xy.x(), d.y() = xy.y();
    }
  }
}

void StepAdmittance::step(bool stepping, const std::array<double, 2>& fz_N) {
  for (std::size_t h = 0; h < 2; ++h) {
    if (stepping) dz_m_[h] -= o_.gain_m_per_Ns * (fz_N[h] - fz0_N_[h]) * o_.period_s;
    else dz_m_[h] -= dz_m_[h] * o_.period_s / o_.return_s;
    dz_m_[h] = std::clamp(dz_m_[h], -o_.max_m, o_.max_m);
  }
}

Eigen::Vector2d IkComIntegral::target(const Eigen::Vector2d& wanted, const Eigen::Vector2d& ik_com, double integral_s) {
  bias_ += (period_s_ / integral_s) * (wanted - ik_com);
  bias_ = bias_.cwiseMax(-max_m_).cwiseMin(max_m_);
  return wanted + bias_;
}

StepSequencer::StepSequencer(const StepSequencerOptions& o, const models::PlanTimeline& timeline, std::vector<Eigen::Vector2d> delta_W)
    : o_(o), timeline_(timeline), delta_W_(std::move(delta_W)) {}

double StepSequencer::pause_s(const StepSequencerOptions& o) {
  const double Ts = o.shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o.swing_s;
  return 2 * Ts + Tm + 2 * Tw;
}

std::vector<models::FootStep> StepSequencer::foot_steps(const Eigen::Vector3d& p_WRS, const Eigen::Vector3d& p_WLS) const {
  const double Ts = o_.shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o_.swing_s;
  std::vector<models::FootStep> out;
  std::array<Eigen::Vector3d, 2> sole{p_WRS, p_WLS};
  for (std::size_t k = 0; k < timeline_.pauses.size() && k < delta_W_.size(); ++k) {
    const double a = timeline_.pause_start_s(k);
    const Eigen::Vector3d d(delta_W_[k].x(), delta_W_[k].y(), 0.0);
    for (const auto& [foot, t0] : {std::pair{kLeft, a + Ts}, std::pair{kRight, a + Ts + Tm + Tw}}) {
      out.push_back({foot == kLeft ? "left" : "right", t0, t0 + Tw, sole[foot], sole[foot] + d});
      sole[foot] += d;
    }
  }
  return out;
}

void StepSequencer::begin(int pause, const std::array<Eigen::Isometry3d, 2>& soles, const Eigen::Vector2d& com_W,
                          const Eigen::Vector2d& centre_W) {
  pause_ = pause;
  soles_ = soles;
  com_W_ = com_W;
  centre_W_ = centre_W;
  rmc_p_ = com_W;
}

Eigen::Vector2d StepSequencer::step(double t_next, Eigen::Isometry3d& X_WRS, Eigen::Isometry3d& X_WLS) {
  const std::size_t k = static_cast<std::size_t>(pause_);
  // The middle shift, from foot to foot, is twice as far: sqrt 2 longer for the same peak
  // acceleration (the ZMP's lead on the CoM, z a / g).
  const double Ts = o_.shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o_.swing_s;
  const double u = t_next - timeline_.pause_start_s(k);
  const Eigen::Vector3d d(delta_W_[k].x(), delta_W_[k].y(), 0.0);
  const Eigen::Vector3d R0 = soles_[kRight].translation(), L0 = soles_[kLeft].translation();
  const Eigen::Vector3d R1 = R0 + d, L1 = L0 + d;
  // The CoM's waypoints keep its offset from the support it stood over.
  const Eigen::Vector2d off = com_W_ - centre_W_;
  const Eigen::Vector2d wR = R0.head<2>() + off, wL = L1.head<2>() + off, w3 = 0.5 * (R1 + L1).head<2>() + off;
  const auto shift = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double t0, double T) {
    return a + models::step_profile(std::clamp((u - t0) / T, 0.0, 1.0)) * (b - a);
  };
  // A swing: lift, travel (quintic, within the middle 60 %), set down; the height
  // 16 s^2 (1 - s)^2 h has zero rate at lift-off and touch-down.
  const auto swing = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0) {
    const double sw = std::clamp((u - t0) / Tw, 0.0, 1.0);
    const double along = models::step_profile(std::clamp((sw - 0.2) / 0.6, 0.0, 1.0));
    Eigen::Vector3d p = a + along * (b - a);
    p.z() += 16.0 * sw * sw * (1 - sw) * (1 - sw) * o_.height_m;
    return p;
  };
  Eigen::Vector2d target;
  Eigen::Vector3d pr = R0, pl = L0;
  if (u < Ts) {
    target = shift(com_W_, wR, 0.0, Ts);
  } else if (u < Ts + Tw) {
    target = wR;
    pl = swing(L0, L1, Ts);
  } else if (u < Ts + Tm + Tw) {
    target = shift(wR, wL, Ts + Tw, Tm);
    pl = L1;
  } else if (u < Ts + Tm + 2 * Tw) {
    target = wL;
    pl = L1;
    pr = swing(R0, R1, Ts + Tm + Tw);
  } else {
    target = shift(wL, w3, Ts + Tm + 2 * Tw, Ts);
    pl = L1;
    pr = R1;
  }
  X_WRS.translation() = pr;
  X_WLS.translation() = pl;
  // Resolved momentum: P = k M (p~ - p), the reference CoM's rate k (p~ - p).
  rmc_p_ += o_.period_s * o_.rmc_gain_per_s * (target - rmc_p_);
  return rmc_p_;
}

}  // namespace pivotal::control
