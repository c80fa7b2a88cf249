// The robot-box-floor simulation: the initial state, the Simbody plant (sensors, servos,
// recording, fall detection) and the pivot task's controller in the closed loop.
#include <Simbody.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "pivotal/control/controller.h"
#include "pivotal/control/pivot_task.h"
#include "pivotal/models/check_macros.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/error.h"
#include "pivotal/sim/simulation.h"

#include "fall_detector.h"
#include "ik.h"
#include "observer.h"
#include "pivotal/models/planner.h"
#include "sensor_model.h"
#include "stepper.h"
#include "trace_recorder.h"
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

// The simulated robot as the controllers see it: each control tick the plant reads the
// ground truth (Observer), gives the controller what its sensors measure of it
// (SensorModel), writes the truth, the readings and the controller's outputs to the trace
// (TraceRecorder) and watches for a fall (FallDetector); joint commands go to the servos,
// and it integrates one control period at a time.
class SimbodyPlant : public control::Plant {
 public:
  SimbodyPlant(const World& w, State& s, const StepperOptions& so, Observer& observer, SensorModel& sensors,
               TraceRecorder& recorder, double base_z_ref_m)
      : w_(w), stepper_(w.system, s, so, &w), observer_(observer), sensors_(sensors), recorder_(recorder),
        period_s_(so.period_s), base_z_ref_m_(base_z_ref_m) {}

  double time_s() const override { return stepper_.state().getTime(); }
  control::Sensors sense() override { return sensors_.last(); }
  void actuate(const control::JointCommands& c) override {
    if (!c.q_rad.empty()) w_.servo->command(stepper_.state().getTime(), c.q_rad, period_s_);
    if (!std::isnan(c.base_z_ref_m)) base_z_ref_m_ = c.base_z_ref_m;
  }
  void advance_to(double t_s) override {
    // Friction anchors move with the contacts at the control period (contact_model.h).
    w_.contact->update_anchors(stepper_.state());
    stepper_.advance_to(t_s);
  }
  void record(const std::vector<control::Signal>& outputs) override {
    const Observation& truth = observer_.observe(stepper_.state());
    recorder_.record(truth, sensors_.measure(truth), outputs);
    fall_.update(truth, base_z_ref_m_);
  }

  StepperStats stats() const { return stepper_.stats(); }
  const FallDetector& fall() const { return fall_; }

 private:
  const World& w_;
  mutable Stepper stepper_;
  Observer& observer_;
  SensorModel& sensors_;
  TraceRecorder& recorder_;
  FallDetector fall_;
  double period_s_;
  double base_z_ref_m_;
};

}  // namespace

std::string SimulationOptions::validate() const {
  if (!(accuracy >= 0.0) || !std::isfinite(accuracy)) return "the accuracy must be 0 (the scenario's) or positive";
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) return "the duration must be 0 (the whole task) or positive";
  if (!(max_ticks >= 0.0)) return "the tick budget must be 0 (the machine's) or positive";
  if (!(ik_step_fraction >= 0.0 && ik_step_fraction <= 1.0)) return "the IK's step fraction must be from 0 (its own) to 1";
  if (ik_map_every_ticks < 0) return "the IK map's interval must be 0 (never) or a number of ticks";
  return {};
}

SimulationResult simulate(const Scenario& sc, const SimulationOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError("simulation options", 0, 0, why);
  const auto wall0 = std::chrono::steady_clock::now();
  const RobotModel& robot = sc.robot.robot_model();
  const bool with_box = opt.task != SimulationTask::Stand;
  SimulationResult res;
  WorldOptions wo;
  wo.profile = sc.robot.robot_profile();
  res.robot_profile = wo.profile.source;
  if (!sc.robot.profile_warning().empty()) res.warnings.push_back(sc.robot.profile_warning());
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
  double ik_map_t_s = 0.0;  // the time the IK's map diagnostics are stamped with (the last tick's)
  std::unique_ptr<SimbodyKinematics> kinematics;
  std::unique_ptr<control::PivotTask> task;
  bool po_balance = false;
  if (pivot) {
    plan = opt.plan != nullptr ? *opt.plan : plan_pivot(sc);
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
    IkWeights weights;
    if (opt.ik_step_fraction > 0.0) weights.step_fraction = opt.ik_step_fraction;
    kinematics = std::make_unique<SimbodyKinematics>(*ik, weights, SimbodyKinematics::Diagnostics{opt.ik_map_every_ticks, &res.ik_map, &ik_map_t_s});
    const control::PivotTaskOptions po = control::pivot_task_options(sc);
    po_balance = po.balance;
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
  Observer observer(w, with_box, sc.object.size_m);
  SensorModel sensors({sc.simulation.wrist_force_noise_N, sc.simulation.noise_seed});
  TraceLayout layout;
  layout.with_box = with_box;
  layout.true_hand_forces = sc.simulation.wrist_force_noise_N > 0;
  layout.outputs = controller.outputs();
  for (int link : w.joint_link) layout.joints.push_back(w.robot.links[static_cast<std::size_t>(link)].joint);
  layout.torque_effort = !observer.implied_torques().empty();
  TraceRecorder recorder(layout);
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
  // The run's budget on the task's own timeline (its stepping pauses included; the
  // scenario's check at load estimates them). The pivot task's length is the scenario's
  // (its cycles); a stand task's, the caller's.
  models::check_run_budget(sc, so.end_s, opt.max_ticks, pivot && opt.duration_s <= 0);
  if (pivot) {
    res.timeline = task->timeline();
    res.foot_steps = task->foot_steps();
  }
  SimbodyPlant plant(w, s, so, observer, sensors, recorder, commanded_base_z);
  control::ClosedLoopOptions lo;
  lo.period_s = so.period_s;
  lo.end_s = so.end_s;
  double last_progress = 0.0;
  // Wall time per phase of the task: each tick's (integration, control, recording) goes
  // to the phase the task is in after it.
  std::array<double, control::kPhaseCount> phase_wall_s{};
  double last_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  lo.after_record = [&](double t_s) {
    ik_map_t_s = t_s;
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
  res.fell = plant.fall().fell();
  res.fell_reason = plant.fall().reason();
  res.fell_t_s = plant.fall().t_s();
  if (pivot)
    for (std::size_t k = 0; k < control::kPhaseCount; ++k) {
      const double t = task->phase_start_s()[k];
      if (!std::isnan(t)) {
        res.phase_start_s.emplace_back(control::to_string(static_cast<control::Phase>(k)), t);
        res.phase_wall_s.emplace_back(control::to_string(static_cast<control::Phase>(k)), phase_wall_s[k]);
      }
    }
  res.implied_torques = observer.implied_torques();
  res.trace = recorder.take();
  res.sim_s = res.trace.rows() ? res.trace.column("t").back() : 0.0;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace pivotal::sim
