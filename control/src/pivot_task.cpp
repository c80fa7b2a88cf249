#include "pivotal/control/pivot_task.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "pivotal/models/check_macros.h"
#include "pivotal/models/phase.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::control {

namespace {

// A unit vector the way the simulation has always normalised its palm directions
// (each component divided by the norm, the squares summed in x, y, z order): the trace
// is compared bit for bit across this refactor.
Eigen::Vector3d unit(const Eigen::Vector3d& v) {
  const double n = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  return Eigen::Vector3d(v.x() / n, v.y() / n, v.z() / n);
}
double dot(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.x() * b.x() + a.y() * b.y() + a.z() * b.z(); }

ImpedanceGripOptions grip_options(const PivotTaskOptions& o) {
  ImpedanceGripOptions g = o.impedance;
  g.force_N = o.grip_force_N;
  g.period_s = o.period_s;
  // Invalid options are refused by PivotTaskOptions::validate in the constructor's body.
  return g.validate().empty() ? g : ImpedanceGripOptions{};
}

BalanceOptions balance_options(const PivotTaskOptions& o, const WholeBodyKinematics& kin) {
  BalanceOptions b = o.balance_law;
  b.robot_mass_kg = kin.mass_kg();
  b.period_s = o.period_s;
  return b.validate().empty() ? b : BalanceOptions{};  // the rest is refused in the body
}

}  // namespace

static_assert(kPhaseCount == models::kPhaseNames.size(), "one name per phase (models/phase.h)");

const char* to_string(Phase p) {
  const auto k = static_cast<std::size_t>(p);
  return k < models::kPhaseNames.size() ? models::kPhaseNames[k].data() : "?";  // the names are literals: NUL-terminated
}

std::string PivotTaskOptions::validate() const {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(period_s)) return "the control period must be positive";
  if (force_filter_samples < 1) return "the force filter needs at least one sample";
  if (!positive(grip_force_N)) return "the grip force must be positive";
  if (!(settle_s >= 0.0) || !std::isfinite(settle_s)) return "the settle time must be non-negative";
  if (!positive(approach_s) || !positive(close_s) || !(hold_after_s >= 0.0)) return "the phase durations must be positive";
  if (!positive(close_speed_mps) || !positive(max_squeeze_m)) return "the closing speed and depth must be positive";
  if (!(pre_grasp_m > approach_end_m) || !(approach_end_m >= 0.0)) return "the hands must approach from outside their faces";
  if (ik_iterations_per_tick < 1) return "the IK needs at least one iteration per tick";
  if (!positive(balance_ik_com_integral_s) || !positive(ik_com_max_correction_m)) return "the IK CoM correction needs positive gains";
  if (!(object_weight_N >= 0.0) || !std::isfinite(object_weight_N)) return "the object's weight must be non-negative";
  if (!(min_floor_share >= 0.0 && min_floor_share <= 1.0) || !positive(lift_guard_gain_m_per_Ns) || !positive(lift_guard_return_s) ||
      !positive(lift_guard_max_m) || !positive(step_admittance_m_per_Ns))
    return "the lift guard needs a floor share from 0 to 1 and positive gains";
  if (stepping) {
    if (!positive(step_length_m) || step_length_m > models::kMaxStepLength_m) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", models::kMaxStepLength_m);
      return std::string("the step length must be positive and at most ") + limit + " m";
    }
    if (!positive(step_shift_s) || !positive(step_swing_s)) return "the step's shift and swing durations must be positive";
    if (!(step_height_m >= 0.0) || step_height_m > 0.2) return "the step height must be from 0 to 0.2 m";
    if (!positive(rmc_gain_per_s) || !positive(ik_com_integral_s))
      return "the stepping CoM law needs positive gains";
  }
  if (!positive(impedance.mass_kg) || !(impedance.damping_Ns_per_m >= 0.0) || !std::isfinite(impedance.damping_Ns_per_m))
    return "the grip impedance needs a positive mass and a non-negative damping";
  {
    BalanceOptions b = balance_law;
    b.period_s = period_s;
    b.robot_mass_kg = 1.0;  // the kinematics' (checked there)
    if (const std::string why = b.validate(); !why.empty()) return "balance: " + why;
  }
  return {};
}

PivotTask::PivotTask(const models::Plan& plan, const Eigen::Isometry3d& X_WLS, const Eigen::Isometry3d& X_WRS,
                     WholeBodyKinematics& kinematics, const PivotTaskOptions& options)
    : plan_(plan), X_WLS_(X_WLS), X_WRS_(X_WRS), kin_(kinematics), o_(options),
      filter_{ForceFilter(std::max(options.force_filter_samples, 1)), ForceFilter(std::max(options.force_filter_samples, 1))},
      grip_{ImpedanceGrip(grip_options(options)), ImpedanceGrip(grip_options(options))},
      balance_(balance_options(options, kinematics)) {
  if (const std::string why = o_.validate(); !why.empty()) throw std::invalid_argument("PivotTask: " + why);
  PIVOTAL_DEMAND_MSG(plan_.t_s.size() >= 2, "a plan has at least two samples");
  t_plan0_ = o_.approach_s + o_.close_s + o_.settle_s;
  timeline_.sequence_start_s = t_plan0_;
  if (o_.stepping) {
    // Each step: the CoM onto the right foot, the left foot forward, the CoM onto it, the
    // right foot forward, the CoM to the middle (the paper's Fig. 11).
    const double Ts = o_.step_shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o_.step_swing_s;
    for (const models::RobotStepEvent& e : plan_.robot_steps) {
      const double moved = e.object_moved_m.norm();
      if (!(moved > 0.0)) continue;
      timeline_.pauses.push_back({e.t_s, 2 * Ts + Tm + 2 * Tw});
      step_delta_W_.push_back(o_.step_length_m * e.object_moved_m / moved);
    }
    std::array<Eigen::Vector3d, 2> sole{X_WRS_.translation(), X_WLS_.translation()};
    for (std::size_t k = 0; k < timeline_.pauses.size(); ++k) {
      const double a = timeline_.pause_start_s(k);
      const Eigen::Vector3d d(step_delta_W_[k].x(), step_delta_W_[k].y(), 0.0);
      for (const auto& [foot, t0] : {std::pair{kLeft, a + Ts}, std::pair{kRight, a + Ts + Tm + Tw}}) {
        foot_steps_.push_back({foot == kLeft ? "left" : "right", t0, t0 + Tw, sole[foot], sole[foot] + d});
        sole[foot] += d;
      }
    }
  }
  depth_m_ = {-o_.pre_grasp_m, -o_.pre_grasp_m};
  centre_ = 0.5 * (X_WLS_.translation() + X_WRS_.translation()).head<2>();
  com_ref_ = centre_;
  p_s_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  phase_start_s_.fill(std::numeric_limits<double>::quiet_NaN());
}

double PivotTask::end_s() const { return timeline_.run_time(plan_.duration_s, true) + o_.hold_after_s; }

void PivotTask::planned(double tau, std::size_t hand, Eigen::Vector3d& p_W, Eigen::Vector3d& n_W) const {
  // The plan sampled at tau (linear between its samples); the palm pushes into its face.
  const auto& ts = plan_.t_s;
  const double tc = std::clamp(tau, 0.0, ts.back());
  std::size_t k = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), tc) - ts.begin());
  k = std::clamp<std::size_t>(k, 1, ts.size() - 1);
  const double a = (tc - ts[k - 1]) / (ts[k] - ts[k - 1]);
  const auto& P = hand == kRight ? plan_.p_WRH : plan_.p_WLH;
  p_W = (1 - a) * P[k - 1] + a * P[k];
  const Eigen::Vector3d y = ((1 - a) * plan_.R_WO[k - 1].col(1) + a * plan_.R_WO[k].col(1)).normalized();
  n_W = unit(hand == kRight ? y : Eigen::Vector3d(-y));
}

IkTargets PivotTask::targets_at(double t) const {
  IkTargets tg;
  tg.X_WLS = X_WLS_;
  tg.X_WRS = X_WRS_;
  const double tau = std::max(0.0, timeline_.plan_time(t));
  for (std::size_t h = 0; h < 2; ++h) {
    Eigen::Vector3d p, n;
    planned(tau, h, p, n);
    (h == kRight ? tg.p_WRH : tg.p_WLH) = p + depth_m_[h] * n + Eigen::Vector3d(0.0, 0.0, hands_dz_m_ + step_dz_m_[h]);
    (h == kRight ? tg.n_RH_W : tg.n_LH_W) = n;
  }
  // The CoM where the balance puts it (balance.h), or over the soles' midpoint without it.
  tg.p_WCom_xy = com_ref_;
  return tg;
}

Eigen::Vector2d PivotTask::ik_com_target(const Eigen::Vector2d& wanted, double integral_s) {
  // The IK's CoM error, integrated: the target leads what is wanted by what the IK leaves.
  ik_com_bias_ += (o_.period_s / integral_s) * (wanted - kin_.com_W().head<2>());
  const double cap = o_.ik_com_max_correction_m;
  ik_com_bias_ = ik_com_bias_.cwiseMax(-cap).cwiseMin(cap);
  return wanted + ik_com_bias_;
}

void PivotTask::step_feet_and_com(double t_next) {
  const std::size_t k = static_cast<std::size_t>(pause_);
  // The middle shift, from foot to foot, is twice as far: sqrt 2 longer for the same peak
  // acceleration (the ZMP's lead on the CoM, z a / g).
  const double Ts = o_.step_shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o_.step_swing_s;
  const double u = t_next - timeline_.pause_start_s(k);
  const Eigen::Vector3d d(step_delta_W_[k].x(), step_delta_W_[k].y(), 0.0);
  const Eigen::Vector3d R0 = sole_at_pause_[kRight].translation(), L0 = sole_at_pause_[kLeft].translation();
  const Eigen::Vector3d R1 = R0 + d, L1 = L0 + d;
  // The CoM's waypoints keep its offset from the support it stood over.
  const Eigen::Vector2d off = com_at_pause_ - centre_at_pause_;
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
    p.z() += 16.0 * sw * sw * (1 - sw) * (1 - sw) * o_.step_height_m;
    return p;
  };
  Eigen::Vector2d target;
  Eigen::Vector3d pr = R0, pl = L0;
  if (u < Ts) {
    target = shift(com_at_pause_, wR, 0.0, Ts);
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
  X_WRS_.translation() = pr;
  X_WLS_.translation() = pl;
  // Resolved momentum: P = k M (p~ - p), the reference CoM's rate k (p~ - p).
  rmc_p_ += o_.period_s * o_.rmc_gain_per_s * (target - rmc_p_);
  com_ref_ = ik_com_target(rmc_p_, o_.ik_com_integral_s);
}

void PivotTask::prepare() {
  for (int k = 0; k < 10; ++k) kin_.solve(targets_at(0.0), 10);
}

JointCommands PivotTask::step(const Sensors& s) {
  // The wrist sensors through the paper's filter (the mean of the last N readings).
  for (std::size_t h = 0; h < 2; ++h) {
    filter_[h].push(s.f_H_W_N[h]);
    filtered_[h] = filter_[h].mean();
  }
  // The commands computed now take effect over the next period: the phase is that of
  // its end.
  const double t_next = s.t_s + o_.period_s;
  t_next_s_ = t_next;
  for (std::size_t h = 0; h < 2; ++h) {
    if (t_next <= o_.approach_s) {
      depth_m_[h] = -o_.pre_grasp_m + (o_.pre_grasp_m - o_.approach_end_m) * models::step_profile(t_next / o_.approach_s);
    } else if (!closed_[h]) {
      Eigen::Vector3d p, n;
      planned(0.0, h, p, n);
      // The normal force the hand exerts on its face, along the direction it pushes.
      const double f = dot(filtered_[h], n);
      if (f >= o_.grip_force_N || depth_m_[h] >= o_.max_squeeze_m) {
        closed_[h] = true;
        closed_depth_m_[h] = depth_m_[h];
      } else {
        depth_m_[h] += o_.close_speed_mps * o_.period_s;
      }
    } else if (o_.impedance_hand[h]) {
      // Eq. (1) on the filtered normal force: the hand's offset from where it closed.
      Eigen::Vector3d p, n;
      planned(std::max(0.0, timeline_.plan_time(s.t_s)), h, p, n);
      depth_m_[h] = closed_depth_m_[h] + grip_[h].step(dot(filtered_[h], n));
    }
  }
  Phase next;
  const int pause = timeline_.pause_at(t_next);
  if (t_next <= o_.approach_s) next = Phase::Approach;
  else if (pause >= 0) next = Phase::Step;
  else if (t_next > timeline_.run_time(plan_.duration_s, true)) next = Phase::Hold;
  else if (t_next > t_plan0_) next = Phase::Sequence;
  // A hand still closing when the sequence starts keeps closing (as before the phases
  // were named): the sequence's start is a time, not an event.
  else if (!(closed_[kRight] && closed_[kLeft])) next = Phase::Close;
  else next = Phase::Settle;
  if (std::isnan(phase_start_s_[static_cast<std::size_t>(next)])) phase_start_s_[static_cast<std::size_t>(next)] = s.t_s;
  phase_ = next;

  // Balance on the forces just filtered and the hands and CoM as last commanded.
  const std::array<HandReading, 2> hands{HandReading{p_W_hand_ref_[kRight], filtered_[kRight]},
                                         HandReading{p_W_hand_ref_[kLeft], filtered_[kLeft]}};
  if (pause >= 0 && pause != pause_) {  // a step begins
    pause_ = pause;
    sole_at_pause_ = {X_WRS_, X_WLS_};
    com_at_pause_ = kin_.com_W().head<2>();
    centre_at_pause_ = centre_;
    rmc_p_ = com_at_pause_;
    ik_com_bias_ = com_ref_ - com_at_pause_;  // the IK's CoM error as it stood
    fz_at_pause_N_ = {filtered_[kRight].z(), filtered_[kLeft].z()};
  }
  const bool step_ended = pause < 0 && pause_ >= 0;
  if (step_ended) {  // the support is the new soles
    pause_ = -1;
    centre_ = 0.5 * (X_WLS_.translation() + X_WRS_.translation()).head<2>();
  }
  if (pause_ >= 0) {
    step_feet_and_com(t_next);
    p_s_ = balance_.balancing_point_of(kin_.com_W(), hands);
  } else {
    Eigen::Vector2d nominal;
    if (o_.balance) {
      nominal = balance_.step(kin_.com_W(), hands, centre_);
      p_s_ = balance_.balancing_point();
      // The IK leaves its CoM 25-50 mm from its target (the hands and the posture pull it):
      // the balance asks for a CoM, so the target carries the integral of what the IK leaves.
      nominal = ik_com_target(nominal, o_.balance_ik_com_integral_s);
    } else {
      nominal = centre_;
      p_s_ = balance_.balancing_point_of(kin_.com_W(), hands);  // measured all the same, for the trace
    }
    // After a step, the CoM target returns to the nominal one gradually (a jump of a
    // centimetre in one tick jolts the servos off the floor): the offset decays.
    if (step_ended) {
      after_step_offset_ = com_ref_ - nominal;
      t_step_end_s_ = t_next;
    }
    constexpr double kAfterStepReturn_s = 0.5;
    const Eigen::Vector2d left_over =
        std::isnan(t_step_end_s_) ? Eigen::Vector2d::Zero() : Eigen::Vector2d(after_step_offset_ * std::exp(-(t_next - t_step_end_s_) / kAfterStepReturn_s));
    com_ref_ = nominal + left_over;
  }
  // The lift guard, once both hands hold the object.
  if (o_.object_weight_N > 0.0 && closed_[kRight] && closed_[kLeft] && t_next > t_plan0_) {
    const double carried = filtered_[kRight].z() + filtered_[kLeft].z();  // the hands' upward force on the object
    const double excess = carried - (1.0 - o_.min_floor_share) * o_.object_weight_N;
    if (excess > 0.0) hands_dz_m_ -= o_.lift_guard_gain_m_per_Ns * excess * o_.period_s;
    else hands_dz_m_ -= hands_dz_m_ * o_.period_s / o_.lift_guard_return_s;
    hands_dz_m_ = std::clamp(hands_dz_m_, -o_.lift_guard_max_m, 0.0);
  }
  for (std::size_t h = 0; h < 2; ++h) {
    if (pause_ >= 0) step_dz_m_[h] -= o_.step_admittance_m_per_Ns * (filtered_[h].z() - fz_at_pause_N_[h]) * o_.period_s;
    else step_dz_m_[h] -= step_dz_m_[h] * o_.period_s / o_.lift_guard_return_s;
    step_dz_m_[h] = std::clamp(step_dz_m_[h], -o_.lift_guard_max_m, o_.lift_guard_max_m);
  }
  const IkTargets tg = targets_at(t_next);
  kin_.solve(tg, o_.ik_iterations_per_tick);
  p_W_hand_ref_ = {tg.p_WRH, tg.p_WLH};
  JointCommands c;
  c.q_rad = kin_.joint_angles();
  c.base_z_ref_m = kin_.base().translation().z();
  return c;
}

std::vector<Signal> PivotTask::outputs() const {
  const auto& r = p_W_hand_ref_[kRight];
  const auto& l = p_W_hand_ref_[kLeft];
  // A trace holds no NaN: before the first step (or with the feet pulling) the controller's
  // balancing point is written as the CoM reference.
  const Eigen::Vector2d ps = p_s_.allFinite() ? p_s_ : com_ref_;
  constexpr std::string_view kPalmRef = "the palm point the IK is sent to";
  constexpr std::string_view kDepth = "how far the hand's target is pushed past its face along the face normal";
  static const std::string kPhaseMeaning = [] {
    std::string m = "the task's phase code (models/phase.h):";
    for (std::size_t k = 0; k < models::kPhaseNames.size(); ++k)
      m += (k ? ", " : " ") + std::to_string(k) + " " + std::string(models::kPhaseNames[k]);
    return m;
  }();
  return {{"rh_ref_x", r.x(), "m", "world", kPalmRef},
          {"rh_ref_y", r.y(), "m", "world", kPalmRef},
          {"rh_ref_z", r.z(), "m", "world", kPalmRef},
          {"lh_ref_x", l.x(), "m", "world", kPalmRef},
          {"lh_ref_y", l.y(), "m", "world", kPalmRef},
          {"lh_ref_z", l.z(), "m", "world", kPalmRef},
          {"rh_depth", depth_m_[kRight], "m", "face normal", kDepth},
          {"lh_depth", depth_m_[kLeft], "m", "face normal", kDepth},
          {"com_ref_x", com_ref_.x(), "m", "world", "the CoM reference the balance law gives the IK"},
          {"com_ref_y", com_ref_.y(), "m", "world", "the CoM reference the balance law gives the IK"},
          {"ps_ctrl_x", ps.x(), "m", "world", "the balancing point from the filtered wrist forces (the balance law's measurement)"},
          {"ps_ctrl_y", ps.y(), "m", "world", "the balancing point from the filtered wrist forces (the balance law's measurement)"},
          {"plan_t", std::max(0.0, timeline_.plan_time(t_next_s_)), "s", "-", "the plan's clock (stopped while the robot steps)"},
          {"hands_dz", hands_dz_m_, "m", "world", "the lift guard's lowering of both hands' targets"},
          {models::kPhaseColumn, static_cast<double>(static_cast<int>(phase_)), "1", "-", kPhaseMeaning}};
}

}  // namespace pivotal::control
