// The robot-box-floor simulation: initial state, controllers every control period,
// recording, fall detection.
#include <Simbody.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <cmath>
#include <random>

#include "pivotal/models/constants.h"
#include "pivotal/sim/simulation.h"
#include "ik.h"
#include "pivotal/models/planner.h"
#include "stepper.h"
#include "world.h"

namespace pivotal::sim {

using namespace SimTK;

namespace {

// Contact materials: the scenario's (models/contact.md argues the defaults), with the
// friction coefficients of the floor and of the grasp.
ContactMaterial with_friction(ContactMaterial m, double mu) {
  m.friction = mu;
  return m;
}

// Fall criteria: the base tilts more than this from vertical, or sinks this far below
// where the controller holds it (a squat to reach is commanded; a collapse is not), or no
// sole touches the floor for this long.
constexpr double kFallTilt_deg = 30.0;
constexpr double kFallSink_m = 0.15;
constexpr double kNoSupport_s = 0.25;

// One damped Gauss-Newton step of the IK per control tick: its damping persists across
// ticks and the targets move under 1 mm per tick, so it tracks them; measured on the paper
// task, the same trajectory as with 2 steps to 0.03 mm, with 40 % fewer integrator steps
// (more iterations per tick make the joint commands sharper, not the tracking better).
constexpr int kIkIterationsPerTick = 1;

struct Recorder {
  const World& w;
  Trace trace;
  std::vector<double> row;
  bool with_box = false, with_refs = false;
  std::array<Vec3, 2> hand_ref{Vec3(0), Vec3(0)};  // the commanded palm points (right, left)
  Vec3 size{0};                                    // the box's
  double noise_N = 0.0;                            // wrist force sensor noise (standard deviation)
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  Recorder(const World& world, bool box, bool refs, double noise, unsigned seed)
      : w(world), with_box(box), with_refs(refs), noise_N(noise), rng(seed) {
    for (const char* c : {"t", "com_x", "com_y", "com_z", "lf_x", "lf_y", "lf_yaw", "lf_contact", "rf_x", "rf_y",
                          "rf_yaw", "rf_contact", "zmp_x", "zmp_y", "lf_fz", "rf_fz", "waist_x", "waist_y", "waist_z",
                          "waist_tilt_deg"})
      trace.add_column(c);
    if (with_box)
      for (const char* c : {"obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz", "rh_x", "rh_y", "rh_z",
                            "lh_x", "lh_y", "lh_z", "rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz", "fo_fx",
                            "fo_fy", "fo_fz", "vtx_x", "vtx_y", "vtx_z"})
        trace.add_column(c);
    if (with_box)
      for (const char* c : {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"}) trace.add_column(c);
    if (with_box && noise_N > 0)
      for (const char* c : {"rh_true_fx", "rh_true_fy", "rh_true_fz", "lh_true_fx", "lh_true_fy", "lh_true_fz"})
        trace.add_column(c);
    if (with_refs)
      for (const char* c : {"rh_ref_x", "rh_ref_y", "rh_ref_z", "lh_ref_x", "lh_ref_y", "lh_ref_z"}) trace.add_column(c);
    for (int link : w.joint_link) trace.add_column("q_" + w.robot.links[static_cast<std::size_t>(link)].joint);
  }

  void record(const State& s) {
    w.system.realize(s, Stage::Velocity);
    row.clear();
    row.push_back(s.getTime());
    // The robot's centre of mass (the box is a body of the same system: left out).
    Vec3 com(0);
    double mass = 0.0;
    for (MobilizedBodyIndex b(1); b < w.matter.getNumBodies(); ++b) {
      if (with_box && b == w.box) continue;
      const MobilizedBody& mb = w.matter.getMobilizedBody(b);
      const double m = mb.getBodyMass(s);
      com += m * mb.findStationLocationInGround(s, mb.getBodyMassCenterStation(s));
      mass += m;
    }
    com /= mass;
    row.insert(row.end(), {com[0], com[1], com[2]});
    const auto floor = w.contact->read_floor(s);
    const auto& points = w.contact->floor_points();
    double fz[2] = {0, 0};
    Vec3 cop_num(0);
    double cop_den = 0;
    bool touch[2] = {false, false};
    for (std::size_t i = 0; i < floor.size(); ++i) {
      const int g = points[i].group;
      if (g != kLeftSole && g != kRightSole) continue;
      if (!floor[i].in_contact) continue;
      touch[g] = true;
      fz[g] += floor[i].force_G[2];
      cop_num += floor[i].force_G[2] * floor[i].point_G;
      cop_den += floor[i].force_G[2];
    }
    for (const auto& [link, g] : {std::pair{w.robot.l_sole, 0}, std::pair{w.robot.r_sole, 1}}) {
      const Transform X = w.link_in_ground(s, link);
      const double yaw = std::atan2(X.R()[1][0], X.R()[0][0]);
      row.insert(row.end(), {X.p()[0], X.p()[1], yaw, touch[g] ? 1.0 : 0.0});
    }
    // The CoP is undefined with no sole force (lf_contact = rf_contact = 0 say so): the
    // soles' midpoint is written then (a trace holds no NaN).
    const Vec3 cop = cop_den > 0 ? cop_num / cop_den : 0.5 * (Vec3(row[4], row[5], 0) + Vec3(row[8], row[9], 0));
    row.insert(row.end(), {cop[0], cop[1], fz[0], fz[1]});
    const Transform Xb = w.matter.getMobilizedBody(w.base).getBodyTransform(s);
    row.insert(row.end(), {Xb.p()[0], Xb.p()[1], Xb.p()[2], std::acos(std::clamp(Xb.R()[2][2], -1.0, 1.0)) * 180 / M_PI});
    if (with_box) {
      const Transform Xo = w.matter.getMobilizedBody(w.box).getBodyTransform(s);
      const Quaternion q = Xo.R().convertRotationToQuaternion();
      row.insert(row.end(), {Xo.p()[0], Xo.p()[1], Xo.p()[2], q[0], q[1], q[2], q[3]});
      // Hands: the force each exerts ON the object (minus the contact force on the hand)
      // and its point, the normal-force-weighted mean of the pads' contact points.
      const auto hands = w.contact->read_box(s);
      const auto& hp = w.contact->box_points();
      Vec3 f[2] = {Vec3(0), Vec3(0)}, p_num[2] = {Vec3(0), Vec3(0)};
      double n[2] = {0, 0};
      for (std::size_t i = 0; i < hands.size(); ++i) {
        const int h = hp[i].group == kRightHand ? 0 : 1;
        if (!hands[i].in_contact) continue;
        f[h] -= hands[i].force_G;
        p_num[h] += hands[i].normal_N * hands[i].point_G;
        n[h] += hands[i].normal_N;
      }
      Vec3 p_hand[2];
      for (int h = 0; h < 2; ++h) {
        p_hand[h] = n[h] > 0 ? p_num[h] / n[h] : w.link_in_ground(s, h == 0 ? w.robot.r_hand : w.robot.l_hand).p();
        row.insert(row.end(), {p_hand[h][0], p_hand[h][1], p_hand[h][2]});
      }
      // The couple a palm exerts besides its force at that point (a palm is not a point
      // contact): the moment of its pads' forces about the point.
      Vec3 tau[2] = {Vec3(0), Vec3(0)};
      for (std::size_t i = 0; i < hands.size(); ++i) {
        const int h = hp[i].group == kRightHand ? 0 : 1;
        if (hands[i].in_contact) tau[h] += cross(hands[i].point_G - p_hand[h], -hands[i].force_G);
      }
      // What the wrist sensors read: the true force plus the scenario's noise.
      for (int h = 0; h < 2; ++h)
        for (int k = 0; k < 3; ++k) row.push_back(f[h][k] + (noise_N > 0 ? noise_N * normal(rng) : 0.0));
      Vec3 fo(0), vtx_num(0);
      double vtx_den = 0;
      for (std::size_t i = 0; i < floor.size(); ++i) {
        if (points[i].group != kBoxFloor || !floor[i].in_contact) continue;
        fo += floor[i].force_G;
        vtx_num += floor[i].force_G[2] * floor[i].point_G;
        vtx_den += floor[i].force_G[2];
      }
      // The box's point of contact with the floor (force-weighted); airborne, its lowest
      // corner.
      Vec3 vtx;
      if (vtx_den > 0) {
        vtx = vtx_num / vtx_den;
      } else {
        vtx = Vec3(0, 0, Infinity);
        for (int c = 0; c < 8; ++c) {
          const Vec3 p = Xo * Vec3((c & 1 ? 0.5 : -0.5) * size[0], (c & 2 ? 0.5 : -0.5) * size[1], c & 4 ? size[2] : 0.0);
          if (p[2] < vtx[2]) vtx = p;
        }
      }
      row.insert(row.end(), {fo[0], fo[1], fo[2], vtx[0], vtx[1], vtx[2]});
      for (int h = 0; h < 2; ++h) row.insert(row.end(), {tau[h][0], tau[h][1], tau[h][2]});
      if (noise_N > 0)
        for (int h = 0; h < 2; ++h) row.insert(row.end(), {f[h][0], f[h][1], f[h][2]});
    }
    if (with_refs)
      for (const Vec3& p : hand_ref) row.insert(row.end(), {p[0], p[1], p[2]});
    for (double q : w.joint_angles(s)) row.push_back(q);
    trace.append_row(row);
  }
};

}  // namespace

SimulationResult simulate(const Scenario& sc, const SimulationOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const RobotModel robot = sc.robot.urdf_path.empty() ? builtin_robot() : load_robot_urdf(sc.robot.urdf_path);
  const bool with_box = opt.task != SimulationTask::Stand;
  WorldOptions wo;
  wo.with_box = with_box;
  wo.sole_floor = with_friction(sc.simulation.sole_floor, sc.floor.friction);
  wo.box_floor = with_friction(sc.simulation.box_floor, sc.floor.friction);
  wo.hand_box = with_friction(sc.simulation.hand_box, sc.grasp.friction);
  World w(robot, sc, wo);
  State s = w.system.getDefaultState();

  // Initial posture: the zero pose, base at the height that puts the sole pads 1 mm
  // into the floor (their static penetration), feet about the origin (SPEC.md).
  const auto X0 = robot.zero_pose_X_RL();
  const Eigen::Vector3d sole_mid =
      0.5 * (X0[static_cast<std::size_t>(robot.l_sole)].translation() + X0[static_cast<std::size_t>(robot.r_sole)].translation());
  constexpr double kPreload_m = 0.001;
  const Transform X_GBase(Rotation(), Vec3(-sole_mid.x(), -sole_mid.y(), -sole_mid.z() - kPreload_m));
  std::vector<double> q0(w.joint_link.size(), 0.0);
  w.set_robot(s, X_GBase, q0);
  if (with_box) {
    const auto& pose = sc.object.pose;
    w.set_box(s, Transform(Rotation(pose.yaw_rad, ZAxis), Vec3(pose.x_m, pose.y_m, -0.0003)));
  }
  w.servo->q_ref() = q0;
  double commanded_base_z = -sole_mid.z() - kPreload_m;  // the IK's base height, once it runs
  w.system.realize(s, Stage::Position);
  const Transform X_lsole0 = w.link_in_ground(s, robot.l_sole), X_rsole0 = w.link_in_ground(s, robot.r_sole);

  // ---- the pivot task: plan, ready posture, hand targets over time ----
  const bool pivot = opt.task == SimulationTask::Pivot;
  Plan plan;
  std::unique_ptr<WholeBodyIk> ik;
  // Tracking mode (no force control): both hands are position-controlled. They come from
  // 3 cm outside their faces to 5 mm outside over the approach, then close at a slow
  // speed until each one's filtered normal force reaches the grip force; that depth into
  // the face is then held for the settle time and the whole sequence.
  constexpr double kApproach_s = 1.0;
  constexpr double kClose_s = 1.5;        // budget for closing (5 mm + the squeeze at kCloseSpeed)
  constexpr double kPreGrasp_m = 0.03;
  constexpr double kApproachEnd_m = 0.005;
  constexpr double kCloseSpeed_mps = 0.01;
  constexpr double kMaxSqueeze_m = 0.01;  // a hand that has not felt the face by then stops here
  constexpr double kHoldAfter_s = 1.0;
  double t_plan0 = 0.0;
  std::array<Vec3, 2> filtered_force{Vec3(0), Vec3(0)};  // the wrist sensors, filtered
  std::array<double, 2> depth{-kPreGrasp_m, -kPreGrasp_m};
  std::array<bool, 2> closed{false, false};
  std::deque<std::array<Vec3, 2>> force_history;  // the last force_filter_samples readings
  const auto planned = [&](double tau, int hand, Vec3& p, UnitVec3& n) {
    // The plan sampled at tau (linear between its samples); the palm pushes into its face.
    const auto& ts = plan.t_s;
    const double tc = std::clamp(tau, 0.0, ts.back());
    std::size_t k = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), tc) - ts.begin());
    k = std::clamp<std::size_t>(k, 1, ts.size() - 1);
    const double a = (tc - ts[k - 1]) / (ts[k] - ts[k - 1]);
    const auto& P = hand == 0 ? plan.p_WRH : plan.p_WLH;
    const Eigen::Vector3d pe = (1 - a) * P[k - 1] + a * P[k];
    const Eigen::Vector3d y = ((1 - a) * plan.R_WO[k - 1].col(1) + a * plan.R_WO[k].col(1)).normalized();
    const Eigen::Vector3d ne = hand == 0 ? y : Eigen::Vector3d(-y);
    p = Vec3(pe.x(), pe.y(), pe.z());
    n = UnitVec3(Vec3(ne.x(), ne.y(), ne.z()));
  };
  const auto targets_at = [&](double t) {
    IkTargets tg;
    tg.X_G_lsole = X_lsole0;
    tg.X_G_rsole = X_rsole0;
    const double tau = std::max(0.0, t - t_plan0);
    for (int h = 0; h < 2; ++h) {
      Vec3 p;
      UnitVec3 n;
      planned(tau, h, p, n);
      (h == 0 ? tg.p_rhand : tg.p_lhand) = p + depth[static_cast<std::size_t>(h)] * n.asVec3();
      (h == 0 ? tg.n_rhand : tg.n_lhand) = n;
    }
    // Balance in tracking mode: the CoM held over the soles' midpoint. The paper's law
    // (move the CoM so that the static balancing point, hand forces included, stays
    // centred) is force feedback: with both hands position-controlled on a stiff grip it
    // closes a loop of gain ~ z_hand k_t / W (0.62 m x 8e4 N/m / 569 N = 87 per metre of
    // hand slip) and, in simulation, throws the robot over within a second of the grip.
    // It belongs with the force-controlled grip (eq. 1), not here.
    const Vec2 c(0, 0);
    tg.com_xy = c;
    return tg;
  };
  if (pivot) {
    plan = plan_pivot(sc);
    t_plan0 = kApproach_s + kClose_s + sc.simulation.settle_s;
    // The IK starts from, and is pulled towards, HRP-2's half-sitting posture (legs -26,
    // 50, -24 deg at hip, knee and ankle pitch) with the chest pitched 0.3 rad and the
    // arms forward, the soles on the floor about the origin.
    std::vector<double> qn(w.joint_link.size(), 0.0);
    for (std::size_t j = 0; j < qn.size(); ++j) {
      const std::string& name = robot.links[static_cast<std::size_t>(w.joint_link[j])].joint;
      const auto has = [&](const char* k) { return name.find(k) != std::string::npos; };
      if (has("LEG_JOINT2")) qn[j] = -0.454;
      else if (has("LEG_JOINT3")) qn[j] = 0.873;
      else if (has("LEG_JOINT4")) qn[j] = -0.419;
      else if (name == "CHEST_JOINT1") qn[j] = 0.3;
      else if (has("ARM_JOINT0")) qn[j] = -0.8;
      else if (has("ARM_JOINT3")) qn[j] = -0.6;
    }
    w.set_robot(s, Transform(), qn);
    w.system.realize(s, Stage::Position);
    const Vec3 mid = 0.5 * (w.link_in_ground(s, robot.l_sole).p() + w.link_in_ground(s, robot.r_sole).p());
    w.set_robot(s, Transform(Vec3(-mid[0], -mid[1], -mid[2] - kPreload_m)), qn);
    w.system.realize(s, Stage::Position);
    ik = std::make_unique<WholeBodyIk>(w, s, qn);
    // The ready posture, before t = 0: hands 3 cm outside the faces.
    for (int k = 0; k < 10; ++k) ik->solve(targets_at(0.0), 10);
    // The IK holds the soles to its targets only as tightly as their weight: the base is
    // shifted so that they start exactly at the preload depth (a few mm more would launch
    // the robot off its pads).
    Transform X_base = ik->base();
    w.set_robot(s, X_base, ik->joint_angles());
    w.system.realize(s, Stage::Position);
    const double sole_z = 0.5 * (w.link_in_ground(s, robot.l_sole).p()[2] + w.link_in_ground(s, robot.r_sole).p()[2]);
    X_base.updP()[2] += 0.5 * (X_lsole0.p()[2] + X_rsole0.p()[2]) - sole_z;
    w.set_robot(s, X_base, ik->joint_angles());
    ik->set(X_base, ik->joint_angles());
    commanded_base_z = X_base.p()[2];
    w.servo->q_ref() = ik->joint_angles();
  }

  SimulationResult res;
  Recorder rec(w, with_box, pivot, sc.simulation.wrist_force_noise_N, sc.simulation.noise_seed);
  rec.size = Vec3(sc.object.size_m.x(), sc.object.size_m.y(), sc.object.size_m.z());
  StepperOptions so;
  so.kind = opt.integrator.value_or(sc.simulation.integrator);
  so.accuracy = opt.accuracy > 0 ? opt.accuracy : sc.simulation.accuracy;
  so.period_s = sc.control.period_s;
  so.max_steps_per_period = sc.simulation.max_steps_per_period;
  so.end_s = opt.duration_s > 0 ? opt.duration_s : pivot ? t_plan0 + plan.duration_s + kHoldAfter_s : 10.0;
  res.grasp_start_s = t_plan0;
  double last_progress = 0.0, no_support_since = -1.0;
  // Columns the controllers read back from the recorded trace, resolved once.
  const auto col_index = [&](const char* name) { return static_cast<std::size_t>(rec.trace.find(name)); };
  const std::size_t lf_contact = col_index("lf_contact"), rf_contact = col_index("rf_contact");
  const std::array<std::size_t, 2> hand_fx = with_box ? std::array<std::size_t, 2>{col_index("rh_fx"), col_index("lh_fx")}
                                                      : std::array<std::size_t, 2>{0, 0};
  const auto fall_check = [&](const State& st) {
    if (res.fell) return;
    const Transform Xb = w.matter.getMobilizedBody(w.base).getBodyTransform(st);
    const double tilt = std::acos(std::clamp(Xb.R()[2][2], -1.0, 1.0)) * 180 / M_PI;
    const std::size_t last = rec.trace.rows() - 1;
    const bool support = rec.trace.columns[lf_contact][last] > 0 || rec.trace.columns[rf_contact][last] > 0;
    if (!support && no_support_since < 0) no_support_since = st.getTime();
    if (support) no_support_since = -1.0;
    std::string why;
    if (tilt > kFallTilt_deg) why = "the base tilted " + std::to_string(tilt) + " deg from vertical";
    else if (Xb.p()[2] < commanded_base_z - kFallSink_m)
      why = "the base sank to " + std::to_string(Xb.p()[2]) + " m, " + std::to_string(commanded_base_z - Xb.p()[2]) +
            " m below where the controller holds it";
    else if (no_support_since >= 0 && st.getTime() - no_support_since > kNoSupport_s) why = "no sole touched the floor";
    if (!why.empty()) {
      res.fell = true;
      res.fell_reason = why;
      res.fell_t_s = st.getTime();
    }
  };
  try {
    const auto stats = run(
        w.system, s, so,
        [&](State& st) {
          w.contact->update_anchors(st);
          if (pivot) {
            // The wrist sensors: the 20-sample moving average of the hands' forces (paper).
            const std::size_t last = rec.trace.rows() - 1;
            std::array<Vec3, 2> f;
            for (std::size_t h = 0; h < 2; ++h) {
              const std::size_t c0 = hand_fx[h];  // fx, fy, fz are adjacent
              f[h] = Vec3(rec.trace.columns[c0][last], rec.trace.columns[c0 + 1][last], rec.trace.columns[c0 + 2][last]);
            }
            force_history.push_back(f);
            if (force_history.size() > static_cast<std::size_t>(sc.control.force_filter_samples)) force_history.pop_front();
            const std::size_t nf = std::min<std::size_t>(force_history.size(), static_cast<std::size_t>(sc.control.force_filter_samples));
            filtered_force = {Vec3(0), Vec3(0)};
            for (std::size_t k = force_history.size() - nf; k < force_history.size(); ++k)
              for (int h = 0; h < 2; ++h) filtered_force[static_cast<std::size_t>(h)] += force_history[k][static_cast<std::size_t>(h)] / static_cast<double>(nf);
            const double t_next = st.getTime() + sc.control.period_s;
            for (std::size_t h = 0; h < 2; ++h) {
              if (t_next <= kApproach_s) {
                depth[h] = -kPreGrasp_m + (kPreGrasp_m - kApproachEnd_m) * step_profile(t_next / kApproach_s);
              } else if (!closed[h]) {
                Vec3 p;
                UnitVec3 n;
                planned(0.0, static_cast<int>(h), p, n);
                // The normal force the hand exerts on its face, along the direction it pushes.
                const double f = dot(filtered_force[h], n.asVec3());
                if (f >= sc.grasp.impedance.force_N || depth[h] >= kMaxSqueeze_m) closed[h] = true;
                else depth[h] += kCloseSpeed_mps * sc.control.period_s;
              }
            }
            const IkTargets tg = targets_at(st.getTime() + sc.control.period_s);
            ik->solve(tg, kIkIterationsPerTick);
            commanded_base_z = ik->base().p()[2];
            rec.hand_ref = {tg.p_rhand, tg.p_lhand};
            w.servo->command(st.getTime(), ik->joint_angles(), sc.control.period_s);
          }
          return false;
        },
        [&](const State& st) {
          rec.record(st);
          fall_check(st);
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
          if (opt.progress && wall - last_progress >= 1.0) {
            opt.progress(st.getTime(), wall);
            last_progress = wall;
          }
        });
    res.steps = stats.steps;
    res.rhs_evaluations = stats.rhs_evaluations;
  } catch (const SimulationError& e) {
    res.failed = true;
    res.failure = e.what();
    res.failure_t_s = e.time_s();
  }
  res.trace = std::move(rec.trace);
  res.sim_s = res.trace.rows() ? res.trace.column("t").back() : 0.0;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace pivotal::sim
