// What the controllers and the servos need to know about a robot beyond its URDF frames:
// the nominal posture (HRP-2's half-sitting), the servo gain groups. A profile is a YAML
// file next to the URDF (X.urdf -> X.profile.yaml; models/robots/hrp2_like.profile.yaml
// for the built-in model), validated against the URDF's joints on load. Immutable after
// loading; no Simbody types. A URDF without a profile gets derive_robot_profile(): a
// posture and gains from its geometry and effort limits, never a guess from joint names,
// with a warning that names each assumption and what could not be derived.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "pivotal/models/robot_model.h"

namespace pivotal::models {

struct ServoGains {
  double kp_Nm_per_rad = 0.0;
  double kd_Nms_per_rad = 0.0;
};

struct RobotProfile {
  std::string source;    // the profile's path, "built-in hrp2-like", "derived from the URDF" or "default"
  bool is_default = false;  // no profile file: derived (or the documented default)
  std::map<std::string, double> nominal_posture_rad;  // by joint name; a joint not listed: 0
  double default_kp_Nm_per_rad = 0.0;                 // a joint in no gain group
  std::map<std::string, double> kp_Nm_per_rad;        // by joint name, from the groups
  double kd_per_kp_s = 0.0;                           // kd = kd_per_kp_s x kp for every joint

  double nominal_rad(const std::string& joint) const;
  ServoGains gains(const std::string& joint) const;
};

/// The documented default (models/robots/README.md, "Robot profiles"): every joint at 0
/// in the nominal posture, every servo at kp = 1e4 N m/rad, kd = 0.03 s x kp.
RobotProfile default_robot_profile();

// The derived profile (derive_robot_profile; models/robots/README.md, "The derived
// profile"). Its assumptions, each a named constant with its reason:
// The knee's flexion in the nominal posture: HRP-2's half-sitting bends it 50 deg (hip -26,
// knee 50, ankle -24). A straight knee is the leg's singular point: there the IK cannot
// lower or raise the waist (the hip's height has no first-order change) and its damped
// steps stall; measured on the paper task with the built-in URDF under no profile, straight
// legs let the box slide (vertex 1.07 mm, the floor at its cone 0.15 s) and 50 deg holds
// every check. The thigh and the shank then lean by alpha and beta with
// a sin(alpha) = b sin(beta) (the hip over the ankle, the sole flat).
inline constexpr double kDerivedKneeFlexion_rad = 0.8727;  // 50 deg
// The arms forward, as HRP-2's profile holds them for the paper task: the shoulder's first
// pitch joint 0.8 rad (46 deg) forward, the elbow 0.6 rad (34 deg) further, so that the
// hands start in front of the hips, towards where a box is grasped, with the elbows away
// from their straight singularity.
inline constexpr double kDerivedShoulderPitch_rad = 0.8;
inline constexpr double kDerivedElbowFlexion_rad = 0.6;
// A joint is a pitch joint when its axis is within 20 deg of the soles' lateral axis in
// the zero pose (an HRP-2 leg's are exact; 20 deg leaves room for a canted hip).
inline constexpr double kPitchAxisTolerance_rad = 0.349;
// Each servo's stiffness from its motor: kp = effort limit / kDerivedSaturationError_rad,
// the servo reaching its motor's limit at a 0.02 rad (1.1 deg) error: the largest load the
// motor is rated for deflects the joint by 1 deg, while the few-mrad tracking errors of a
// quasi-static task stay far from saturation. For the built-in URDF it gives 5e3-1.5e4
// N m/rad on the legs and trunk, 1.5e3-5e3 on the arms (the hand-set profile: 1e4, 5e3,
// 6e3) and 480-500 on the neck and fingers (100). Measured on the paper task with the
// derived posture: 0.02 rad holds every check; 0.01 (twice as stiff) moves the waist 34 mm
// against the 30 mm of the Fig. 10 comparison. A joint without an effort limit: 1e4.
inline constexpr double kDerivedSaturationError_rad = 0.02;

/// A profile for a robot without one, derived from its URDF alone: the legs (the revolute
/// joints between the root and one sole, not the other) bent at their knee when each has
/// exactly three pitch joints (hip, knee, ankle: the first, second and third from the
/// root), straight otherwise; each arm (the joints between the root and one palm, not the
/// other) forward at its first two pitch joints when it has them; every other joint at 0;
/// servo gains from the effort limits (above), kd = 0.03 s x kp (the default's). The sign
/// of each angle from the geometry: the rotation that moves the chain's end forward (the
/// soles' x axis) or back, never from a joint's name. A leg (an arm) that cannot be bent,
/// for its pitch joints or an angle outside its joint's limits, leaves both legs (both
/// arms) at 0: a posture bent on one side only is lopsided. `notes` gets one sentence per
/// assumption and per limb that could not be bent, with the reason.
RobotProfile derive_robot_profile(const RobotModel& robot, std::vector<std::string>& notes);

/// Parses a profile and checks it against `robot`: every joint it names must be one of
/// the robot's revolute joints, none may be in two gain groups. Throws InputError naming
/// `source`, the line and the joint.
RobotProfile parse_robot_profile(std::string_view yaml_text, const std::string& source, const RobotModel& robot);

/// The built-in model's profile (models/robots/hrp2_like.profile.yaml, compiled in).
const RobotProfile& builtin_robot_profile();

/// Where the profile of a URDF file is looked for: its path with `.urdf` replaced by
/// `.profile.yaml` (appended if it does not end in `.urdf`).
std::string robot_profile_path(const std::string& urdf_path);

/// The profile of the robot a scenario names: the built-in one for an empty urdf_path,
/// else the file robot_profile_path(urdf_path), else derive_robot_profile() with `warning`
/// set to what to tell the user: that there is no profile, and what was derived and assumed.
RobotProfile resolve_robot_profile(const std::string& urdf_path, const RobotModel& robot, std::string& warning);

}  // namespace pivotal::models
