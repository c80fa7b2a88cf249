#include "pivotal/control/balance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pivotal/mechanics/balance.h"
#include "pivotal/models/check_macros.h"
#include "pivotal/models/error.h"

namespace pivotal::control {

std::string BalanceOptions::validate() const {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(robot_mass_kg)) return "expected a positive robot mass (kg)";
  if (!positive(period_s)) return "expected a positive control period (s)";
  if (!positive(feedforward_s) || !positive(integral_s)) return "expected positive balance time constants (s)";
  if (!positive(max_offset_m)) return "expected a positive largest CoM offset (m)";
  return {};
}

BalanceLaw::BalanceLaw(const BalanceOptions& options) : o_(options) {
  if (const std::string why = o_.validate(); !why.empty()) throw InputError("balance options", 0, 0, why);
  ff_decay_ = std::exp(-o_.period_s / o_.feedforward_s);
}

void BalanceLaw::reset() {
  started_ = false;
  shift_.setZero();
  integral_.setZero();
}

Eigen::Vector2d BalanceLaw::balancing_point_of(const Eigen::Vector3d& p_WCom, const std::array<HandReading, 2>& hands) const {
  const std::array<mechanics::HandForce, 2> h{mechanics::HandForce{hands[0].p_W, hands[0].f_W},
                                             mechanics::HandForce{hands[1].p_W, hands[1].f_W}};
  const mechanics::BalancePoint bp = mechanics::static_balancing_point(p_WCom, o_.robot_mass_kg, h);
  return bp.valid ? bp.p_W : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}

Eigen::Vector2d BalanceLaw::step(const Eigen::Vector3d& p_WCom, const std::array<HandReading, 2>& hands,
                                 const Eigen::Vector2d& c, const Eigen::Vector2d& planned_shift_W) {
  PIVOTAL_DEMAND_MSG(planned_shift_W.allFinite(), "the balance's planned shift must be finite");
  p_s_ = balancing_point_of(p_WCom, hands);
  // The feet would have to pull: no balancing point to centre; hold the reference.
  if (!p_s_.allFinite()) return ref_;
  const Eigen::Vector2d D = p_s_ - p_WCom.head<2>() - planned_shift_W;
  if (!started_) {
    shift_ = D;
    started_ = true;
  } else {
    shift_ = ff_decay_ * shift_ + (1.0 - ff_decay_) * D;
  }
  integral_ -= (o_.period_s / o_.integral_s) * (p_s_ - c);
  Eigen::Vector2d ref = c - shift_ - planned_shift_W + integral_;
  for (int k = 0; k < 2; ++k) {
    const double lo = c[k] - o_.max_offset_m, hi = c[k] + o_.max_offset_m;
    if (ref[k] < lo || ref[k] > hi) {
      ref[k] = std::clamp(ref[k], lo, hi);
      // Anti-windup: the integral keeps only what the clamp lets through.
      integral_[k] = ref[k] - c[k] + shift_[k] + planned_shift_W[k];
    }
  }
  ref_ = ref;
  return ref_;
}

}  // namespace pivotal::control
