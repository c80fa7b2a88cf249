#include "pivotal/models/robot_profile.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "pivotal/models/error.h"
#include "pivotal/models/io.h"
#include "yaml_reader.h"

extern "C" const char pivotal_hrp2_profile[];
extern "C" const char pivotal_hrp2_profile_end[];

namespace pivotal::models {

double RobotProfile::nominal_rad(const std::string& joint) const {
  const auto it = nominal_posture_rad.find(joint);
  return it == nominal_posture_rad.end() ? 0.0 : it->second;
}

ServoGains RobotProfile::gains(const std::string& joint) const {
  const auto it = kp_Nm_per_rad.find(joint);
  const double kp = it == kp_Nm_per_rad.end() ? default_kp_Nm_per_rad : it->second;
  return {kp, kd_per_kp_s * kp};
}

RobotProfile default_robot_profile() {
  RobotProfile p;
  p.source = "default";
  p.is_default = true;
  p.default_kp_Nm_per_rad = 1e4;
  p.kd_per_kp_s = 0.03;
  return p;
}

namespace {

class ProfileReader {
 public:
  ProfileReader(std::string source, const RobotModel& robot) : source_(std::move(source)) {
    for (int j : robot.actuated()) joints_.insert(robot.links[static_cast<std::size_t>(j)].joint);
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& problem) const {
    const auto m = at.Mark();
    throw InputError(source_, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, problem);
  }

  void only_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(map, "'" + path + "': expected a mapping");
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.Scalar();
      bool known = false;
      std::string list;
      for (const char* a : allowed) known = known || k == a, list += std::string(list.empty() ? "" : ", ") + a;
      if (!known) fail(it->first, "'" + path + (path.empty() ? "" : ".") + k + "': unknown key (expected one of: " + list + ")");
      if (!seen.insert(k).second) fail(it->first, "'" + k + "': appears twice");
    }
  }

  double number(const YAML::Node& n, const std::string& key, bool positive) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(n, "'" + key + "': expected a number");
    if (positive && !(v > 0.0)) fail(n, "'" + key + "': expected a positive number");
    return v;
  }

  const std::string& joint(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "'" + key + "': expected a joint name");
    const auto it = joints_.find(n.Scalar());
    if (it == joints_.end())
      fail(n, "'" + key + "': the robot has no revolute joint '" + n.Scalar() + "' (expected a joint of its URDF)");
    return *it;
  }

  RobotProfile read(std::string_view text) const {
    const YAML::Node root = detail::load_yaml(text, source_);
    only_keys(root, "", {"version", "nominal_posture_rad", "servo_gains"});
    if (!root["version"] || !root["version"].IsScalar() || root["version"].Scalar() != "1")
      fail(root["version"] ? root["version"] : root, "'version': expected 1");
    RobotProfile p;
    p.source = source_;
    if (const YAML::Node n = root["nominal_posture_rad"]) {
      if (!n.IsMap()) fail(n, "'nominal_posture_rad': expected a mapping of joint names to angles (rad)");
      for (auto it = n.begin(); it != n.end(); ++it) {
        const std::string& j = joint(it->first, "nominal_posture_rad");
        if (p.nominal_posture_rad.count(j)) fail(it->first, "'nominal_posture_rad." + j + "': appears twice");
        p.nominal_posture_rad[j] = number(it->second, "nominal_posture_rad." + j, false);
      }
    }
    const YAML::Node g = root["servo_gains"];
    if (!g) fail(root, "'servo_gains': missing (expected default_kp_Nm_per_rad, kd_per_kp_s and groups)");
    only_keys(g, "servo_gains", {"default_kp_Nm_per_rad", "kd_per_kp_s", "groups"});
    for (const char* k : {"default_kp_Nm_per_rad", "kd_per_kp_s"})
      if (!g[k]) fail(g, std::string("'servo_gains.") + k + "': missing");
    p.default_kp_Nm_per_rad = number(g["default_kp_Nm_per_rad"], "servo_gains.default_kp_Nm_per_rad", true);
    p.kd_per_kp_s = number(g["kd_per_kp_s"], "servo_gains.kd_per_kp_s", true);
    if (const YAML::Node groups = g["groups"]) {
      if (!groups.IsSequence()) fail(groups, "'servo_gains.groups': expected a list");
      for (const YAML::Node& grp : groups) {
        only_keys(grp, "servo_gains.groups[]", {"name", "kp_Nm_per_rad", "joints"});
        if (!grp["kp_Nm_per_rad"] || !grp["joints"]) fail(grp, "'servo_gains.groups[]': expected kp_Nm_per_rad and joints");
        const double kp = number(grp["kp_Nm_per_rad"], "servo_gains.groups[].kp_Nm_per_rad", true);
        if (!grp["joints"].IsSequence()) fail(grp["joints"], "'servo_gains.groups[].joints': expected a list of joint names");
        for (const YAML::Node& jn : grp["joints"]) {
          const std::string& j = joint(jn, "servo_gains.groups[].joints");
          if (p.kp_Nm_per_rad.count(j)) fail(jn, "'servo_gains.groups[].joints': joint '" + j + "' is in two groups");
          p.kp_Nm_per_rad[j] = kp;
        }
      }
    }
    return p;
  }

 private:
  std::string source_;
  std::set<std::string> joints_;
};

}  // namespace

RobotProfile parse_robot_profile(std::string_view yaml_text, const std::string& source, const RobotModel& robot) {
  return ProfileReader(source, robot).read(yaml_text);
}

const RobotProfile& builtin_robot_profile() {
  static const RobotProfile profile = [] {
    RobotProfile p = parse_robot_profile(std::string_view(pivotal_hrp2_profile, static_cast<std::size_t>(pivotal_hrp2_profile_end - pivotal_hrp2_profile)),
                                         "hrp2_like.profile.yaml", builtin_robot());
    p.source = "built-in hrp2-like";
    return p;
  }();
  return profile;
}

std::string robot_profile_path(const std::string& urdf_path) {
  const std::string ext = ".urdf";
  if (urdf_path.size() >= ext.size() && urdf_path.compare(urdf_path.size() - ext.size(), ext.size(), ext) == 0)
    return urdf_path.substr(0, urdf_path.size() - ext.size()) + ".profile.yaml";
  return urdf_path + ".profile.yaml";
}

RobotProfile resolve_robot_profile(const std::string& urdf_path, const RobotModel& robot, std::string& warning) {
  warning.clear();
  if (urdf_path.empty()) return builtin_robot_profile();
  const std::string path = robot_profile_path(urdf_path);
  if (std::filesystem::exists(path)) return parse_robot_profile(read_text_file(path), path, robot);
  warning = "no robot profile " + path + " next to " + urdf_path +
            ": using the default profile (nominal posture all joints 0, every servo kp 1e4 N m/rad, kd 0.03 s x kp; "
            "models/robots/README.md, \"Robot profiles\")";
  return default_robot_profile();
}

}  // namespace pivotal::models
