// The robot-box-floor simulation: the initial state, the Simbody plant (sensors, servos,
// recording, fall detection) and the pivot task's controller in the closed loop.
#include <Simbody.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "pivotal/control/controller.h"
#include "pivotal/control/pivot_task.h"
#include "pivotal/models/check_macros.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/error.h"
#include "pivotal/sim/simulation.h"

#include "pivotal/models/memory.h"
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


Eigen::Vector3d eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

struct Recorder {
  const World& w;
  Trace trace;
  std::vector<double> row;
  bool with_box = false;
  std::size_t signals = 0;                         // the controller's published signals
  Vec3 size{0};                                    // the box's
  double noise_N = 0.0;                            // wrist force sensor noise (standard deviation)
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  control::Sensors sensed;                         // what the robot measured at the last sample
  bool sole_contact[2] = {false, false};           // ground truth at the last sample [left, right]
  Recorder(const World& world, bool box, const std::vector<std::string>& signal_names, double noise, unsigned seed)
      : w(world), with_box(box), signals(signal_names.size()), noise_N(noise), rng(seed) {
    for (const char* c : {"t", "com_x", "com_y", "com_z", "lf_x", "lf_y", "lf_yaw", "lf_contact", "rf_x", "rf_y",
                          "rf_yaw", "rf_contact", "zmp_x", "zmp_y", "lf_fz", "rf_fz", "waist_x", "waist_y", "waist_z",
                          "waist_tilt_deg", "waist_qw", "waist_qx", "waist_qy", "waist_qz"})
      trace.add_column(c);
    // The robot's angular momentum about its CoM (the dynamic balancing point's last term).
    for (const char* c : {"com_Lx", "com_Ly", "com_Lz"}) trace.add_column(c);
    if (with_box)
      for (const char* c : {"obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz", "rh_x", "rh_y", "rh_z",
                            "lh_x", "lh_y", "lh_z", "rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz", "fo_fx",
                            "fo_fy", "fo_fz", "vtx_x", "vtx_y", "vtx_z"})
        trace.add_column(c);
    if (with_box)
      for (const char* c : {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"}) trace.add_column(c);
    // The palm frames' origins (the hand links'), where a hand is, whatever its pads press.
    if (with_box)
      for (const char* c : {"rh_palm_x", "rh_palm_y", "rh_palm_z", "lh_palm_x", "lh_palm_y", "lh_palm_z"}) trace.add_column(c);
    if (with_box && noise_N > 0)
      for (const char* c : {"rh_true_fx", "rh_true_fy", "rh_true_fz", "lh_true_fx", "lh_true_fy", "lh_true_fz"})
        trace.add_column(c);
    // The controller's signals (commanded palm points rh_ref_*, lh_ref_*; its phase).
    for (const std::string& c : signal_names) trace.add_column(c);
    for (int link : w.joint_link) trace.add_column("q_" + w.robot.links[static_cast<std::size_t>(link)].joint);
    // The high-gain plant: the largest |tau| / effort limit over the joints, of the
    // torques their prescribed motion takes (sim/README.md "Plants").
    if (w.servo != nullptr && w.servo->prescribed()) {
      trace.add_column("torque_effort_ratio");
      implied.resize(w.servo->joints().size());
      for (std::size_t j = 0; j < implied.size(); ++j) {
        implied[j].joint = w.robot.links[static_cast<std::size_t>(w.joint_link[j])].joint;
        implied[j].effort_Nm = w.servo->joints()[j].effort_Nm;
      }
    }
  }
  std::vector<ImpliedTorque> implied;  // the high-gain plant's: per joint, servo order

  // The torques the joints' prescribed motion takes now (Simbody's motion multipliers, in
  // u slots): each joint's largest so far, and the largest |tau| / effort over the joints.
  double implied_torques(const State& s) {
    w.system.realize(s, Stage::Acceleration);
    const std::vector<double> tau = w.prescribed_joint_torques(s);
    double worst = 0.0;
    for (std::size_t j = 0; j < implied.size(); ++j) {
      const double t = tau[j];
      ImpliedTorque& it = implied[j];
      if (std::abs(t) > it.max_abs_Nm) it.max_abs_Nm = std::abs(t), it.t_s = s.getTime(), it.at_max_Nm = t;
      if (it.effort_Nm > 0.0) worst = std::max(worst, std::abs(t) / it.effort_Nm);
    }
    return worst;
  }

  void record(const State& s, const std::vector<double>& controller_signals) {
    PIVOTAL_DEMAND(controller_signals.size() == signals);
    w.system.realize(s, Stage::Velocity);
    row.clear();
    row.push_back(s.getTime());
    sensed.t_s = s.getTime();
    const Vec3 com = w.robot_com(s);
    row.insert(row.end(), {com[0], com[1], com[2]});
    const auto floor = w.contact->read_floor(s);
    const auto& points = w.contact->floor_points();
    double fz[2] = {0, 0};
    Vec3 cop_num(0);
    double cop_den = 0;
    bool touch[2] = {false, false};
    Vec3 f_sole[2] = {Vec3(0), Vec3(0)}, tau_sole[2] = {Vec3(0), Vec3(0)};  // [left, right] (contact groups)
    for (std::size_t i = 0; i < floor.size(); ++i) {
      const int g = points[i].group;
      if (g != kLeftSole && g != kRightSole) continue;
      if (!floor[i].in_contact) continue;
      touch[g] = true;
      fz[g] += floor[i].force_G[2];
      f_sole[g] += floor[i].force_G;
      tau_sole[g] += cross(floor[i].point_G - w.link_in_ground(s, g == kLeftSole ? w.robot.l_sole : w.robot.r_sole).p(), floor[i].force_G);
      cop_num += floor[i].force_G[2] * floor[i].point_G;
      cop_den += floor[i].force_G[2];
    }
    for (const auto& [link, g] : {std::pair{w.robot.l_sole, 0}, std::pair{w.robot.r_sole, 1}}) {
      const Transform X = w.link_in_ground(s, link);
      const double yaw = std::atan2(X.R()[1][0], X.R()[0][0]);
      row.insert(row.end(), {X.p()[0], X.p()[1], yaw, touch[g] ? 1.0 : 0.0});
      sole_contact[g] = touch[g];
    }
    // The CoP is undefined with no sole force (lf_contact = rf_contact = 0 say so): the
    // soles' midpoint is written then (a trace holds no NaN).
    const Vec3 cop = cop_den > 0 ? cop_num / cop_den : 0.5 * (Vec3(row[4], row[5], 0) + Vec3(row[8], row[9], 0));
    row.insert(row.end(), {cop[0], cop[1], fz[0], fz[1]});
    for (std::size_t foot : {control::kRight, control::kLeft}) {
      const int g = foot == control::kRight ? kRightSole : kLeftSole;
      sensed.f_S_W_N[foot] = eigen(f_sole[g]);
      sensed.tau_S_W_Nm[foot] = eigen(tau_sole[g]);
    }
    const Transform Xb = w.matter.getMobilizedBody(w.base).getBodyTransform(s);
    sensed.X_WB = to_eigen(Xb);
    row.insert(row.end(), {Xb.p()[0], Xb.p()[1], Xb.p()[2], std::acos(std::clamp(Xb.R()[2][2], -1.0, 1.0)) * 180 / M_PI});
    {  // the base's orientation (for the report's replay: the root link in the world)
      const Quaternion q = Xb.R().convertRotationToQuaternion();
      row.insert(row.end(), {q[0], q[1], q[2], q[3]});
    }
    {  // sum over the robot's bodies of I_c w + m (p_c - c) x v_c, world
      Vec3 L(0);
      for (MobilizedBodyIndex b(1); b < w.matter.getNumBodies(); ++b) {
        if (with_box && b == w.box) continue;
        const MobilizedBody& mb = w.matter.getMobilizedBody(b);
        const MassProperties& mp = mb.getBodyMassProperties(s);
        const Rotation& R = mb.getBodyRotation(s);
        const Vec3 p_c = mb.findStationLocationInGround(s, mp.getMassCenter());
        const Vec3 v_c = mb.findStationVelocityInGround(s, mp.getMassCenter());
        const Inertia I_c = mp.calcCentralInertia().reexpress(~R);
        L += I_c * mb.getBodyAngularVelocity(s) + mp.getMass() * cross(p_c - com, v_c);
      }
      row.insert(row.end(), {L[0], L[1], L[2]});
    }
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
        for (int k = 0; k < 3; ++k) {
          row.push_back(f[h][k] + (noise_N > 0 ? noise_N * normal(rng) : 0.0));
          sensed.f_H_W_N[static_cast<std::size_t>(h)][k] = row.back();  // the reading, noise included
        }
      for (std::size_t h = 0; h < 2; ++h) sensed.tau_H_W_Nm[h] = eigen(tau[h]);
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
      for (int h = 0; h < 2; ++h) {
        const Vec3 p = w.link_in_ground(s, h == 0 ? w.robot.r_hand : w.robot.l_hand).p();
        row.insert(row.end(), {p[0], p[1], p[2]});
      }
      if (noise_N > 0)
        for (int h = 0; h < 2; ++h) row.insert(row.end(), {f[h][0], f[h][1], f[h][2]});
    }
    row.insert(row.end(), controller_signals.begin(), controller_signals.end());
    sensed.q_rad = w.joint_angles(s);
    sensed.v_radps = w.joint_speeds(s);
    for (double q : sensed.q_rad) row.push_back(q);
    if (!implied.empty()) row.push_back(implied_torques(s));
    trace.append_row(row);
  }
};



// The simulated robot as the controllers see it: sensors from the recorder's last sample
// (the plant's sensor model: the wrist noise), joint commands to the servos, one control
// period of integration at a time, ground truth to the trace and the fall detection.
class SimbodyPlant : public control::Plant {
 public:
  SimbodyPlant(const World& w, State& s, const StepperOptions& so, Recorder& rec, double base_z_ref_m)
      : w_(w), stepper_(w.system, s, so, &w), rec_(rec), period_s_(so.period_s), base_z_ref_m_(base_z_ref_m) {}

  double time_s() const override { return stepper_.state().getTime(); }
  control::Sensors sense() override { return rec_.sensed; }
  void actuate(const control::JointCommands& c) override {
    if (!c.q_rad.empty()) w_.servo->command(stepper_.state().getTime(), c.q_rad, period_s_);
    if (!std::isnan(c.base_z_ref_m)) base_z_ref_m_ = c.base_z_ref_m;
  }
  void advance_to(double t_s) override {
    // Friction anchors move with the contacts at the control period (contact_model.h).
    w_.contact->update_anchors(stepper_.state());
    stepper_.advance_to(t_s);
  }
  void record(const std::vector<double>& controller_signals) override {
    rec_.record(stepper_.state(), controller_signals);
    fall_check(stepper_.state());
  }

  StepperStats stats() const { return stepper_.stats(); }
  bool fell = false;
  std::string fell_reason;
  double fell_t_s = 0.0;

 private:
  void fall_check(const State& st) {
    if (fell) return;
    const Transform Xb = w_.matter.getMobilizedBody(w_.base).getBodyTransform(st);
    const double tilt = std::acos(std::clamp(Xb.R()[2][2], -1.0, 1.0)) * 180 / M_PI;
    const bool support = rec_.sole_contact[0] || rec_.sole_contact[1];
    if (!support && no_support_since_ < 0) no_support_since_ = st.getTime();
    if (support) no_support_since_ = -1.0;
    std::string why;
    if (tilt > kFallTilt_deg) why = "the base tilted " + std::to_string(tilt) + " deg from vertical";
    else if (Xb.p()[2] < base_z_ref_m_ - kFallSink_m)
      why = "the base sank to " + std::to_string(Xb.p()[2]) + " m, " + std::to_string(base_z_ref_m_ - Xb.p()[2]) +
            " m below where the controller holds it";
    else if (no_support_since_ >= 0 && st.getTime() - no_support_since_ > kNoSupport_s) why = "no sole touched the floor";
    if (!why.empty()) {
      fell = true;
      fell_reason = why;
      fell_t_s = st.getTime();
    }
  }

  const World& w_;
  mutable Stepper stepper_;
  Recorder& rec_;
  double period_s_;
  double base_z_ref_m_;
  double no_support_since_ = -1.0;
};

}  // namespace

std::string SimulationOptions::validate() const {
  if (!(accuracy >= 0.0) || !std::isfinite(accuracy)) return "the accuracy must be 0 (the scenario's) or positive";
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) return "the duration must be 0 (the whole task) or positive";
  if (!(max_ticks >= 0.0)) return "the tick budget must be 0 (the machine's) or positive";
  return {};
}

SimulationResult simulate(const Scenario& sc, const SimulationOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError("simulation options", 0, 0, why);
  const auto wall0 = std::chrono::steady_clock::now();
  const RobotModel robot = sc.robot.urdf_path.empty() ? builtin_robot() : load_robot_urdf(sc.robot.urdf_path);
  const bool with_box = opt.task != SimulationTask::Stand;
  SimulationResult res;
  std::string profile_warning;
  WorldOptions wo;
  wo.profile = resolve_robot_profile(sc.robot.urdf_path, robot, profile_warning);
  res.robot_profile = wo.profile.source;
  if (!profile_warning.empty()) res.warnings.push_back(profile_warning);
  wo.with_box = with_box;
  wo.sole_floor = with_friction(sc.simulation.sole_floor, sc.floor.friction);
  wo.box_floor = with_friction(sc.simulation.box_floor, sc.floor.friction);
  wo.hand_box = with_friction(sc.simulation.hand_box, sc.grasp.friction);
  const bool high_gain = sc.simulation.plant == models::PlantKind::HighGain;
  wo.prescribed_joints = high_gain;
  const IntegratorKind kind = opt.integrator.value_or(sc.simulation.integrator);
  if (high_gain && kind == IntegratorKind::Cvode)
    throw InputError("simulation options", 0, 0,
                     "the high-gain plant prescribes the joints' motion, which the cvode path does not integrate (expected " +
                         std::string(models::kHighGainIntegrators) + ")");
  if (!high_gain && kind == IntegratorKind::DormandPrince)
    throw InputError("simulation options", 0, 0,
                     "dopri5 integrates the high-gain plant's reduced equations, not the torque-servo plant's dynamic joints");
  res.plant = std::string(models::to_string(sc.simulation.plant));
  res.integrator = std::string(models::to_string(kind));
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
  w.servo->hold(q0);
  double commanded_base_z = -sole_mid.z() - kPreload_m;  // the IK's base height, once it runs
  w.system.realize(s, Stage::Position);
  const Transform X_lsole0 = w.link_in_ground(s, robot.l_sole), X_rsole0 = w.link_in_ground(s, robot.r_sole);

  // ---- the pivot task: plan, ready posture, the controller ----
  const bool pivot = opt.task == SimulationTask::Pivot;
  models::Plan plan;
  std::unique_ptr<WholeBodyIk> ik;
  std::unique_ptr<SimbodyKinematics> kinematics;
  std::unique_ptr<control::PivotTask> task;
  bool po_balance = false;
  if (pivot) {
    plan = plan_pivot(sc);
    // The IK starts from, and is pulled towards, the robot profile's nominal posture
    // (HRP-2's half-sitting for the built-in model), the soles on the floor about the origin.
    std::vector<double> qn(w.joint_link.size(), 0.0);
    for (std::size_t j = 0; j < qn.size(); ++j) qn[j] = wo.profile.nominal_rad(robot.links[static_cast<std::size_t>(w.joint_link[j])].joint);
    w.set_robot(s, Transform(), qn);
    w.system.realize(s, Stage::Position);
    const Vec3 mid = 0.5 * (w.link_in_ground(s, robot.l_sole).p() + w.link_in_ground(s, robot.r_sole).p());
    w.set_robot(s, Transform(Vec3(-mid[0], -mid[1], -mid[2] - kPreload_m)), qn);
    w.system.realize(s, Stage::Position);
    ik = std::make_unique<WholeBodyIk>(w, s, qn);
    kinematics = std::make_unique<SimbodyKinematics>(*ik);
    control::PivotTaskOptions po;
    po.period_s = sc.control.period_s;
    po.force_filter_samples = sc.control.force_filter_samples;
    po.grip_force_N = sc.grasp.impedance.force_N;
    po.settle_s = sc.simulation.settle_s;
    const auto& im = sc.grasp.impedance;
    po.impedance.mass_kg = im.mass_kg;
    po.impedance.damping_Ns_per_m = im.damping_Ns_per_m;
    // The hand-force balance (control/balance.h): the CoM moves so that the balancing point
    // from the wrist sensors stays at the soles' middle (scenario control.balance).
    po.balance = sc.control.balance;
    po_balance = po.balance;
    po.stepping = sc.pivot.stepping;
    po.step_length_m = sc.pivot.step_threshold_m;
    po.object_weight_N = sc.object.mass_kg * pivotal::kStandardGravity_mps2;
    po.impedance_hand = {im.both_hands || im.hand == models::Hand::Right, im.both_hands || im.hand == models::Hand::Left};
    task = std::make_unique<control::PivotTask>(plan, to_eigen(X_lsole0), to_eigen(X_rsole0), *kinematics, po);
    // The ready posture, before t = 0: hands 3 cm outside the faces.
    task->prepare();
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
    w.servo->hold(ik->joint_angles());
  }

  control::HoldController hold;
  control::Controller& controller = pivot ? static_cast<control::Controller&>(*task) : hold;
  Recorder rec(w, with_box, controller.signal_names(), sc.simulation.wrist_force_noise_N, sc.simulation.noise_seed);
  rec.size = Vec3(sc.object.size_m.x(), sc.object.size_m.y(), sc.object.size_m.z());
  StepperOptions so;
  so.kind = kind;
  so.prescribed_motion = high_gain;
  so.accuracy = opt.accuracy > 0 ? opt.accuracy : sc.simulation.accuracy;
  res.accuracy = so.accuracy;
  so.period_s = sc.control.period_s;
  so.max_steps_per_period = sc.simulation.max_steps_per_period;
  w.system.realize(s, Stage::Position);
  if (kind == IntegratorKind::Cvode) so.u_time_scales_s = w.velocity_error_time_scales(s, kVelocityErrorTimeScale_s);
  so.end_s = opt.duration_s > 0 ? opt.duration_s : pivot ? task->end_s() : 10.0;
  {
    // The run's budget on the task's own timeline (its stepping pauses included; the
    // scenario's check at load estimates them).
    const double ticks = std::ceil(so.end_s / so.period_s);
    const double budget = opt.max_ticks > 0 ? opt.max_ticks : models::simulation_tick_budget();
    if (ticks > budget) {
      // The pivot task's length is the scenario's (its cycles); a stand task's, the caller's.
      const auto it = pivot && opt.duration_s <= 0 ? sc.key_lines.find("pivot.cycles") : sc.key_lines.end();
      std::ostringstream m;
      m << (it == sc.key_lines.end() ? "the run" : "'pivot.cycles': the task's timeline") << " lasts " << so.end_s << " s, " << ticks << " control ticks, about "
        << models::simulation_bytes(ticks) / 1e9 << " GB (expected at most " << budget
        << (opt.max_ticks > 0 ? " ticks, the run's budget" : " ticks, half this machine's memory")
        << ": fewer cycles, shorter steps or a longer control.period_s)";
      throw InputError(sc.source, it == sc.key_lines.end() ? 0 : it->second, 0, m.str());
    }
  }
  if (pivot) {
    res.timeline = task->timeline();
    res.foot_steps = task->foot_steps();
  }
  SimbodyPlant plant(w, s, so, rec, commanded_base_z);
  control::ClosedLoopOptions lo;
  lo.period_s = so.period_s;
  lo.end_s = so.end_s;
  double last_progress = 0.0;
  // Wall time per phase of the task: each tick's (integration, control, recording) goes
  // to the phase the task is in after it.
  std::array<double, control::kPhaseCount> phase_wall_s{};
  double last_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  lo.after_record = [&](double t_s) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (pivot) phase_wall_s[static_cast<std::size_t>(task->phase())] += wall - last_wall;
    last_wall = wall;
    if (opt.progress && wall - last_progress >= 1.0) {
      opt.progress(t_s, wall);
      last_progress = wall;
    }
  };
  lo.stop = opt.stop;
  const control::ClosedLoopResult loop = control::run_closed_loop(plant, controller, lo);
  res.stopped = loop.stopped;
  if (loop.failed) {
    res.failed = true;
    res.failure = loop.failure;
    res.failure_t_s = loop.failure_t_s;
  } else {
    const StepperStats stats = plant.stats();
    res.steps = stats.steps;
    res.rhs_evaluations = stats.rhs_evaluations;
    res.jacobian_evaluations = stats.jacobian_evaluations;
    res.linear_setups = stats.linear_setups;
  }
  res.balance_in_loop = pivot && po_balance;
  res.fell = plant.fell;
  res.fell_reason = plant.fell_reason;
  res.fell_t_s = plant.fell_t_s;
  if (pivot)
    for (std::size_t k = 0; k < control::kPhaseCount; ++k) {
      const double t = task->phase_start_s()[k];
      if (!std::isnan(t)) {
        res.phase_start_s.emplace_back(control::to_string(static_cast<control::Phase>(k)), t);
        res.phase_wall_s.emplace_back(control::to_string(static_cast<control::Phase>(k)), phase_wall_s[k]);
      }
    }
  res.implied_torques = rec.implied;
  res.trace = std::move(rec.trace);
  res.sim_s = res.trace.rows() ? res.trace.column("t").back() : 0.0;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace pivotal::sim
