#include "pivotal/models/robot_profile.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

// The revolute joints (their links' indices) from the root down to `end`, root first.
std::vector<int> chain_to(const RobotModel& robot, int end) {
  std::vector<int> c;
  for (int i = end; i > 0; i = robot.links[static_cast<std::size_t>(i)].parent)
    if (robot.links[static_cast<std::size_t>(i)].type == RobotLink::Joint::Revolute) c.push_back(i);
  return {c.rbegin(), c.rend()};
}

std::vector<int> minus(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  for (int j : a)
    if (std::find(b.begin(), b.end(), j) == b.end()) out.push_back(j);
  return out;
}

std::string deg(double rad) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f deg", rad * 180.0 / M_PI);
  return b;
}

}  // namespace

RobotProfile derive_robot_profile(const RobotModel& robot, std::vector<std::string>& notes) {
  RobotProfile p = default_robot_profile();
  p.source = "derived from the URDF";
  const auto X = robot.zero_pose_X_RL();
  const auto at = [&](int i) -> const Eigen::Isometry3d& { return X[static_cast<std::size_t>(i)]; };
  const auto link = [&](int i) -> const RobotLink& { return robot.links[static_cast<std::size_t>(i)]; };
  // The robot's forward and lateral directions: the soles' x and y axes (the frame contract).
  const Eigen::Vector3d forward = (at(robot.r_sole).linear().col(0) + at(robot.l_sole).linear().col(0)).normalized();
  const Eigen::Vector3d lateral = (at(robot.r_sole).linear().col(1) + at(robot.l_sole).linear().col(1)).normalized();
  const auto axis_W = [&](int j) { return Eigen::Vector3d(at(j).linear() * link(j).axis_J); };
  const auto origin_W = [&](int j) { return Eigen::Vector3d(at(j).translation()); };
  const auto pitch_joints = [&](const std::vector<int>& chain) {
    std::vector<int> out;
    for (int j : chain)
      if (std::abs(axis_W(j).dot(lateral)) >= std::cos(kPitchAxisTolerance_rad)) out.push_back(j);
    return out;
  };
  // The sign of the rotation about joint j that moves the point `end` forward.
  const auto forward_sign = [&](int j, const Eigen::Vector3d& end) {
    return axis_W(j).cross(end - origin_W(j)).dot(forward) >= 0.0 ? 1.0 : -1.0;
  };
  // A pair of limbs, right and left: each the revolute joints between the root and its end
  // and not the other's, and the pitch joints among them.
  struct Limb {
    std::string name;
    int end;
    std::vector<int> pitch;
  };
  const auto limbs = [&](const char* what, int r_end, int l_end) {
    const std::vector<int> r = chain_to(robot, r_end), l = chain_to(robot, l_end);
    return std::array<Limb, 2>{Limb{std::string("the right ") + what, r_end, pitch_joints(minus(r, l))},
                               Limb{std::string("the left ") + what, l_end, pitch_joints(minus(l, r))}};
  };
  // Sets both limbs' angles when every one is within its joint's limits, else neither (a
  // posture bent on one side only is lopsided), and says why.
  using Angles = std::vector<std::pair<int, double>>;
  const auto bend_both = [&](const std::array<Limb, 2>& limb, const std::array<Angles, 2>& angles, const char* neither) {
    for (std::size_t h = 0; h < 2; ++h)
      for (const auto& [j, q] : angles[h])
        if (q < link(j).lower_rad || q > link(j).upper_rad) {
          notes.push_back(limb[h].name + ": not bent, joint '" + link(j).joint + "' would need " + deg(q) + ", outside its limits [" +
                          deg(link(j).lower_rad) + ", " + deg(link(j).upper_rad) + "]; " + neither);
          return false;
        }
    for (const Angles& a : angles)
      for (const auto& [j, q] : a) p.nominal_posture_rad[link(j).joint] = q;
    return true;
  };
  // The legs: three pitch joints each (hip, knee, ankle), the knee bent.
  const std::array<Limb, 2> legs = limbs("leg", robot.r_sole, robot.l_sole);
  bool legs_bent = true;
  std::array<Angles, 2> leg_angles;
  for (std::size_t h = 0; h < 2; ++h) {
    const Limb& leg = legs[h];
    if (leg.pitch.size() != 3) {
      notes.push_back(leg.name + ": " + std::to_string(leg.pitch.size()) +
                      " pitch joints between the root and its sole (expected 3: hip, knee, ankle); both legs straight, their "
                      "joints at 0 (a straight knee is singular for the IK: give the robot a profile)");
      legs_bent = false;
      break;
    }
    const int hip = leg.pitch[0], knee = leg.pitch[1], ankle = leg.pitch[2];
    const Eigen::Vector3d foot = origin_W(leg.end);
    const double a = (origin_W(knee) - origin_W(hip)).norm(), b = (origin_W(ankle) - origin_W(knee)).norm();
    const double k = kDerivedKneeFlexion_rad;
    const double alpha = std::atan2(b * std::sin(k), a + b * std::cos(k)), beta = k - alpha;
    // The thigh forward by alpha, the shank back by alpha + beta from it, the foot level.
    leg_angles[h] = {{hip, alpha * forward_sign(hip, foot)}, {knee, -k * forward_sign(knee, foot)}, {ankle, beta * forward_sign(ankle, foot)}};
  }
  if (legs_bent && bend_both(legs, leg_angles, "both legs straight, their joints at 0"))
    notes.push_back("the legs bent at the knee by " + deg(kDerivedKneeFlexion_rad) +
                    " (HRP-2's half-sitting; the hip over the ankle, the soles flat), their hip, knee and ankle the first, second "
                    "and third pitch joints from the root");
  // The arms: forward at their first two pitch joints (shoulder, elbow).
  const std::array<Limb, 2> arms = limbs("arm", robot.r_hand, robot.l_hand);
  bool arms_forward = true;
  std::array<Angles, 2> arm_angles;
  for (std::size_t h = 0; h < 2; ++h) {
    const Limb& arm = arms[h];
    if (arm.pitch.size() < 2) {
      notes.push_back(arm.name + ": " + std::to_string(arm.pitch.size()) +
                      " pitch joints between the trunk and its palm (expected a shoulder and an elbow); both arms' joints at 0");
      arms_forward = false;
      break;
    }
    const Eigen::Vector3d palm = origin_W(arm.end);
    arm_angles[h] = {{arm.pitch[0], kDerivedShoulderPitch_rad * forward_sign(arm.pitch[0], palm)},
                     {arm.pitch[1], kDerivedElbowFlexion_rad * forward_sign(arm.pitch[1], palm)}};
  }
  if (arms_forward && bend_both(arms, arm_angles, "both arms' joints at 0"))
    notes.push_back("the arms forward: the first pitch joint of each arm " + deg(kDerivedShoulderPitch_rad) +
                    ", the second " + deg(kDerivedElbowFlexion_rad) + " (HRP-2's profile for the paper task)");
  notes.push_back("the trunk, the neck and every other joint at 0");
  int limited = 0;
  for (int j : robot.actuated())
    if (link(j).effort_Nm > 0.0) p.kp_Nm_per_rad[link(j).joint] = link(j).effort_Nm / kDerivedSaturationError_rad, ++limited;
  char g[200];
  std::snprintf(g, sizeof g,
                "each servo's kp its effort limit / %.2f rad (%d of %zu joints; a joint without a limit %g N m/rad), kd %g s x kp",
                kDerivedSaturationError_rad, limited, robot.actuated().size(), p.default_kp_Nm_per_rad, p.kd_per_kp_s);
  notes.push_back(g);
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
  std::vector<std::string> notes;
  RobotProfile p = derive_robot_profile(robot, notes);
  warning = "no robot profile " + path + " next to " + urdf_path + ": derived from the URDF (models/robots/README.md, \"The derived profile\"):";
  for (std::size_t k = 0; k < notes.size(); ++k) warning += (k ? "; " : " ") + notes[k];
  return p;
}

}  // namespace pivotal::models
