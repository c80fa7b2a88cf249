// The scenario: immutable descriptions of the robot, the object, the floor, the grasp,
// the pivot sequence and the control and simulation settings (SPEC.md, "Scenario
// file"). SI units and radians inside; the YAML speaks degrees where a person writes.
#pragma once

#include "pivotal/models/contact_model.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/robot_profile.h"

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pivotal::models {

/// Bottom-face vertices, named in the object frame O: near = -x, far = +x,
/// right = -y, left = +y. A vertex keeps its name as the object turns.
enum class Vertex { NearRight, NearLeft, FarRight, FarLeft };
std::string_view to_string(Vertex v);

enum class Hand { Right, Left };
std::string_view to_string(Hand h);

struct RobotDescription {
  std::string model;        // built-in name ("hrp2-like") or the URDF path as written
  std::string urdf_path;    // resolved path when `model` names a URDF file, else empty
  double mass_kg = 0.0;     // total mass M_R
  double height_m = 0.0;
  Eigen::Vector2d sole_m = Eigen::Vector2d::Zero();  // sole rectangle: length (x), width (y)
  double stance_width_m = 0.0;  // lateral distance between the sole centres when standing

  /// The robot itself, read once when the scenario is loaded: the built-in model and its
  /// profile for an empty urdf_path, else the URDF's and the profile beside it (or the
  /// default). Every stage reads these (the simulation, the load-time checks, the report's
  /// replay); none parses the URDF again.
  const RobotModel& robot_model() const;
  const RobotProfile& robot_profile() const;
  /// What to tell the user about the profile (a URDF without one: the default is used).
  const std::string& profile_warning() const { return profile_warning_; }
  /// Makes urdf_path this URDF, read now with its profile (the figures above stay as they
  /// are: the loader sets them from the model). Throws InputError as load_robot_urdf.
  void use_urdf(const std::string& urdf_path);

 private:
  // Immutable once read, shared by the copies of a scenario (the sweep's variations).
  std::shared_ptr<const RobotModel> robot_;
  std::shared_ptr<const RobotProfile> profile_;
  std::string profile_warning_;
};

struct ObjectPlacement {
  double x_m = 0.0;  // object-frame origin (bottom-face centre) on the floor, world
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct BoxObject {
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();     // depth (x_O), width (y_O), height (z_O)
  double mass_kg = 0.0;
  Eigen::Vector3d p_OOcm_O = Eigen::Vector3d::Zero();   // centre of mass in O
  ObjectPlacement pose;
  // Its corners are rounded: the simulation's contact spheres, inset by this radius so that
  // the corners touch (a cardboard or wooden box). The box touches the floor at a rounded
  // corner's centre projected down, which is what the simulated slip check follows (the
  // sharp corner itself turns about it by r sqrt(2) per radian of yaw: 0.7 mm in a 15 deg
  // rotation). Not a scenario key: the simulated box's (which must be above 0); 0 describes
  // a sharp-cornered truth to the analysis (a synthetic log of the plan's own motion).
  double corner_radius_m = 0.002;
};

/// The centre of a bottom (top false) or top corner's rounding in O, for the corner at
/// (sx hx, sy hy, 0 or h), sx and sy +-1: inset by corner_radius_m along each of the
/// corner's three faces. The simulation's corner spheres sit there, and the slip check
/// follows the bottom ones.
Eigen::Vector3d corner_centre_O(const BoxObject& box, int sx, int sy, bool top);

struct FloorDescription {
  double friction = 0.0;  // Coulomb coefficient, object-floor and sole-floor
};

struct ImpedanceGains {  // paper eq. (1): m x'' + c x' = f_d - f
  Hand hand = Hand::Right;  // the force-controlled hand; the other is position-controlled
  double mass_kg = 0.0;
  double damping_Ns_per_m = 0.0;
  double force_N = 0.0;     // desired grip force f_xd
  bool both_hands = false;  // both hands impedance-controlled (not the paper's; `hand` is then moot)
};

struct GraspDescription {
  double height_m = 0.0;  // contact height on the side faces, z_O
  ImpedanceGains impedance;
  double friction = 0.0;  // hand-object Coulomb coefficient
};

enum class StepType { Incline, Rotate, InclineBack };
std::string_view to_string(StepType t);

struct PivotStep {
  StepType type = StepType::Incline;
  Vertex vertex = Vertex::NearRight;
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();  // as written (not unit); unused by incline_back
  double angle_rad = 0.0;
  double duration_s = 0.0;
  int line = 0;  // where the step stands in its file, for messages
};

// The longest step the simulated robot takes (pivot.step_threshold_m with pivot.stepping):
// HRP-2's legs reach about 0.3 m per step; the scenario refuses a longer D at load and the
// stepping controller refuses a longer step length (control/pivot_task.cpp): one figure.
inline constexpr double kMaxStepLength_m = 0.3;

struct PivotSequence {
  std::vector<PivotStep> steps;
  int cycles = 1;
  double step_threshold_m = 0.0;  // D
  bool stepping = true;           // the simulated robot steps by D at the plan's robot steps
};

struct ControlSettings {
  double period_s = 0.0;
  int force_filter_samples = 1;
  bool balance = true;
};

// DormandPrince: the high-gain plant's own (sim/README.md "Plants"): Dormand-Prince 5(4) on
// its reduced equations (the base and the object; the joints prescribed), evaluated without
// Simbody's realisation; not for the torque-servo plant, whose joints are dynamic.
enum class IntegratorKind { CPodes, RungeKuttaMerson, Cvode, SemiExplicitEuler2, RungeKutta3, DormandPrince };
std::string_view to_string(IntegratorKind k);

// What the robot's joints are in the simulation (sim/README.md "Plants"):
// TorqueServo: each joint driven by its position servo's torque (stiff PD with gravity
//   feed-forward, saturated at the URDF's effort limit): the joints give under load.
// HighGain: each joint follows the servo's reference exactly (prescribed motion, as
//   OpenHRP and Choreonoid simulate position-controlled robots): only the base, the
//   object and the contacts are dynamic; no joint compliance, no effort limit (the
//   torques the motion needs are reported and checked against the limits instead).
enum class PlantKind { TorqueServo, HighGain };
std::string_view to_string(PlantKind k);
// The integrators that integrate the high-gain plant's prescribed motion (all but cvode),
// as the messages that refuse cvode for it name them.
inline constexpr std::string_view kHighGainIntegrators = "dopri5, semi-explicit-euler2, rk3, rk-merson or cpodes";

struct SimulationSettings {
  double settle_s = 0.0;
  double accuracy = 0.0;
  IntegratorKind integrator = IntegratorKind::Cvode;  // a scenario file's high-gain plant: dopri5 unless it sets one; simulate() refuses cvode with it, and dopri5 on the torque-servo plant
  PlantKind plant = PlantKind::TorqueServo;
  long max_steps_per_period = 20000;  // the integrator gives up (exit 3) beyond this many steps in one control period
  // Contact materials (models/contact.md argues the defaults); their friction coefficients
  // are floor.friction (soles and box on the floor) and grasp.friction (palms on the box).
  ContactMaterial sole_floor, box_floor, hand_box;
  // Sensor noise: Gaussian, independent per sample and axis, on the wrist force readings
  // (the rh_f*, lh_f* columns; the true forces go to rh_true_f*, lh_true_f*). 0: none.
  double wrist_force_noise_N = 0.0;
  unsigned noise_seed = 1;
};

struct Scenario {
  std::string name;
  std::string source;  // file path, or "paper" (built in)
  RobotDescription robot;
  BoxObject object;
  FloorDescription floor;
  GraspDescription grasp;
  PivotSequence pivot;
  ControlSettings control;
  SimulationSettings simulation;
  // What `pivotal run` validates the simulated trace against (models/reference.h): the
  // paper's figures unless the file's `validation: {reference: PATH}` names another
  // (a path relative to the scenario file's folder).
  std::string validation_reference = "paper-figures";
  std::map<std::string, int> key_lines;  // the keys the file set ("grasp.impedance.hand"), and their lines
};

/// A scenario key set to a value whose behaviour is not built yet: listed in
/// summary.json "ignored_inputs" and warned on stderr (scenario.cpp argues each key).
struct IgnoredInput {
  std::string key;
  std::string file;
  int line = 0;
  std::string value;
  std::string why;
};

/// The keys a simulation (simulate, run) does not honour yet, where set to a value other
/// than the paper's.
std::vector<IgnoredInput> simulation_ignored_inputs(const Scenario& scenario);

/// Throws InputError (file, line, key) for a key a simulation refuses: the robot's mass or
/// sole overrides.
void check_simulation_inputs(const Scenario& scenario);
/// The pivot sequence's planned length: the cycles times the steps' durations (s), before
/// the stepping pauses the controller adds.
double sequence_duration_s(const Scenario& scenario);

/// The one check of a run's memory budget (models/memory.h: 4 kB per control tick above a
/// 64 MB base, at most `max_ticks` ticks; 0: half this machine's memory): a timeline of
/// `timeline_s` at the scenario's control period, ceil(timeline_s / period_s) ticks. Over
/// it, an InputError naming 'pivot.cycles' and its line when `names_cycles` (the pivot
/// task's length is the scenario's) and the figures. Called with the estimated timeline at
/// load (check_simulation_inputs) and with the task's own by the simulator.
void check_run_budget(const Scenario& scenario, double timeline_s, double max_ticks = 0.0, bool names_cycles = true);

/// The built-in paper scenario (models/scenarios/paper.yaml, compiled in).
const Scenario& paper_scenario();
std::string_view paper_scenario_yaml();

/// The bounds a scenario is read with that a user may raise (`--max-sim-s`): the sequence
/// (cycles times the steps' durations) is at most 600 s by default, 120,000 control ticks
/// at 5 ms and a trace of about 100 MB; a user who means a longer one says so, up to a day.
struct ScenarioLimits {
  static constexpr double kDefaultMaxSequence_s = 600.0;
  static constexpr double kLargestMaxSequence_s = 86400.0;
  double max_sequence_s = kDefaultMaxSequence_s;
  bool raised() const { return max_sequence_s != kDefaultMaxSequence_s; }
};

/// "paper" or a path to a YAML file. Throws InputError (file, line, key, expectation).
Scenario load_scenario(const std::string& name_or_path, const ScenarioLimits& limits = {});

/// Parses YAML text over the paper defaults. `source` names the text in messages;
/// `base_dir` resolves relative paths in it (a robot URDF).
Scenario parse_scenario(std::string_view yaml_text, const std::string& source, const std::string& base_dir = ".",
                        const ScenarioLimits& limits = {});

/// Object-frame position of a bottom-face vertex.
Eigen::Vector3d vertex_position_O(const BoxObject& box, Vertex v);
/// Whether the box at pose (R_WO, p_WO) stands on bottom vertex v alone: every other bottom
/// vertex more than lifted_m above it.
bool on_vertex_alone(const BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO, Vertex v, double lifted_m);

}  // namespace pivotal::models
