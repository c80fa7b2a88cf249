#include "pivotal/control/pivot_task.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "pivotal/models/check_macros.h"
#include "pivotal/models/constants.h"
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

// The options, refused (std::invalid_argument) before any law is built from them.
const PivotTaskOptions& valid(const PivotTaskOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw std::invalid_argument("PivotTask: " + why);
  return o;
}

GripHandOptions grip_hand_options(const PivotTaskOptions& o, std::size_t hand) {
  GripHandOptions g;
  g.period_s = o.period_s;
  g.approach_s = o.approach_s;
  g.pre_grasp_m = o.pre_grasp_m;
  g.approach_end_m = o.approach_end_m;
  g.close_speed_mps = o.close_speed_mps;
  g.max_squeeze_m = o.max_squeeze_m;
  g.grip_force_N = o.grip_force_N;
  g.impedance = o.impedance_hand[hand];
  g.impedance_law = o.impedance;
  g.close_admittance_m_per_Ns = o.close_admittance_m_per_Ns;
  g.max_dz_m = o.lift_guard_max_m;
  g.settle_admittance_m_per_Ns = o.settle_admittance_m_per_Ns;
  g.settle_until_s = o.approach_s + o.close_s + o.settle_s;
  return g;
}

// The hands' vertical share only with one hand on eq. (1) (pivot_task.h says why).
bool share_vertical(const PivotTaskOptions& o) {
  return o.hand_share_m_per_Ns > 0.0 && o.impedance_hand[kRight] != o.impedance_hand[kLeft];
}

HandShareOptions hand_share_options(const PivotTaskOptions& o) {
  return {o.period_s, share_vertical(o) ? o.hand_share_m_per_Ns : 0.0, o.hand_share_tangential_m_per_Ns, o.lift_guard_max_m,
          o.hand_share_max_vertical_m};
}

BalanceOptions balance_options(const PivotTaskOptions& o, const WholeBodyKinematics& kin) {
  BalanceOptions b = o.balance_law;
  b.robot_mass_kg = kin.mass_kg();
  b.period_s = o.period_s;
  return b.validate().empty() ? b : BalanceOptions{};  // the kinematics' mass is checked there
}

}  // namespace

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
  if (!(close_admittance_m_per_Ns >= 0.0) || !std::isfinite(close_admittance_m_per_Ns))
    return "the closing's vertical admittance must be 0 (off) or positive";
  if (!(settle_admittance_m_per_Ns >= 0.0) || !std::isfinite(settle_admittance_m_per_Ns))
    return "the settle's admittance must be 0 (off) or positive";
  if (!(balance_planned_feedforward_s >= 0.0) || !std::isfinite(balance_planned_feedforward_s))
    return "the balance's planned feed-forward time constant must be 0 (off) or positive";
  if (!(hand_share_m_per_Ns >= 0.0) || !std::isfinite(hand_share_m_per_Ns) || !(hand_share_tangential_m_per_Ns >= 0.0) ||
      !std::isfinite(hand_share_tangential_m_per_Ns))
    return "the hands' share admittances must be 0 (off) or positive";
  if (!positive(hand_share_max_vertical_m)) return "the hands' vertical share needs a positive bound";
  if (!object_size_m.allFinite() || !(object_size_m.minCoeff() >= 0.0)) return "the object's size must be non-negative";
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
    : plan_(plan), X_WLS_(X_WLS), X_WRS_(X_WRS), kin_(kinematics), o_(valid(options)),
      filter_{ForceFilter(o_.force_filter_samples), ForceFilter(o_.force_filter_samples)},
      hands_{GripHand(grip_hand_options(o_, kRight)), GripHand(grip_hand_options(o_, kLeft))},
      balance_(balance_options(o_, kinematics)),
      ik_com_(o_.period_s, o_.ik_com_max_correction_m),
      lift_({o_.period_s, o_.object_weight_N, o_.min_floor_share, o_.lift_guard_gain_m_per_Ns, o_.lift_guard_return_s, o_.lift_guard_max_m}),
      step_admittance_({o_.period_s, o_.step_admittance_m_per_Ns, o_.lift_guard_return_s, o_.lift_guard_max_m}),
      share_(hand_share_options(o_)) {
  PIVOTAL_DEMAND_MSG(plan_.t_s.size() >= 2, "a plan has at least two samples");
  // Where the object stands on its pivot vertex alone (the others over 1 mm up, as the
  // preflight counts them) and, with one hand on eq. (1), each hand's vertical force there
  // in the plan's statics.
  share_enabled_ = (share_vertical(o_) || o_.hand_share_tangential_m_per_Ns > 0.0) && o_.object_size_m.minCoeff() > 0.0;
  share_N_.assign(plan_.t_s.size(), {0.0, 0.0});
  share_on_vertex_.assign(plan_.t_s.size(), 0);
  plan_F_N_.assign(plan_.t_s.size(), Eigen::Vector3d::Zero());
  if (o_.object_size_m.minCoeff() > 0.0) {
    constexpr double kAlone_m = 1.0e-3;  // = analysis::PreflightOptions::lifted_m
    models::BoxObject box;
    box.size_m = o_.object_size_m;
    const bool both = o_.impedance_hand[kRight] && o_.impedance_hand[kLeft];
    for (const models::PlannedStep& st : plan_.steps) {
      for (std::size_t k = st.first_sample; k <= st.last_sample && k < plan_.t_s.size(); ++k) {
        if (!models::on_vertex_alone(box, plan_.R_WO[k], plan_.p_WO[k], st.step.vertex, kAlone_m)) continue;
        share_on_vertex_[k] = 1;
        const Eigen::Vector3d r_R = plan_.p_WRH[k] - st.p_WV, r_L = plan_.p_WLH[k] - st.p_WV, r_g = plan_.p_WOcm[k] - st.p_WV;
        // The hands' net force in the grip mode's statics: with both on eq. (1) their
        // vertical couple takes the moment about the object's x axis (analysis/preflight.h).
        const Eigen::Vector3d x_O = plan_.R_WO[k].col(0);
        plan_F_N_[k] = static_hand_force_N(r_R, r_L, r_g, o_.object_weight_N, both ? &x_O : nullptr);
        // The vertical share needs one hand on eq. (1): F is then the one-hand model's, and
        // each hand's share its F_z / 2 (static_hand_lift_N).
        if (share_vertical(o_)) share_N_[k] = {0.5 * plan_F_N_[k].z(), 0.5 * plan_F_N_[k].z()};
      }
    }
  }
  t_plan0_ = o_.approach_s + o_.close_s + o_.settle_s;
  timeline_.sequence_start_s = t_plan0_;
  if (o_.stepping) {
    // Each step: the CoM onto the right foot, the left foot forward, the CoM onto it, the
    // right foot forward, the CoM to the middle (the paper's Fig. 11).
    const StepSequencerOptions so{o_.period_s, o_.step_shift_s, o_.step_swing_s, o_.step_height_m, o_.rmc_gain_per_s};
    std::vector<Eigen::Vector2d> delta_W;
    for (const models::RobotStepEvent& e : plan_.robot_steps) {
      const double moved = e.object_moved_m.norm();
      if (!(moved > 0.0)) continue;
      timeline_.pauses.push_back({e.t_s, StepSequencer::pause_s(so)});
      delta_W.push_back(o_.step_length_m * e.object_moved_m / moved);
    }
    steps_ = StepSequencer(so, timeline_, std::move(delta_W));
    foot_steps_ = steps_.foot_steps(X_WRS_.translation(), X_WLS_.translation());
  }
  centre_ = 0.5 * (X_WLS_.translation() + X_WRS_.translation()).head<2>();
  com_ref_ = centre_;
  p_s_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  phase_start_s_.fill(std::numeric_limits<double>::quiet_NaN());
}

PivotTaskOptions pivot_task_options(const models::Scenario& sc) {
  PivotTaskOptions po;
  po.period_s = sc.control.period_s;
  po.force_filter_samples = sc.control.force_filter_samples;
  po.grip_force_N = sc.grasp.impedance.force_N;
  po.settle_s = sc.simulation.settle_s;
  const auto& im = sc.grasp.impedance;
  po.impedance.mass_kg = im.mass_kg;
  po.impedance.damping_Ns_per_m = im.damping_Ns_per_m;
  po.impedance_hand = {im.both_hands || im.hand == models::Hand::Right, im.both_hands || im.hand == models::Hand::Left};
  // The hand-force balance (balance.h): the CoM moves so that the balancing point from the
  // wrist sensors stays at the soles' middle (scenario control.balance).
  po.balance = sc.control.balance;
  po.stepping = sc.pivot.stepping;
  po.step_length_m = sc.pivot.step_threshold_m;
  po.object_weight_N = sc.object.mass_kg * kStandardGravity_mps2;
  po.object_size_m = sc.object.size_m;
  return po;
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

std::size_t PivotTask::plan_sample_at(double t) const {
  // The plan's sample nearest at or after the plan time of run time t.
  const auto& ts = plan_.t_s;
  const double tau = std::clamp(timeline_.plan_time(t), 0.0, ts.back());
  return std::min(static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), tau) - ts.begin()), ts.size() - 1);
}

IkTargets PivotTask::targets_at(double t) const {
  IkTargets tg;
  tg.X_WLS = X_WLS_;
  tg.X_WRS = X_WRS_;
  const double tau = std::max(0.0, timeline_.plan_time(t));
  for (std::size_t h = 0; h < 2; ++h) {
    Eigen::Vector3d p, n;
    planned(tau, h, p, n);
    (h == kRight ? tg.p_WRH : tg.p_WLH) = p + hands_[h].depth_m() * n + Eigen::Vector3d(0.0, 0.0, lift_.dz_m() + hands_[h].dz_m() + step_admittance_.dz_m()[h]) + share_.offset_m()[h];
    (h == kRight ? tg.n_RH_W : tg.n_LH_W) = n;
  }
  // The CoM where the balance puts it (balance.h), or over the soles' midpoint without it.
  tg.p_WCom_xy = com_ref_;
  return tg;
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
  // The grip: each hand's depth, on the normal force it feels along its face's normal at
  // the plan's start (closing) and now (eq. 1).
  for (std::size_t h = 0; h < 2; ++h) {
    Eigen::Vector3d p, n0, n;
    planned(0.0, h, p, n0);
    planned(std::max(0.0, timeline_.plan_time(s.t_s)), h, p, n);
    hands_[h].step(t_next, dot(filtered_[h], n0), dot(filtered_[h], n), filtered_[h].z());
  }
  const int pause = timeline_.pause_at(t_next);
  const Phase next = next_phase(t_next, pause, o_.approach_s, timeline_.run_time(plan_.duration_s, true), t_plan0_,
                                hands_[kRight].closed() && hands_[kLeft].closed());
  if (std::isnan(phase_start_s_[static_cast<std::size_t>(next)])) phase_start_s_[static_cast<std::size_t>(next)] = s.t_s;
  phase_ = next;

  // Balance on the forces just filtered and the hands and CoM as last commanded.
  const std::array<HandReading, 2> hands{HandReading{p_W_hand_ref_[kRight], filtered_[kRight]},
                                         HandReading{p_W_hand_ref_[kLeft], filtered_[kLeft]}};
  if (pause >= 0 && pause != steps_.pause()) {  // a step begins
    const Eigen::Vector2d com = kin_.com_W().head<2>();
    steps_.begin(pause, {X_WRS_, X_WLS_}, com, centre_);
    ik_com_.set_bias(com_ref_ - com);  // the IK's CoM error as it stood
    step_admittance_.begin({filtered_[kRight].z(), filtered_[kLeft].z()});
  }
  const bool step_ended = pause < 0 && steps_.pause() >= 0;
  if (step_ended) {  // the support is the new soles
    steps_.end();
    centre_ = 0.5 * (X_WLS_.translation() + X_WRS_.translation()).head<2>();
  }
  if (steps_.pause() >= 0) {
    const Eigen::Vector2d rmc_p = steps_.step(t_next, X_WRS_, X_WLS_);
    com_ref_ = ik_com_.target(rmc_p, kin_.com_W().head<2>(), o_.ik_com_integral_s);
    p_s_ = balance_.balancing_point_of(kin_.com_W(), hands);
  } else {
    Eigen::Vector2d nominal;
    if (o_.balance) {
      // The plan's statics as the balance's feed-forward (pivot_task.h).
      const Eigen::Vector3d com = kin_.com_W();
      if (o_.balance_planned_feedforward_s > 0.0) {
        const Eigen::Vector3d half = 0.5 * plan_F_N_[plan_sample_at(t_next)];
        const Eigen::Vector2d p = balance_.balancing_point_of(com, {HandReading{p_W_hand_ref_[kRight], half}, HandReading{p_W_hand_ref_[kLeft], half}});
        const Eigen::Vector2d D_p = p.allFinite() ? Eigen::Vector2d(p - com.head<2>()) : Eigen::Vector2d::Zero();
        const double a = std::exp(-o_.period_s / o_.balance_planned_feedforward_s);
        planned_shift_ = a * planned_shift_ + (1.0 - a) * D_p;
      }
      nominal = balance_.step(com, hands, centre_, planned_shift_);
      p_s_ = balance_.balancing_point();
      // The IK leaves its CoM 25-50 mm from its target (the hands and the posture pull it):
      // the balance asks for a CoM, so the target carries the integral of what the IK leaves.
      nominal = ik_com_.target(nominal, kin_.com_W().head<2>(), o_.balance_ik_com_integral_s);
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
  // The lift guard, once both hands hold the object; the hands' vertical admittance.
  if (o_.object_weight_N > 0.0 && hands_[kRight].closed() && hands_[kLeft].closed() && t_next > t_plan0_)
    lift_.step(filtered_[kRight].z() + filtered_[kLeft].z());  // the hands' upward force on the object
  step_admittance_.step(steps_.pause() >= 0, {filtered_[kRight].z(), filtered_[kLeft].z()});
  // The hands' share, on the plan's sample nearest at or after the period's end.
  if (share_enabled_) {
    const std::size_t k = plan_sample_at(t_next);
    const bool holding = hands_[kRight].closed() && hands_[kLeft].closed() && t_next > t_plan0_ && steps_.pause() < 0;
    share_.step(holding, share_on_vertex_[k] != 0, share_N_[k], plan_.R_WO[k].col(0), filtered_);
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
  constexpr std::string_view kShare =
      "the hand's target offset towards its static share (HandShare: vertical on the pivot vertex, along the face on more)";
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
          {"rh_depth", hands_[kRight].depth_m(), "m", "face normal", kDepth},
          {"lh_depth", hands_[kLeft].depth_m(), "m", "face normal", kDepth},
          {"com_ref_x", com_ref_.x(), "m", "world", "the CoM reference the balance law gives the IK"},
          {"com_ref_y", com_ref_.y(), "m", "world", "the CoM reference the balance law gives the IK"},
          {"ps_ctrl_x", ps.x(), "m", "world", "the balancing point from the filtered wrist forces (the balance law's measurement)"},
          {"ps_ctrl_y", ps.y(), "m", "world", "the balancing point from the filtered wrist forces (the balance law's measurement)"},
          {"plan_t", std::max(0.0, timeline_.plan_time(t_next_s_)), "s", "-", "the plan's clock (stopped while the robot steps)"},
          {"hands_dz", lift_.dz_m(), "m", "world", "the lift guard's lowering of both hands' targets"},
          {"rh_share_dx", share_.offset_m()[kRight].x(), "m", "world", kShare},
          {"rh_share_dy", share_.offset_m()[kRight].y(), "m", "world", kShare},
          {"rh_share_dz", share_.offset_m()[kRight].z(), "m", "world", kShare},
          {"lh_share_dx", share_.offset_m()[kLeft].x(), "m", "world", kShare},
          {"lh_share_dy", share_.offset_m()[kLeft].y(), "m", "world", kShare},
          {"lh_share_dz", share_.offset_m()[kLeft].z(), "m", "world", kShare},
          {models::kPhaseColumn, static_cast<double>(static_cast<int>(phase_)), "1", "-", kPhaseMeaning}};
}

}  // namespace pivotal::control
