// Pivotal's simulation beside MuJoCo's, in one process, interleaved (issue 13): MuJoCo
// (Debian's libmujoco-dev) steps the matched scene — the same URDF's links and inertias, a
// free base, the same sole and palm pads, the scenario's box with corner spheres, position
// servos with the robot profile's gains (damping kd = kd_per_kp x kp) and gravity
// feed-forward — standing the task's 14.5 s in the profile's nominal posture; Pivotal runs
// `simulate paper` (the whole task, controllers in the loop). bench/README.md argues the
// matching and says what differs. Prints each round's real-time factors and their ratio,
// then the medians.
//
//   build/bench/bench_mujoco [ROUNDS]
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "pivotal/models/robot_model.h"
#include "pivotal/models/robot_profile.h"
#include "pivotal/models/scenario.h"
#include "pivotal/sim/simulation.h"

namespace {

using namespace pivotal;

// The matched scene's contact pads (sim/src/world.h, WorldOptions): the same radii.
constexpr double kSolePadRadius_m = 0.005;
constexpr double kPalmPadRadius_m = 0.01;
constexpr double kPalmPadHalf_m = 0.02;
constexpr double kBoxCornerRadius_m = 0.002;
// A run "falls" when the base sinks this far below where it started (the posture no
// longer holds).
constexpr double kFallSink_m = 0.1;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

struct Scene {
  std::string xml;
  Eigen::Vector3d base_p = Eigen::Vector3d::Zero();  // root link in the world, standing
};

// The links' poses in the root frame at the profile's nominal posture.
std::vector<Eigen::Isometry3d> nominal_fk(const models::RobotModel& r, const models::RobotProfile& p) {
  std::vector<Eigen::Isometry3d> X(r.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < r.links.size(); ++i) {
    const auto& l = r.links[i];
    Eigen::Isometry3d J = l.X_PJ;
    if (l.type == models::RobotLink::Joint::Revolute) J.rotate(Eigen::AngleAxisd(p.nominal_rad(l.joint), l.axis_J));
    X[i] = X[static_cast<std::size_t>(l.parent)] * J;
  }
  return X;
}

Scene matched_scene(const models::RobotModel& r, const models::RobotProfile& prof, const models::Scenario& sc, double dt_s,
                    const char* integrator) {
  std::ostringstream x;
  const double mu = sc.floor.friction;
  x << "<mujoco model=\"pivotal-matched\">\n"
    << "<compiler angle=\"radian\" autolimits=\"true\"/>\n"
    << "<option timestep=\"" << dt_s << "\" integrator=\"" << integrator << "\" gravity=\"0 0 -9.80665\"/>\n"
    << "<worldbody>\n<geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\" friction=\"" << mu << " 0.005 0.0001\"/>\n";
  // The standing height: the nominal posture's soles on the floor.
  const auto X = nominal_fk(r, prof);
  const double sole_z = std::min(X[static_cast<std::size_t>(r.l_sole)].translation().z(),
                                 X[static_cast<std::size_t>(r.r_sole)].translation().z());
  Scene s;
  s.base_p = Eigen::Vector3d(0, 0, -sole_z);
  // Bodies, parents before children (RobotModel's order): emitted recursively.
  std::vector<std::vector<int>> children(r.links.size());
  for (std::size_t i = 1; i < r.links.size(); ++i) children[static_cast<std::size_t>(r.links[i].parent)].push_back(static_cast<int>(i));
  const double hl = r.sole_size_m.x() / 2 - kSolePadRadius_m, hw = r.sole_size_m.y() / 2 - kSolePadRadius_m;
  std::vector<std::string> actuators;
  const auto emit = [&](auto&& self, int i) -> void {
    const auto& l = r.links[static_cast<std::size_t>(i)];
    if (i == 0) x << "<body name=\"" << l.name << "\" pos=\"" << vec(s.base_p) << "\">\n<freejoint/>\n";
    else x << "<body name=\"" << l.name << "\" pos=\"" << vec(l.X_PJ.translation()) << "\" quat=\"" << quat(l.X_PJ.linear()) << "\">\n";
    if (l.type == models::RobotLink::Joint::Revolute) {
      const models::ServoGains g = prof.gains(l.joint);
      x << "<joint name=\"" << l.joint << "\" type=\"hinge\" axis=\"" << vec(l.axis_J) << "\" range=\"" << num(l.lower_rad) << " "
        << num(l.upper_rad) << "\" damping=\"" << num(g.kd_Nms_per_rad) << "\"/>\n";
      actuators.push_back("<position joint=\"" + l.joint + "\" kp=\"" + num(g.kp_Nm_per_rad) + "\"/>");
    }
    if (l.mass_kg > 0) {
      const Eigen::Matrix3d& I = l.inertia_com_L;
      x << "<inertial pos=\"" << vec(l.com_L) << "\" mass=\"" << num(l.mass_kg) << "\" fullinertia=\"" << num(I(0, 0)) << " "
        << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(0, 1)) << " " << num(I(0, 2)) << " " << num(I(1, 2)) << "\"/>\n";
    } else {
      // A massless frame (sole, palm, sensor) welded to its parent: MuJoCo wants some
      // inertia on every body; 1 ug is 1e-10 of the robot.
      x << "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-15 1e-15 1e-15\"/>\n";
    }
    if (i == r.l_sole || i == r.r_sole)
      for (int ix = -1; ix <= 1; ix += 2)
        for (int iy = -1; iy <= 1; iy += 2)
          x << "<geom type=\"sphere\" size=\"" << kSolePadRadius_m << "\" pos=\"" << num(ix * hl) << " " << num(iy * hw) << " "
            << kSolePadRadius_m << "\" friction=\"" << mu << " 0.005 0.0001\" mass=\"0\"/>\n";
    if (i == r.r_hand || i == r.l_hand)
      for (int ix = -1; ix <= 1; ix += 2)
        for (int iy = -1; iy <= 1; iy += 2)
          x << "<geom type=\"sphere\" size=\"" << kPalmPadRadius_m << "\" pos=\"" << num(ix * kPalmPadHalf_m) << " "
            << num(iy * kPalmPadHalf_m) << " " << -kPalmPadRadius_m << "\" friction=\"" << sc.grasp.friction
            << " 0.005 0.0001\" mass=\"0\"/>\n";
    for (int c : children[static_cast<std::size_t>(i)]) self(self, c);
    x << "</body>\n";
  };
  emit(emit, 0);
  // The box: a free body, its corner spheres on the bottom face and the top.
  const auto& b = sc.object;
  x << "<body name=\"box\" pos=\"" << num(b.pose.x_m) << " " << num(b.pose.y_m) << " 0\" euler=\"0 0 " << num(b.pose.yaw_rad)
    << "\">\n<freejoint/>\n";
  const double m = b.mass_kg, d = b.size_m.x(), w = b.size_m.y(), h = b.size_m.z();
  x << "<inertial pos=\"" << vec(b.p_OOcm_O) << "\" mass=\"" << num(m) << "\" diaginertia=\"" << num(m * (w * w + h * h) / 12) << " "
    << num(m * (d * d + h * h) / 12) << " " << num(m * (d * d + w * w) / 12) << "\"/>\n";
  for (double z : {kBoxCornerRadius_m, h - kBoxCornerRadius_m})
    for (int ix = -1; ix <= 1; ix += 2)
      for (int iy = -1; iy <= 1; iy += 2)
        x << "<geom type=\"sphere\" size=\"" << kBoxCornerRadius_m << "\" pos=\"" << num(ix * (d / 2 - kBoxCornerRadius_m)) << " "
          << num(iy * (w / 2 - kBoxCornerRadius_m)) << " " << num(z) << "\" friction=\"" << mu << " 0.005 0.0001\" mass=\"0\"/>\n";
  x << "</body>\n</worldbody>\n<actuator>\n";
  for (const auto& a : actuators) x << a << "\n";
  x << "</actuator>\n</mujoco>\n";
  s.xml = x.str();
  return s;
}

struct MujocoRun {
  double rtf = 0.0;
  bool fell = false;
  double max_posture_error_rad = 0.0;
};

MujocoRun run_mujoco(const models::RobotModel& r, const models::RobotProfile& prof, const models::Scenario& sc, double dt_s,
                     const char* integrator, double duration_s) {
  const Scene scene = matched_scene(r, prof, sc, dt_s, integrator);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "scene.xml", static_cast<int>(scene.xml.size()));
  std::copy(scene.xml.begin(), scene.xml.end(), static_cast<char*>(vfs.filedata[vfs.nfile - 1]));
  char error[1000] = "";
  mjModel* m = mj_loadXML("scene.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!m) {
    std::fprintf(stderr, "bench_mujoco: the matched scene does not compile: %s\n", error);
    std::exit(1);
  }
  mjData* d = mj_makeData(m);
  // The nominal posture, held by the servos' references.
  std::vector<std::pair<int, double>> hinge;  // (qpos address, nominal)
  for (int a = 0; a < m->nu; ++a) {
    const int j = m->actuator_trnid[2 * a];
    const double q = prof.nominal_rad(mj_id2name(m, mjOBJ_JOINT, j));
    d->ctrl[a] = q;
    d->qpos[m->jnt_qposadr[j]] = q;
    hinge.emplace_back(m->jnt_qposadr[j], q);
  }
  mj_forward(m, d);
  const double z0 = d->qpos[2];
  MujocoRun out;
  const long steps = static_cast<long>(std::llround(duration_s / dt_s));
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    // Gravity (and velocity-product) feed-forward on every servoed joint, as Pivotal's
    // servos add it (sim/src/world.cpp, JointServo).
    for (int a = 0; a < m->nu; ++a) {
      const int dof = m->jnt_dofadr[m->actuator_trnid[2 * a]];
      d->qfrc_applied[dof] = d->qfrc_bias[dof];
    }
    mj_step(m, d);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.rtf = duration_s / wall;
  out.fell = d->qpos[2] < z0 - kFallSink_m || !std::isfinite(d->qpos[2]);
  for (const auto& [adr, q] : hinge) out.max_posture_error_rad = std::max(out.max_posture_error_rad, std::abs(d->qpos[adr] - q));
  mj_deleteData(d);
  mj_deleteModel(m);
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const models::Scenario sc = models::paper_scenario();
  // The same task on the high-gain plant (joints on prescribed motion) with its default
  // integrator, dopri5 on the reduced equations.
  models::Scenario hg = sc;
  hg.simulation.plant = models::PlantKind::HighGain;
  hg.simulation.integrator = models::IntegratorKind::DormandPrince;
  const models::RobotModel& robot = models::builtin_robot();
  const models::RobotProfile& prof = models::builtin_robot_profile();
  std::vector<double> ours, ours_hg, mj;
  std::printf("MuJoCo %s, Euler 1 ms, standing; Pivotal simulate paper at accuracy %.0e: torque-servo (CVODE), high-gain (dopri5)\n",
              mj_versionString(), sc.simulation.accuracy);
  std::printf("round  torque-servo RTF  high-gain RTF  |  MuJoCo RTF  posture err (mrad)  fell  |  torque-servo / MuJoCo  high-gain / MuJoCo\n");
  const auto rtf = [](const sim::SimulationResult& r) { return r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0; };
  for (int k = 0; k < rounds; ++k) {
    sim::SimulationOptions o;
    o.task = sim::SimulationTask::Pivot;
    const sim::SimulationResult r = sim::simulate(sc, o);
    const MujocoRun m = run_mujoco(robot, prof, sc, 0.001, "Euler", r.sim_s);
    const sim::SimulationResult h = sim::simulate(hg, o);
    ours.push_back(rtf(r));
    ours_hg.push_back(rtf(h));
    mj.push_back(m.rtf);
    std::printf("%5d  %16.2f%s  %13.2f%s  |  %10.2f  %18.2f  %4s  |  %21.3f  %18.3f\n", k + 1, rtf(r), r.failed ? " (failed)" : "",
                rtf(h), h.failed ? " (failed)" : "", m.rtf, 1000 * m.max_posture_error_rad, m.fell ? "yes" : "no", rtf(r) / m.rtf,
                rtf(h) / m.rtf);
  }
  std::printf("median: torque-servo RTF %.2f, high-gain RTF %.2f, MuJoCo RTF %.2f; torque-servo / MuJoCo %.3f, high-gain / MuJoCo %.3f\n",
              median(ours), median(ours_hg), median(mj), median(ours) / median(mj), median(ours_hg) / median(mj));
  return 0;
}
