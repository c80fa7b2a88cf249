#include "pivotal/models/scenario.h"

#include "pivotal/models/memory.h"

#include "pivotal/models/robot_profile.h"

#include <yaml-cpp/yaml.h>

#include "yaml_reader.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "pivotal/models/check_macros.h"
#include "pivotal/models/error.h"
#include "pivotal/models/io.h"
#include "pivotal/models/robot_model.h"

extern "C" const char pivotal_paper_yaml[];
extern "C" const char pivotal_paper_yaml_end[];

namespace pivotal::models {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Bounds that keep a plan finite; beyond them the input is a typo, not a scenario.
constexpr int kMaxCycles = 1000;
constexpr double kMaxStepDuration_s = 3600.0;
constexpr double kMaxAngle_deg = 360.0;
// Bounds on what sizes a run's work (issue 14): a humanoid's control loop runs at 10 Hz
// to 10 kHz (HRP-2's at 200 Hz); settling takes seconds, not minutes; a sequence of 600 s
// (60 times the paper's 10 s) is 120,000 control ticks at 5 ms, a trace of ~100 MB.
constexpr double kMinPeriod_s = 1e-4, kMaxPeriod_s = 0.1;
constexpr double kMaxSettle_s = 60.0;
// An axis shorter than this is "of zero length": its direction is noise.
constexpr double kMinAxisNorm = 1e-9;
// Physical ranges of the scene (issue 14: sizes of 1e-300 and 1e300 m, a box of 1e-320 kg,
// feet at 1e308 m were accepted). What a humanoid of 1-2 m can pivot: boxes, cabinets and
// drums of 1 cm to 5 m a side and 10 g to 1000 kg (the paper's 3 kg; HRP-2 weighs 58 kg);
// a scene within 100 m of the world origin; friction coefficients up to 3 (rubber on
// concrete is about 1; 3 is beyond any dry pair); a grip force up to 2000 N (HRP-2's arm
// gives about 100 N).
constexpr double kMinSide_m = 0.01, kMaxSide_m = 5.0;
constexpr double kMinObjectMass_kg = 0.01, kMaxObjectMass_kg = 1000.0;
constexpr double kMaxScene_m = 100.0;
constexpr double kMaxFriction = 3.0;
constexpr double kMaxGripForce_N = 2000.0;

using detail::describe;
using detail::fmt;

// Reads one YAML document into a Scenario, naming the file, line and key of every
// problem. Sections and keys it does not see keep the values already in the Scenario.
class Reader : public detail::YamlReader {
 public:
  Reader(std::string file, std::string base_dir, ScenarioLimits limits)
      : YamlReader(std::move(file)), base_dir_(std::move(base_dir)), limits_(limits) {}

  void read(const YAML::Node& root, Scenario& sc) {
    if (!root.IsMap()) fail(root, "", "expected a scenario mapping with 'version: 1', found " + describe(root));
    auto top = keys(root, "", {"version", "name", "robot", "object", "floor", "grasp", "pivot", "control",
                               "simulation", "validation"});
    if (!top.count("version")) fail(root, "version", "missing (expected 'version: 1' at the top)");
    if (integer(top["version"], "version", 1, 1000) != 1)
      fail(top["version"], "version", "unsupported version (expected 1)");
    if (top.count("name")) sc.name = text(top["name"], "name");
    if (top.count("robot")) robot(top["robot"], sc.robot);
    if (top.count("object")) object(top["object"], sc.object);
    if (top.count("floor")) {
      auto f = keys(top["floor"], "floor", {"friction"});
      if (f.count("friction"))
        sc.floor.friction = within(f["friction"], "floor.friction", 0.0, kMaxFriction, "", "a friction coefficient");
    }
    if (top.count("grasp")) grasp(top["grasp"], sc.grasp);
    if (top.count("pivot")) pivot(top["pivot"], sc.pivot);
    if (top.count("control")) {
      auto c = keys(top["control"], "control", {"period_s", "force_filter_samples", "balance"});
      if (c.count("period_s")) {
        const double T = positive(c["period_s"], "control.period_s", "period in seconds");
        if (T < kMinPeriod_s || T > kMaxPeriod_s)
          fail(c["period_s"], "control.period_s",
               "expected a control period from " + fmt(kMinPeriod_s) + " to " + fmt(kMaxPeriod_s) + " s, found " + fmt(T));
        sc.control.period_s = T;
      }
      if (c.count("force_filter_samples"))
        sc.control.force_filter_samples =
            static_cast<int>(integer(c["force_filter_samples"], "control.force_filter_samples", 1, 100000));
      if (c.count("balance")) sc.control.balance = boolean(c["balance"], "control.balance");
    }
    if (top.count("validation")) {
      auto v = keys(top["validation"], "validation", {"reference"});
      if (v.count("reference")) {
        const std::string r = text(v["reference"], "validation.reference");
        std::filesystem::path p(r);
        if (r != "paper-figures" && p.is_relative()) p = std::filesystem::path(base_dir_) / p;
        sc.validation_reference = r == "paper-figures" ? r : p.string();
      }
    }
    if (top.count("simulation")) {
      auto s = keys(top["simulation"], "simulation", {"settle_s", "accuracy", "integrator", "plant", "max_steps_per_period", "contact", "sensor_noise"});
      if (s.count("settle_s"))
      {
        sc.simulation.settle_s = non_negative(s["settle_s"], "simulation.settle_s", "time in seconds");
        if (sc.simulation.settle_s > kMaxSettle_s)
          fail(s["settle_s"], "simulation.settle_s",
               "expected at most " + fmt(kMaxSettle_s) + " s of settling, found " + fmt(sc.simulation.settle_s));
      }
      if (s.count("accuracy")) {
        const double a = positive(s["accuracy"], "simulation.accuracy", "relative accuracy");
        if (a >= 1.0) fail(s["accuracy"], "simulation.accuracy", "expected a relative accuracy below 1, found " + fmt(a));
        sc.simulation.accuracy = a;
      }
      if (s.count("integrator")) {
        const std::string k = text(s["integrator"], "simulation.integrator");
        if (k == "cvode") sc.simulation.integrator = IntegratorKind::Cvode;
        else if (k == "cpodes") sc.simulation.integrator = IntegratorKind::CPodes;
        else if (k == "rk-merson") sc.simulation.integrator = IntegratorKind::RungeKuttaMerson;
        else if (k == "semi-explicit-euler2") sc.simulation.integrator = IntegratorKind::SemiExplicitEuler2;
        else if (k == "rk3") sc.simulation.integrator = IntegratorKind::RungeKutta3;
        else if (k == "dopri5") sc.simulation.integrator = IntegratorKind::DormandPrince;
        else fail(s["integrator"], "simulation.integrator",
                  "expected cvode, cpodes, rk-merson, semi-explicit-euler2, rk3 or dopri5, found '" + k + "'");
      }
      if (s.count("plant")) {
        const std::string k = text(s["plant"], "simulation.plant");
        if (k == "torque-servo") sc.simulation.plant = PlantKind::TorqueServo;
        else if (k == "high-gain") sc.simulation.plant = PlantKind::HighGain;
        else fail(s["plant"], "simulation.plant", "expected torque-servo or high-gain, found '" + k + "'");
      }
      // The high-gain plant's joints follow prescribed motion, which dopri5 (its reduced
      // equations) and Simbody's own integrators keep and our CVODE path does not: its
      // default is dopri5, explicit (no stiff joint modes are left to need an implicit
      // method) and about 3x faster than Simbody's rk-merson on the paper task, which it
      // agrees with (sim/README.md "Plants"); cvode is refused rather than silently wrong,
      // and dopri5 on the torque-servo plant, whose joints are dynamic.
      if (sc.simulation.plant == PlantKind::HighGain) {
        if (!s.count("integrator")) sc.simulation.integrator = IntegratorKind::DormandPrince;
        else if (sc.simulation.integrator == IntegratorKind::Cvode)
          fail(s["integrator"], "simulation.integrator",
               "the high-gain plant (simulation.plant: high-gain) prescribes the joints' motion, which the cvode path does "
               "not integrate: expected " + std::string(kHighGainIntegrators) + ", found 'cvode'");
      } else if (sc.simulation.integrator == IntegratorKind::DormandPrince) {
        fail(s["integrator"], "simulation.integrator",
             "dopri5 integrates the high-gain plant's reduced equations (simulation.plant: high-gain), not the "
             "torque-servo plant's dynamic joints: expected cvode, cpodes, rk-merson, semi-explicit-euler2 or rk3, "
             "found 'dopri5'");
      }
      if (s.count("max_steps_per_period"))
        sc.simulation.max_steps_per_period =
            integer(s["max_steps_per_period"], "simulation.max_steps_per_period", 1, 1000000000L);
      if (s.count("contact")) {
        auto c = keys(s["contact"], "simulation.contact", {"sole_floor", "box_floor", "hand_box"});
        for (const auto& [name, m] : {std::pair<const char*, ContactMaterial*>{"sole_floor", &sc.simulation.sole_floor},
                                      {"box_floor", &sc.simulation.box_floor},
                                      {"hand_box", &sc.simulation.hand_box}})
          if (c.count(name)) material(c[name], std::string("simulation.contact.") + name, *m);
      }
      if (s.count("sensor_noise")) {
        auto nz = keys(s["sensor_noise"], "simulation.sensor_noise", {"wrist_force_N", "seed"});
        if (nz.count("wrist_force_N"))
          sc.simulation.wrist_force_noise_N =
              non_negative(nz["wrist_force_N"], "simulation.sensor_noise.wrist_force_N", "standard deviation in N");
        if (nz.count("seed"))
          sc.simulation.noise_seed = static_cast<unsigned>(integer(nz["seed"], "simulation.sensor_noise.seed", 0, 4294967295L));
      }
    }
    cross_check(root, sc);
  }

  const std::map<std::string, int>& lines() const { return lines_; }

  int line(const std::string& key) const {
    auto it = lines_.find(key);
    return it == lines_.end() ? 0 : it->second;
  }

 private:
  void material(const YAML::Node& n, const std::string& key, ContactMaterial& m) {
    auto k = keys(n, key, {"stiffness_N_per_m1_5", "dissipation_s_per_m", "tangential_stiffness_N_per_m",
                           "tangential_damping_Ns_per_m"});
    if (k.count("stiffness_N_per_m1_5"))
      m.stiffness_N_per_m1_5 = positive(k["stiffness_N_per_m1_5"], key + ".stiffness_N_per_m1_5", "stiffness");
    if (k.count("dissipation_s_per_m"))
      m.dissipation_s_per_m = non_negative(k["dissipation_s_per_m"], key + ".dissipation_s_per_m", "dissipation");
    if (k.count("tangential_stiffness_N_per_m"))
      m.tangential_stiffness_N_per_m =
          positive(k["tangential_stiffness_N_per_m"], key + ".tangential_stiffness_N_per_m", "stiffness");
    if (k.count("tangential_damping_Ns_per_m"))
      m.tangential_damping_Ns_per_m =
          non_negative(k["tangential_damping_Ns_per_m"], key + ".tangential_damping_Ns_per_m", "damping");
  }

  void robot(const YAML::Node& n, RobotDescription& r) {
    auto k = keys(n, "robot", {"model", "mass_kg", "sole_m"});
    if (k.count("model")) {
      const std::string m = text(k["model"], "robot.model");
      if (m == "hrp2-like") {
        r = RobotDescription{};
        r.model = m;
        robot_figures(builtin_robot(), r);
      } else {
        std::filesystem::path p(m);
        if (p.is_relative()) p = std::filesystem::path(base_dir_) / p;
        std::error_code ec;
        if (p.extension() != ".urdf" || !std::filesystem::is_regular_file(p, ec))
          fail(k["model"], "robot.model",
               "expected the built-in model 'hrp2-like' or the path of an existing .urdf file, found '" + m + "'");
        r.model = m;
        // The URDF and its profile, read and checked now (exit 2 before anything runs) and
        // kept for every stage; a missing profile is the default with a warning, given where
        // the profile is used (the simulation).
        r.use_urdf(p.lexically_normal().string());
        robot_figures(r.robot_model(), r);
      }
    }
    if (k.count("mass_kg")) r.mass_kg = positive(k["mass_kg"], "robot.mass_kg", "mass in kilograms");
    if (k.count("sole_m")) {
      const auto s = vector<2>(k["sole_m"], "robot.sole_m");
      if (!(s.minCoeff() > 0.0))
        fail(k["sole_m"], "robot.sole_m", "expected a positive sole length and width in metres");
      r.sole_m = s;
    }
  }

  // The figures a scenario takes from the robot model (its overrides come after).
  static void robot_figures(const RobotModel& m, RobotDescription& r) {
    r.mass_kg = m.mass_kg;
    r.height_m = m.height_m;
    r.sole_m = m.sole_size_m;
    const auto X = m.zero_pose_X_RL();
    r.stance_width_m = std::abs(X[static_cast<std::size_t>(m.l_sole)].translation().y() -
                                X[static_cast<std::size_t>(m.r_sole)].translation().y());
  }

  void object(const YAML::Node& n, BoxObject& o) {
    auto k = keys(n, "object", {"shape", "size_m", "mass_kg", "com_m", "pose"});
    if (k.count("shape")) {
      const std::string s = text(k["shape"], "object.shape");
      if (s != "box") fail(k["shape"], "object.shape", "unsupported shape '" + s + "' (expected box)");
    }
    if (k.count("size_m")) {
      const auto s = vector<3>(k["size_m"], "object.size_m");
      if (!(s.minCoeff() > 0.0))
        fail(k["size_m"], "object.size_m", "expected a positive depth, width and height in metres, found [" +
                                               fmt(s[0]) + ", " + fmt(s[1]) + ", " + fmt(s[2]) + "]");
      if (!(s.minCoeff() >= kMinSide_m && s.maxCoeff() <= kMaxSide_m))
        fail(k["size_m"], "object.size_m", "expected each side " + fmt(kMinSide_m) + " to " + fmt(kMaxSide_m) +
                                               " m (an object a humanoid pivots), found [" + fmt(s[0]) + ", " + fmt(s[1]) +
                                               ", " + fmt(s[2]) + "]");
      o.size_m = s;
    }
    if (k.count("mass_kg"))
      o.mass_kg = within(k["mass_kg"], "object.mass_kg", kMinObjectMass_kg, kMaxObjectMass_kg, "kg",
                         "an object a humanoid pivots");
    if (k.count("com_m")) o.p_OOcm_O = vector<3>(k["com_m"], "object.com_m");
    if (k.count("pose")) {
      auto p = keys(k["pose"], "object.pose", {"x_m", "y_m", "yaw_deg"});
      if (p.count("x_m")) o.pose.x_m = within(p["x_m"], "object.pose.x_m", -kMaxScene_m, kMaxScene_m, "m", "the scene's extent");
      if (p.count("y_m")) o.pose.y_m = within(p["y_m"], "object.pose.y_m", -kMaxScene_m, kMaxScene_m, "m", "the scene's extent");
      if (p.count("yaw_deg")) o.pose.yaw_rad = number(p["yaw_deg"], "object.pose.yaw_deg") * kDegToRad;
    }
  }

  void grasp(const YAML::Node& n, GraspDescription& g) {
    auto k = keys(n, "grasp", {"height_m", "impedance", "friction"});
    if (k.count("height_m")) g.height_m = positive(k["height_m"], "grasp.height_m", "height in metres");
    if (k.count("friction")) g.friction = within(k["friction"], "grasp.friction", 0.0, kMaxFriction, "", "a friction coefficient");
    if (k.count("impedance")) {
      auto i = keys(k["impedance"], "grasp.impedance", {"hand", "mass_kg", "damping_Ns_per_m", "force_N", "both_hands"});
      if (i.count("both_hands")) g.impedance.both_hands = boolean(i["both_hands"], "grasp.impedance.both_hands");
      if (i.count("hand")) {
        const std::string h = text(i["hand"], "grasp.impedance.hand");
        if (h == "right") g.impedance.hand = Hand::Right;
        else if (h == "left") g.impedance.hand = Hand::Left;
        else fail(i["hand"], "grasp.impedance.hand", "expected right or left, found '" + h + "'");
      }
      if (i.count("mass_kg"))
        g.impedance.mass_kg = positive(i["mass_kg"], "grasp.impedance.mass_kg", "mass in kilograms");
      if (i.count("damping_Ns_per_m"))
        g.impedance.damping_Ns_per_m =
            non_negative(i["damping_Ns_per_m"], "grasp.impedance.damping_Ns_per_m", "damping in N s/m");
      if (i.count("force_N")) {
        g.impedance.force_N = positive(i["force_N"], "grasp.impedance.force_N", "force in newtons");
        if (g.impedance.force_N > kMaxGripForce_N)
          fail(i["force_N"], "grasp.impedance.force_N", "expected at most " + fmt(kMaxGripForce_N) +
                                                            " N (a humanoid's grip), found " + fmt(g.impedance.force_N));
      }
    }
  }

  Vertex vertex(const YAML::Node& n, const std::string& key) {
    const std::string v = text(n, key);
    if (v == "near-right") return Vertex::NearRight;
    if (v == "near-left") return Vertex::NearLeft;
    if (v == "far-right") return Vertex::FarRight;
    if (v == "far-left") return Vertex::FarLeft;
    fail(n, key, "unknown vertex '" + v + "' (expected near-right, near-left, far-right or far-left)");
  }

  void pivot(const YAML::Node& n, PivotSequence& p) {
    auto k = keys(n, "pivot", {"steps", "cycles", "step_threshold_m", "stepping"});
    if (k.count("stepping")) p.stepping = boolean(k["stepping"], "pivot.stepping");
    if (k.count("cycles")) p.cycles = static_cast<int>(integer(k["cycles"], "pivot.cycles", 1, kMaxCycles));
    if (k.count("step_threshold_m"))
      p.step_threshold_m = positive(k["step_threshold_m"], "pivot.step_threshold_m", "distance in metres");
    if (!k.count("steps")) return;
    const YAML::Node& list = k["steps"];
    if (!list.IsSequence() || list.size() == 0)
      fail(list, "pivot.steps", "expected a non-empty list of steps, found " + describe(list));
    std::vector<PivotStep> steps;
    bool seen_incline = false;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "pivot.steps[" + std::to_string(i + 1) + "]";
      const YAML::Node& s = list[i];
      auto f = keys(s, key, {"type", "vertex", "axis", "angle_deg", "duration_s"});
      PivotStep st;
      st.line = line_of(s);
      for (const char* req : {"type", "vertex", "angle_deg", "duration_s"})
        if (!f.count(req)) fail(s, key + "." + req, "missing (every step needs type, vertex, angle_deg, duration_s)");
      const std::string type = text(f["type"], key + ".type");
      if (type == "incline") st.type = StepType::Incline;
      else if (type == "rotate") st.type = StepType::Rotate;
      else if (type == "incline_back") st.type = StepType::InclineBack;
      else fail(f["type"], key + ".type", "unknown step type '" + type + "' (expected incline, rotate or incline_back)");
      st.vertex = vertex(f["vertex"], key + ".vertex");
      if (f.count("axis")) {
        if (st.type == StepType::InclineBack)
          fail(f["axis"], key + ".axis",
               "incline_back takes its axis from the last incline, turned by the rotations since (remove 'axis')");
        st.axis_W = vector<3>(f["axis"], key + ".axis");
        // Its length is free: the planner scales it by its largest component before it
        // squares it ([3e200, -1e200, 0] overflowed the norm to a zero axis).
        if (!(st.axis_W.cwiseAbs().maxCoeff() >= kMinAxisNorm))
          fail(f["axis"], key + ".axis", "axis of zero length (expected a direction)");
      } else if (st.type == StepType::Incline) {
        fail(s, key + ".axis", "missing (an incline needs its axis, world frame)");
      } else {
        st.axis_W = Eigen::Vector3d::UnitZ();
      }
      const double a = number(f["angle_deg"], key + ".angle_deg");
      if (std::abs(a) > kMaxAngle_deg)
        fail(f["angle_deg"], key + ".angle_deg", "expected an angle within +-360 degrees, found " + fmt(a));
      st.angle_rad = a * kDegToRad;
      st.duration_s = positive(f["duration_s"], key + ".duration_s", "duration in seconds");
      if (st.duration_s > kMaxStepDuration_s)
        fail(f["duration_s"], key + ".duration_s", "expected at most 3600 s, found " + fmt(st.duration_s));
      if (st.type == StepType::InclineBack && !seen_incline)
        fail(s, key, "incline_back with no incline before it (expected an incline earlier in the list)");
      seen_incline = seen_incline || st.type == StepType::Incline;
      steps.push_back(st);
    }
    p.steps = std::move(steps);
  }

  // Relations between keys, checked on the merged scenario; the message names the
  // user's key when the user wrote it.
  void cross_check(const YAML::Node& root, const Scenario& sc) {
    const auto at = [&](std::initializer_list<const char*> ks, const std::string& problem) {
      for (const char* k : ks)
        if (int l = line(k)) throw InputError(file_, l, 0, "'" + std::string(k) + "': " + problem);
      throw InputError(file_, line_of(root), 0, problem);
    };
    const double sequence_s = sequence_duration_s(sc);
    if (sequence_s > limits_.max_sequence_s)
      at({"pivot.cycles", "pivot.steps"}, "the sequence lasts " + fmt(sequence_s) +
                                              " s (the cycles times the steps' durations; expected at most " +
                                              fmt(limits_.max_sequence_s) + " s, or --max-sim-s to allow more)");
    const auto& o = sc.object;
    const Eigen::Vector3d half(o.size_m[0] / 2, o.size_m[1] / 2, o.size_m[2]);
    const auto& c = o.p_OOcm_O;
    if (std::abs(c[0]) > half[0] || std::abs(c[1]) > half[1] || c[2] < 0.0 || c[2] > half[2])
      at({"object.com_m", "object.size_m"},
         "centre of mass [" + fmt(c[0]) + ", " + fmt(c[1]) + ", " + fmt(c[2]) +
             "] m lies outside the box (expected |x| <= depth/2, |y| <= width/2, 0 <= z <= height)");
    if (sc.grasp.height_m > o.size_m[2])
      at({"grasp.height_m", "object.size_m"}, "grasp height " + fmt(sc.grasp.height_m) +
                                                  " m is above the object's height " + fmt(o.size_m[2]) +
                                                  " m (expected a contact point on the side faces)");
  }

  std::string base_dir_;
  ScenarioLimits limits_;
};

Scenario parse_over(const Scenario& base, std::string_view yaml_text, const std::string& source,
                    const std::string& base_dir, const ScenarioLimits& limits) {
  Scenario sc = base;
  const YAML::Node root = detail::load_yaml(yaml_text, source);
  Reader r(source, base_dir, limits);
  r.read(root, sc);
  sc.source = source;
  sc.key_lines = r.lines();
  if (!r.line("name")) sc.name = std::filesystem::path(source).stem().string();
  return sc;
}

}  // namespace

std::string_view to_string(Vertex v) {
  switch (v) {
    case Vertex::NearRight: return "near-right";
    case Vertex::NearLeft: return "near-left";
    case Vertex::FarRight: return "far-right";
    case Vertex::FarLeft: return "far-left";
  }
  return "?";
}

std::string_view to_string(Hand h) { return h == Hand::Right ? "right" : "left"; }

std::string_view to_string(StepType t) {
  switch (t) {
    case StepType::Incline: return "incline";
    case StepType::Rotate: return "rotate";
    case StepType::InclineBack: return "incline_back";
  }
  return "?";
}

std::string_view paper_scenario_yaml() {
  return {pivotal_paper_yaml, static_cast<std::size_t>(pivotal_paper_yaml_end - pivotal_paper_yaml)};
}

const Scenario& paper_scenario() {
  static const Scenario paper = [] {
    // The robot's figures come from its model (models/robots/hrp2_like.urdf).
    Scenario s = parse_over(Scenario{}, paper_scenario_yaml(), "paper", ".", {});
    s.name = "paper";
    return s;
  }();
  return paper;
}

Scenario parse_scenario(std::string_view yaml_text, const std::string& source, const std::string& base_dir,
                        const ScenarioLimits& limits) {
  return parse_over(paper_scenario(), yaml_text, source, base_dir, limits);
}

Scenario load_scenario(const std::string& name_or_path, const ScenarioLimits& limits) {
  if (name_or_path == "paper") return paper_scenario();
  const std::filesystem::path p(name_or_path);
  std::error_code ec;
  if (!std::filesystem::exists(p, ec))
    throw InputError(name_or_path, 0, 0, "no such file (expected a scenario YAML file or the built-in name 'paper')");
  const std::string text = read_text_file(p);
  return parse_scenario(text, name_or_path, p.parent_path().empty() ? "." : p.parent_path().string(), limits);
}

Eigen::Vector3d corner_centre_O(const BoxObject& box, int sx, int sy, bool top) {
  const double r = box.corner_radius_m;
  return {sx * (box.size_m[0] / 2 - r), sy * (box.size_m[1] / 2 - r), top ? box.size_m[2] - r : r};
}

bool on_vertex_alone(const BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO, Vertex v, double lifted_m) {
  const double z_v = (p_WO + R_WO * vertex_position_O(box, v)).z();
  for (int q = 0; q < 4; ++q) {
    const auto vq = static_cast<Vertex>(q);
    if (vq != v && (p_WO + R_WO * vertex_position_O(box, vq)).z() - z_v <= lifted_m) return false;
  }
  return true;
}

Eigen::Vector3d vertex_position_O(const BoxObject& box, Vertex v) {
  const double hx = box.size_m[0] / 2, hy = box.size_m[1] / 2;
  switch (v) {
    case Vertex::NearRight: return {-hx, -hy, 0.0};
    case Vertex::NearLeft: return {-hx, hy, 0.0};
    case Vertex::FarRight: return {hx, -hy, 0.0};
    case Vertex::FarLeft: return {hx, hy, 0.0};
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace pivotal::models

namespace pivotal::models {

namespace {
std::string value_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

// Per key, honoured or not, and why. Every simulation key is in the loop now: the
// impedance grip (eq. 1: grasp.impedance.*), the hand-force balance (control.balance) and
// the stepping (pivot.stepping, step_threshold_m). A key built later whose behaviour the
// simulation does not have yet goes here: listed in summary.json "ignored_inputs" and warned
// on stderr, and the run goes on (a run with another value is still the run a user wants to
// see). The paper's values are never listed.
std::vector<IgnoredInput> simulation_ignored_inputs(const Scenario&) { return {}; }

// Refused, not ignored: the robot's mass and sole overrides describe a robot whose log is
// analysed; the simulated robot is its URDF. Ignoring them would let margins judge the
// simulated trace with a mass or soles the simulation did not have: a plausible-looking
// wrong verdict.
double sequence_duration_s(const Scenario& sc) {
  double s = 0.0;
  for (const PivotStep& st : sc.pivot.steps) s += st.duration_s;
  return s * sc.pivot.cycles;
}

const RobotModel& RobotDescription::robot_model() const {
  PIVOTAL_DEMAND_MSG(robot_ || urdf_path.empty(), "a URDF robot is read by use_urdf (or the scenario loader)");
  return robot_ ? *robot_ : builtin_robot();
}

const RobotProfile& RobotDescription::robot_profile() const {
  PIVOTAL_DEMAND_MSG(profile_ || urdf_path.empty(), "a URDF robot is read by use_urdf (or the scenario loader)");
  return profile_ ? *profile_ : builtin_robot_profile();
}

void RobotDescription::use_urdf(const std::string& path) {
  auto robot = std::make_shared<const RobotModel>(load_robot_urdf(path));
  std::string warning;
  auto profile = std::make_shared<const RobotProfile>(resolve_robot_profile(path, *robot, warning));
  urdf_path = path;
  robot_ = std::move(robot);
  profile_ = std::move(profile);
  profile_warning_ = std::move(warning);
}

void check_run_budget(const Scenario& sc, double timeline_s, double max_ticks, bool names_cycles) {
  const double ticks = std::ceil(timeline_s / sc.control.period_s);
  const double budget = max_ticks > 0 ? max_ticks : simulation_tick_budget();
  if (!(ticks > budget)) return;
  const auto it = names_cycles ? sc.key_lines.find("pivot.cycles") : sc.key_lines.end();
  std::ostringstream m;
  m << (names_cycles ? "'pivot.cycles': the task's timeline" : "the run") << " lasts " << timeline_s << " s, " << ticks
    << " control ticks, about " << simulation_bytes(ticks) / 1e9 << " GB (expected at most " << budget
    << (max_ticks > 0 ? " ticks, the run's budget" : " ticks, half this machine's memory")
    << ": fewer cycles, shorter steps or a longer control.period_s)";
  throw InputError(sc.source, it == sc.key_lines.end() ? 0 : it->second, 0, m.str());
}

void check_simulation_inputs(const Scenario& sc) {
  const auto refuse = [&](const char* key, const std::string& found) {
    const auto it = sc.key_lines.find(key);
    throw InputError(sc.source, it == sc.key_lines.end() ? 0 : it->second, 0,
                     std::string("'") + key + "': the simulation's robot is its URDF, found an override " + found +
                         " (expected no override when simulating; it is for analysing a log of another robot)");
  };
  // The simulated robot steps by D: a step longer than its legs allow is not a run.
  if (sc.pivot.stepping && sc.pivot.step_threshold_m > kMaxStepLength_m) {
    const auto it = sc.key_lines.find("pivot.step_threshold_m");
    throw InputError(sc.source, it == sc.key_lines.end() ? 0 : it->second, 0,
                     "'pivot.step_threshold_m': the simulated robot steps by D, found " + value_text(sc.pivot.step_threshold_m) +
                         " m (expected at most " + value_text(kMaxStepLength_m) + " m, or pivot.stepping: false)");
  }
  // The memory the run will need, against the machine's (a sequence raised by --max-sim-s
  // may need more than there is: 1000 cycles of 3600 s steps ended in bad_alloc after 3 GB).
  // Stepping's pauses made 75 s of a 30 s sequence: an estimate here; the simulator checks
  // the task's own timeline once it is built (sim::simulate).
  {
    constexpr double kStandUp_s = 5.0, kSteppingStretch = 2.5;
    const double sequence_s = sequence_duration_s(sc) * (sc.pivot.stepping ? kSteppingStretch : 1.0);
    check_run_budget(sc, kStandUp_s + sc.simulation.settle_s + sequence_s);
  }
  const RobotModel& model = sc.robot.robot_model();
  if (sc.key_lines.count("robot.mass_kg") && sc.robot.mass_kg != model.mass_kg)
    refuse("robot.mass_kg", value_text(sc.robot.mass_kg) + " kg");
  if (sc.key_lines.count("robot.sole_m") && sc.robot.sole_m != model.sole_size_m)
    refuse("robot.sole_m", "[" + value_text(sc.robot.sole_m.x()) + ", " + value_text(sc.robot.sole_m.y()) + "] m");

  // The object clear of the robot as the simulation starts it (issue 14: a box at x_m 0,
  // inside the robot's body, simulated with every check passed): the robot's body (legs,
  // torso, head) in its profile's nominal posture, the soles about the origin, against the
  // box where the scenario puts it. The arms are left out: the simulation places them in
  // the ready posture, the palms 3 cm outside the faces, before it starts (a wide box's
  // near face may cross where the nominal posture holds the forearms).
  const RobotProfile& profile = sc.robot.robot_profile();
  OrientedBox box;
  const Eigen::Matrix3d R_WO = Eigen::AngleAxisd(sc.object.pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.R_WB = R_WO;
  box.half_m = sc.object.size_m / 2;
  box.centre_W = Eigen::Vector3d(sc.object.pose.x_m, sc.object.pose.y_m, 0.0) + R_WO * Eigen::Vector3d(0, 0, box.half_m.z());
  for (const RobotShape& shape : robot_boxes_W(model, profile.nominal_posture_rad))
    if (!shape.arm && boxes_overlap(shape.box_W, box)) {
      int line = 0;
      for (const char* k : {"object.pose.x_m", "object.pose.y_m", "object.pose", "object.size_m", "object"})
        if (const auto it = sc.key_lines.find(k); it != sc.key_lines.end()) {
          line = it->second;
          break;
        }
      throw InputError(sc.source, line, 0,
                       "'object.pose': the object at (" + value_text(sc.object.pose.x_m) + ", " + value_text(sc.object.pose.y_m) +
                           ") m overlaps the robot's link '" + shape.link +
                           "' as it stands (expected the object clear of the robot, in front of it: the paper's at x_m 0.45)");
    }
}

}  // namespace pivotal::models
