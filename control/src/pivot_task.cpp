#include "pivotal/control/pivot_task.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pivotal/models/check_macros.h"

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

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Approach: return "approach";
    case Phase::Close: return "close";
    case Phase::Settle: return "settle";
    case Phase::Sequence: return "sequence";
    case Phase::Hold: return "hold";
  }
  return "?";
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
  depth_m_ = {-o_.pre_grasp_m, -o_.pre_grasp_m};
  centre_ = 0.5 * (X_WLS_.translation() + X_WRS_.translation()).head<2>();
  com_ref_ = centre_;
  p_s_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  phase_start_s_.fill(std::numeric_limits<double>::quiet_NaN());
}

double PivotTask::end_s() const { return t_plan0_ + plan_.duration_s + o_.hold_after_s; }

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
  const double tau = std::max(0.0, t - t_plan0_);
  for (std::size_t h = 0; h < 2; ++h) {
    Eigen::Vector3d p, n;
    planned(tau, h, p, n);
    (h == kRight ? tg.p_WRH : tg.p_WLH) = p + depth_m_[h] * n;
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
      planned(std::max(0.0, s.t_s - t_plan0_), h, p, n);
      depth_m_[h] = closed_depth_m_[h] + grip_[h].step(dot(filtered_[h], n));
    }
  }
  Phase next;
  if (t_next <= o_.approach_s) next = Phase::Approach;
  else if (t_next > t_plan0_ + plan_.duration_s) next = Phase::Hold;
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
  if (o_.balance) {
    com_ref_ = balance_.step(kin_.com_W(), hands, centre_);
    p_s_ = balance_.balancing_point();
  } else {
    p_s_ = balance_.balancing_point_of(kin_.com_W(), hands);  // measured all the same, for the trace
  }
  const IkTargets tg = targets_at(t_next);
  kin_.solve(tg, o_.ik_iterations_per_tick);
  p_W_hand_ref_ = {tg.p_WRH, tg.p_WLH};
  JointCommands c;
  c.q_rad = kin_.joint_angles();
  c.base_z_ref_m = kin_.base().translation().z();
  return c;
}

std::vector<std::string> PivotTask::signal_names() const {
  return {"rh_ref_x", "rh_ref_y", "rh_ref_z", "lh_ref_x", "lh_ref_y", "lh_ref_z", "rh_depth", "lh_depth", "com_ref_x", "com_ref_y", "ps_ctrl_x", "ps_ctrl_y", "phase"};
}

std::vector<double> PivotTask::signals() const {
  const auto& r = p_W_hand_ref_[kRight];
  const auto& l = p_W_hand_ref_[kLeft];
  // A trace holds no NaN: before the first step (or with the feet pulling) the controller's
  // balancing point is written as the CoM reference.
  const Eigen::Vector2d ps = p_s_.allFinite() ? p_s_ : com_ref_;
  return {r.x(), r.y(), r.z(), l.x(), l.y(), l.z(), depth_m_[kRight], depth_m_[kLeft], com_ref_.x(), com_ref_.y(),
          ps.x(), ps.y(), static_cast<double>(static_cast<int>(phase_))};
}

}  // namespace pivotal::control
