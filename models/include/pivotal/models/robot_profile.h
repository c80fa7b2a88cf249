// What the controllers and the servos need to know about a robot beyond its URDF frames:
// the nominal posture (HRP-2's half-sitting), the servo gain groups. A profile is a YAML
// file next to the URDF (X.urdf -> X.profile.yaml; models/robots/hrp2_like.profile.yaml
// for the built-in model), validated against the URDF's joints on load. Immutable after
// loading; no Simbody types. A URDF without a profile gets default_robot_profile() and a
// warning, never a guess from joint names.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "pivotal/models/robot_model.h"

namespace pivotal::models {

struct ServoGains {
  double kp_Nm_per_rad = 0.0;
  double kd_Nms_per_rad = 0.0;
};

struct RobotProfile {
  std::string source;    // the profile's path, "built-in hrp2-like", or "default"
  bool is_default = false;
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
/// else the file robot_profile_path(urdf_path), else the default with `warning` set to
/// what to tell the user.
RobotProfile resolve_robot_profile(const std::string& urdf_path, const RobotModel& robot, std::string& warning);

}  // namespace pivotal::models
