#include "pivotal/analysis/preflight.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pivotal/mechanics/grip_loop.h"
#include "pivotal/mechanics/pivot_statics.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/error.h"

namespace pivotal::analysis {

namespace {

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace

std::string PreflightOptions::validate() const {
  if (!(grip_safety_factor >= 1.0 && std::isfinite(grip_safety_factor))) return "the grip's safety factor must be at least 1";
  if (!(min_grip_N > 0.0 && max_grip_N >= min_grip_N && std::isfinite(max_grip_N)))
    return "the grip's bounds must be positive, the largest at least the least";
  if (!(lifted_m > 0.0 && std::isfinite(lifted_m))) return "the lifted tolerance must be positive";
  if (!(min_palm_friction >= 0.0 && std::isfinite(min_palm_friction))) return "the least palm friction must be 0 or more";
  if (!(landing_factor_one_hand >= 1.0 && std::isfinite(landing_factor_one_hand)) ||
      !(landing_factor_both_hands >= 1.0 && std::isfinite(landing_factor_both_hands)))
    return "the landing factors must be at least 1 (the statics are the least the floor holds)";
  return {};
}

double least_norm_squeeze_N(const Eigen::Vector3d& rR, const Eigen::Vector3d& rL, const Eigen::Vector3d& rg,
                            const Eigen::Vector3d& nR, const Eigen::Vector3d& nL, double weight_N, double mu) {
  const auto skew = [](const Eigen::Vector3d& a) {
    Eigen::Matrix3d S;
    S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return S;
  };
  // The least-norm palm forces that hold the weight's moment about the vertex (the floor's
  // point contact takes the net force), and the squeeze that, added along both normals,
  // puts each inside its friction cone: |t_h| <= mu (n_h . f_h + squeeze).
  Eigen::Matrix<double, 3, 6> A;
  A.block<3, 3>(0, 0) = skew(rR);
  A.block<3, 3>(0, 3) = skew(rL);
  const Eigen::Vector3d b = mechanics::weight_moment_Nm(rg, weight_N);
  const Eigen::Matrix<double, 6, 1> x = A.completeOrthogonalDecomposition().solve(b);
  double need = 0.0;
  for (const auto& [f, n] : {std::pair{Eigen::Vector3d(x.head<3>()), nR}, std::pair{Eigen::Vector3d(x.tail<3>()), nL}}) {
    const double fn = f.dot(n);
    need = std::max(need, (f - fn * n).norm() / mu - fn);
  }
  return need;
}

double floor_use(const Eigen::Vector3d& m, const Eigen::Vector3d& r, double weight_N, double mu) {
  const Eigen::Vector3d F = mechanics::net_hand_force_N(m, r);
  const Eigen::Vector3d R = Eigen::Vector3d(0.0, 0.0, weight_N) - F;
  if (!(R.z() > 0.0) || !(mu > 0.0)) return std::numeric_limits<double>::infinity();
  return std::hypot(R.x(), R.y()) / (mu * R.z());
}

Preflight preflight(const models::Scenario& sc, const models::Plan& plan, const PreflightOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("preflight options", 0, 0, why);
  Preflight out;
  const double M = sc.object.mass_kg, g = kStandardGravity_mps2, mu_p = sc.grasp.friction, mu_f = sc.floor.friction;
  // The squeeze the plan needs (the header's least-norm palm forces); palms without
  // friction hold nothing whatever the squeeze (refused below by the friction range).
  for (const models::PlannedStep& st : plan.steps) {
    if (!(mu_p > 0.0)) break;
    for (std::size_t k = st.first_sample; k <= st.last_sample && k < plan.t_s.size(); ++k) {
      const Eigen::Matrix3d& R = plan.R_WO[k];
      const Eigen::Vector3d& p = plan.p_WO[k];
      // The pivot vertex, and whether it is alone on the floor.
      const Eigen::Vector3d v = p + R * models::vertex_position_O(sc.object, st.step.vertex);
      if (!models::on_vertex_alone(sc.object, R, p, st.step.vertex, o.lifted_m)) continue;
      ++out.vertex_samples;
      const Eigen::Vector3d nR = R.col(1), nL = -R.col(1);  // the right palm pushes +y_O, the left -y_O
      const Eigen::Vector3d rR = plan.p_WRH[k] - v, rL = plan.p_WLH[k] - v, rg = plan.p_WOcm[k] - v;
      const double need = least_norm_squeeze_N(rR, rL, rg, nR, nL, M * g, mu_p);
      if (need > out.required_squeeze_N) {
        out.required_squeeze_N = need;
        out.t_required_s = plan.t_s[k];
      }
      // The floor's friction each grip mode uses (the header's models).
      const Eigen::Vector3d m = mechanics::weight_moment_Nm(rg, M * g), r_mid = 0.5 * (rR + rL);
      const double one = floor_use(m, r_mid, M * g, mu_f);
      const double both = floor_use(mechanics::both_hands_net_moment_Nm(m, R.col(0)), r_mid, M * g, mu_f);
      if (one > out.floor_use_one_hand) out.floor_use_one_hand = one, out.t_floor_use_s = plan.t_s[k];
      if (both > out.floor_use_both_hands) out.floor_use_both_hands = both, out.t_floor_use_both_hands_s = plan.t_s[k];
    }
  }
  // The grip's mode: the scenario's, or derived from the floor's friction.
  const bool mode_set = sc.key_lines.count("grasp.impedance.hand") > 0 || sc.key_lines.count("grasp.impedance.both_hands") > 0;
  const std::string use_text = "the floor's friction (mu " + fmt("%g", mu_f) + ") " + fmt("%.2f", out.floor_use_one_hand) +
                               " used with one impedance hand (t = " + fmt("%.2f", out.t_floor_use_s) + " s of the plan), " +
                               fmt("%.2f", out.floor_use_both_hands) + " with both (t = " + fmt("%.2f", out.t_floor_use_both_hands_s) + " s)";
  if (mode_set) {
    out.both_hands = sc.grasp.impedance.both_hands;
    out.mode_source = "scenario";
    out.mode_why = "grasp.impedance, as the scenario sets it; " + use_text;
  } else {
    out.both_hands = out.floor_use_one_hand > o.max_floor_use;
    out.mode_source = "derived";
    out.mode_why = (out.both_hands ? "both hands on eq. (1): " : "one impedance hand (the paper's): ") + use_text + "; both hands above " +
                   fmt("%g", o.max_floor_use);
  }
  // The grip: the scenario's, or derived from the need.
  const bool set = sc.key_lines.count("grasp.impedance.force_N") > 0;
  const std::string need_text = fmt("%.0f", out.required_squeeze_N) + " N to hold " + fmt("%g", M) + " kg at mu " +
                                fmt("%g", mu_p) + " (t = " + fmt("%.2f", out.t_required_s) + " s of the plan)";
  if (set) {
    out.grip_N = sc.grasp.impedance.force_N;
    out.grip_source = "scenario";
    out.grip_why = "grasp.impedance.force_N, as the scenario sets it";
  } else {
    out.grip_N = std::max(o.min_grip_N, o.grip_safety_factor * out.required_squeeze_N);
    out.grip_source = "derived";
    out.grip_why = "each palm must squeeze " + need_text + "; " + fmt("%g", o.grip_safety_factor) +
                   " times that, at least the paper's " + fmt("%g", o.min_grip_N) + " N";
  }
  {
    Check c = make_check("the palms' friction is within the controllers' range", mu_p, Check::Relation::AtLeast, o.min_palm_friction, "",
                         "grasp.friction against the least the grip is built for (analysis/preflight.h: at 0.3 the palms "
                         "reach their cones at any grip)");
    out.checks.push_back(c);
    if (!c.passed && out.feasible) {
      out.feasible = false;
      out.headline = "the palms' friction " + fmt("%g", mu_p) + " is below the " + fmt("%g", o.min_palm_friction) +
                     " the grip is built for: at 0.3 the palms slip at any grip up to 4 times the need";
    }
  }
  {
    const double wanted = o.grip_safety_factor * out.required_squeeze_N;
    if (out.grip_N < wanted && out.required_squeeze_N > 0.0)
      out.warnings.push_back("the grip " + fmt("%.0f", out.grip_N) + " N is " + fmt("%.1f", out.grip_N / out.required_squeeze_N) +
                             " times the least each palm must squeeze (" + fmt("%.0f", out.required_squeeze_N) +
                             " N); the controllers were measured to need " + fmt("%g", o.grip_safety_factor) +
                             " times (analysis/preflight.h): expect the palms at their friction cones");
    Check c = make_check("the grip holds the object", out.grip_N, Check::Relation::AtLeast, out.required_squeeze_N, "N",
                         "each palm must squeeze " + need_text +
                             " with the palm forces shared evenly (the least-norm forces that hold its weight's moment "
                             "about the pivot vertex, over the plan's " + std::to_string(out.vertex_samples) +
                             " samples on the vertex alone: below it no controller holds the object); the controllers were "
                             "measured to need " + fmt("%g", o.grip_safety_factor) + " times that (analysis/preflight.h); the grip "
                             "is the " + out.grip_source + "'s");
    out.checks.push_back(c);
    if (!c.passed && out.feasible) {
      out.feasible = false;
      out.headline = "each palm must squeeze " + need_text + "; the grip is set to " + fmt("%.0f", out.grip_N) + " N";
    }
  }
  {
    Check c = make_check("the grip is within the hands' strength", out.grip_N, Check::Relation::AtMost, o.max_grip_N, "N",
                         "the grip a hand must hold (" + out.grip_source + ") against the most an HRP-2-class hand squeezes");
    out.checks.push_back(c);
    if (!c.passed && out.feasible) {
      out.feasible = false;
      out.headline = set ? "the grip is set to " + fmt("%.0f", out.grip_N) + " N; a hand squeezes at most " + fmt("%.0f", o.max_grip_N) + " N"
                         : "each palm must squeeze " + need_text + " (" + fmt("%.0f", out.grip_N) + " N with the safety factor " +
                               fmt("%g", o.grip_safety_factor) + "); a hand squeezes at most " + fmt("%.0f", o.max_grip_N) + " N";
    }
  }
  {
    // The floor at the landings: the chosen mode's model times its landing factor.
    const double use = out.both_hands ? out.floor_use_both_hands : out.floor_use_one_hand;
    const double factor = out.both_hands ? o.landing_factor_both_hands : o.landing_factor_one_hand;
    const double t_use = out.both_hands ? out.t_floor_use_both_hands_s : out.t_floor_use_s;
    out.floor_landing_use = factor * use;
    const std::string mode = out.both_hands ? "both hands on eq. (1)" : "one impedance hand";
    const std::string what = "with " + mode + " the plan's statics use at most " + fmt("%.2f", use) + " of the floor's friction (mu " +
                             fmt("%g", mu_f) + ", t = " + fmt("%.2f", t_use) + " s of the plan); the closed loop's landings were measured to ask up to " +
                             fmt("%g", factor) + " times that: " + fmt("%.2f", out.floor_landing_use);
    Check c = make_check("the floor's friction holds the landings", out.floor_landing_use, Check::Relation::AtMost, 1.0, "",
                         what + " (analysis/preflight.h: 1.78-2.03 times the model with both hands, 0.96-1.16 with one)");
    out.checks.push_back(c);
    if (!c.passed && out.feasible) {
      out.feasible = false;
      // The friction that would do, rounded up: the use goes as 1 / mu, and a figure rounded
      // down would name a floor this check refuses.
      const double needed = std::ceil(100.0 * mu_f * out.floor_landing_use - 1e-9) / 100.0;
      if (!(mu_f > 0.0))
        out.headline = "the floor has no friction (mu " + fmt("%g", mu_f) + "): nothing holds the pivot vertex";
      else if (!std::isfinite(use))
        out.headline = "with " + mode + " the plan's statics have the floor pull on the pivot vertex (the hands would carry more than the weight)";
      else
        out.headline = what + "; it needs a floor of mu " + fmt("%.2f", needed) + " or more";
    }
  }
  // The grip loop, on the palm the contact gives at that grip.
  const auto& im = sc.grasp.impedance;
  out.palm_stiffness_N_per_m = mechanics::palm_contact_stiffness_N_per_m(sc.simulation.hand_box.stiffness_N_per_m1_5, out.grip_N);
  const mechanics::GripLoop loop{im.mass_kg, im.damping_Ns_per_m, sc.control.period_s, sc.control.force_filter_samples};
  out.grip_loop_stiffness_limit_N_per_m = mechanics::grip_loop_stiffness_limit(loop);
  out.grip_loop_radius = mechanics::grip_loop_spectral_radius(loop, out.palm_stiffness_N_per_m);
  {
    Check c = make_check("the grip loop settles on the palm", out.grip_loop_stiffness_limit_N_per_m, Check::Relation::AtLeast,
                         out.palm_stiffness_N_per_m, "N/m",
                         "eq. (1) with m " + fmt("%g", im.mass_kg) + " kg, c " + fmt("%g", im.damping_Ns_per_m) + " N s/m through the " +
                             std::to_string(sc.control.force_filter_samples) + "-sample filter at " + fmt("%g", 1e3 * sc.control.period_s) +
                             " ms settles on faces softer than its limit (mechanics/grip_loop.h); the palm's contact stiffness at " +
                             fmt("%.0f", out.grip_N) + " N is " + fmt("%.0f", out.palm_stiffness_N_per_m) +
                             " N/m (spectral radius there " + fmt("%.4f", out.grip_loop_radius) + ")");
    out.checks.push_back(c);
    if (!c.passed && out.feasible) {
      out.feasible = false;
      out.headline = "the grip's impedance (m " + fmt("%g", im.mass_kg) + " kg, c " + fmt("%g", im.damping_Ns_per_m) +
                     " N s/m) settles only on faces softer than " + fmt("%.0f", out.grip_loop_stiffness_limit_N_per_m) +
                     " N/m; the palm is " + fmt("%.0f", out.palm_stiffness_N_per_m) + " N/m at " + fmt("%.0f", out.grip_N) + " N";
    }
  }
  return out;
}

models::Scenario with_preflight_grip(models::Scenario sc, const Preflight& p) {
  if (p.grip_source == "derived") sc.grasp.impedance.force_N = p.grip_N;
  if (p.mode_source == "derived") sc.grasp.impedance.both_hands = p.both_hands;
  return sc;
}

}  // namespace pivotal::analysis
