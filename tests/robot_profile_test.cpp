// Robot profiles: the built-in one loads against the built-in URDF, a profile naming a
// joint the URDF does not have is bad input naming the file, the line and the joint
// (exit 2 from the command line, before anything runs).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "pivotal/models/error.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/robot_profile.h"
#include "support.h"

namespace pivotal::models {
namespace {

constexpr const char* kProfile = R"(version: 1
nominal_posture_rad:
  RLEG_JOINT3: 0.8
  RLEG_JOINT9: 0.1
servo_gains:
  default_kp_Nm_per_rad: 6000
  kd_per_kp_s: 0.03
)";

TEST(RobotProfile, TheBuiltInProfileGivesTheHalfSittingPostureAndTheGainGroups) {
  const RobotProfile& p = builtin_robot_profile();
  EXPECT_FALSE(p.is_default);
  EXPECT_EQ(p.nominal_rad("RLEG_JOINT3"), 0.873);
  EXPECT_EQ(p.nominal_rad("RARM_JOINT1"), 0.0);  // not listed
  EXPECT_EQ(p.gains("LLEG_JOINT0").kp_Nm_per_rad, 1e4);
  EXPECT_EQ(p.gains("CHEST_JOINT0").kp_Nm_per_rad, 5e3);
  EXPECT_EQ(p.gains("RHAND_JOINT0").kp_Nm_per_rad, 100.0);
  EXPECT_EQ(p.gains("RARM_JOINT2").kp_Nm_per_rad, 6000.0);  // the default: the arms
  EXPECT_EQ(p.gains("RARM_JOINT2").kd_Nms_per_rad, 0.03 * 6000.0);
}

TEST(RobotProfile, AJointTheUrdfDoesNotHaveIsBadInputNamingFileLineAndJoint) {
  try {
    parse_robot_profile(kProfile, "my.profile.yaml", builtin_robot());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "my.profile.yaml:4:3: 'nominal_posture_rad': the robot has no revolute joint 'RLEG_JOINT9' (expected a joint of its URDF)");
  }
}

TEST(RobotProfile, AJointInTwoGainGroupsIsBadInput) {
  const std::string text = std::string("version: 1\nservo_gains:\n  default_kp_Nm_per_rad: 1\n  kd_per_kp_s: 1\n  groups:\n") +
                           "    - {kp_Nm_per_rad: 2, joints: [CHEST_JOINT0]}\n    - {kp_Nm_per_rad: 3, joints: [CHEST_JOINT0]}\n";
  try {
    parse_robot_profile(text, "g.yaml", builtin_robot());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(std::string(e.what()).find("joint 'CHEST_JOINT0' is in two groups"), std::string::npos) << e.what();
  }
}

TEST(RobotProfile, WithoutAProfileFileTheDerivedOneAndAWarning) {
  testing::ScratchDir d;
  std::string warning;
  const RobotProfile p = resolve_robot_profile((d.path() / "x.urdf").string(), builtin_robot(), warning);
  EXPECT_TRUE(p.is_default);
  EXPECT_EQ(p.source, "derived from the URDF");
  EXPECT_EQ(p.gains("anything").kp_Nm_per_rad, 1e4);  // no such joint: the default gain
  EXPECT_NE(warning.find("no robot profile " + (d.path() / "x.profile.yaml").string()), std::string::npos) << warning;
}

TEST(RobotProfile, ABadProfileNextToAScenariosUrdfIsExit2BeforeAnythingRuns) {
  testing::ScratchDir d;
  std::ifstream in(testing::source_path("models/robots/hrp2_like.urdf"));
  std::stringstream urdf;
  urdf << in.rdbuf();
  d.write("robot.urdf", urdf.str());
  const auto profile = d.write("robot.profile.yaml", kProfile);
  const auto sc = d.write("s.yaml", "version: 1\nrobot: {model: robot.urdf}\n");
  const auto r = testing::run_pivotal({"plan", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(profile.string() + ":4:3: 'nominal_posture_rad': the robot has no revolute joint 'RLEG_JOINT9'"),
            std::string::npos)
      << r.err;
}


// ---- The derived profile (a URDF without one): checked on the geometry it claims, by a
// forward kinematics written here (not the model's), and against the hand-set profile.

std::string builtin_urdf_text() {
  std::ifstream in(testing::source_path("models/robots/hrp2_like.urdf"));
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// `text` with the joint element named `joint` edited: `from` replaced by `to` inside it.
std::string edit_joint(std::string text, const std::string& joint, const std::string& from, const std::string& to) {
  const std::size_t a = text.find("<joint name=\"" + joint + "\"");
  const std::size_t b = text.find("</joint>", a);
  const std::size_t at = text.find(from, a);
  EXPECT_TRUE(a != std::string::npos && at != std::string::npos && at < b) << joint << ": " << from;
  if (at == std::string::npos || at > b) return text;
  return text.replace(at, from.size(), to);
}

// Each link's pose in the root frame at posture q (joint name -> angle; others 0).
std::vector<Eigen::Isometry3d> pose_at(const RobotModel& r, const std::map<std::string, double>& q) {
  std::vector<Eigen::Isometry3d> X(r.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < r.links.size(); ++i) {
    const RobotLink& l = r.links[i];
    const auto it = q.find(l.joint);
    const double angle = l.type == RobotLink::Joint::Revolute && it != q.end() ? it->second : 0.0;
    X[i] = X[static_cast<std::size_t>(l.parent)] * l.X_PJ * Eigen::AngleAxisd(angle, l.axis_J);
  }
  return X;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

TEST(DerivedProfile, EachLegBentAtItsKneeWithTheHipOverTheAnkleAndTheSoleFlat) {
  // The built-in legs' pitch axes are exactly lateral and their hip, knee and ankle lie on
  // one vertical line at q = 0: the sole comes out level and the hip over the ankle to
  // rounding. 1e-9: rounding of a few rotations.
  constexpr double kExact = 1e-9;
  const RobotModel& robot = builtin_robot();
  std::vector<std::string> notes;
  const RobotProfile p = derive_robot_profile(robot, notes);
  EXPECT_EQ(p.source, "derived from the URDF");
  EXPECT_TRUE(p.is_default);
  const auto X0 = robot.zero_pose_X_RL();
  const auto X = pose_at(robot, p.nominal_posture_rad);
  for (const auto& [sole, hip, knee, ankle] : {std::tuple{robot.r_sole, "RLEG_JOINT2", "RLEG_JOINT3", "RLEG_JOINT4"},
                                               std::tuple{robot.l_sole, "LLEG_JOINT2", "LLEG_JOINT3", "LLEG_JOINT4"}}) {
    int h = -1, k = -1, a = -1;
    for (std::size_t i = 0; i < robot.links.size(); ++i) {
      if (robot.links[i].joint == hip) h = static_cast<int>(i);
      if (robot.links[i].joint == knee) k = static_cast<int>(i);
      if (robot.links[i].joint == ankle) a = static_cast<int>(i);
    }
    ASSERT_TRUE(h >= 0 && k >= 0 && a >= 0);
    const auto s = static_cast<std::size_t>(sole);
    EXPECT_LT(angle_between(X[s].linear(), X0[s].linear()), kExact) << "the sole level";
    const Eigen::Vector3d p_h = X[static_cast<std::size_t>(h)].translation(), p_k = X[static_cast<std::size_t>(k)].translation(),
                          p_a = X[static_cast<std::size_t>(a)].translation();
    EXPECT_NEAR(p_h.x(), p_a.x(), kExact) << "the hip over the ankle";
    EXPECT_GT(p_k.x(), p_h.x()) << "the knee forward";
    // The knee's flexion: the angle between the thigh and the shank.
    EXPECT_NEAR(std::acos((p_k - p_h).normalized().dot((p_a - p_k).normalized())), kDerivedKneeFlexion_rad, 1e-9);
    // The hip lowered towards the sole by what the two lean angles take from the leg.
    const double leg = (X0[static_cast<std::size_t>(h)].translation() - X0[s].translation()).z();
    const double thigh = (p_k - p_h).norm(), shank = (p_a - p_k).norm();
    const double alpha = std::atan2(shank * std::sin(kDerivedKneeFlexion_rad), thigh + shank * std::cos(kDerivedKneeFlexion_rad));
    const double drop = thigh + shank - thigh * std::cos(alpha) - shank * std::cos(kDerivedKneeFlexion_rad - alpha);
    EXPECT_NEAR((p_h - X[s].translation()).z(), leg - drop, kExact);
    // Beside the hand-set profile (HRP-2's half-sitting, hip -26, knee 50, ankle -24 deg):
    // the same signs and within the 1 deg its hip and ankle split the lean unevenly.
    constexpr double kHandSetSplit_rad = 0.02;
    const RobotProfile& hand_set = builtin_robot_profile();
    for (const char* j : {hip, knee, ankle}) EXPECT_NEAR(p.nominal_rad(j), hand_set.nominal_rad(j), kHandSetSplit_rad) << j;
  }
  for (const char* j : {"RARM_JOINT0", "RARM_JOINT3", "LARM_JOINT0", "LARM_JOINT3"})
    EXPECT_EQ(p.nominal_rad(j), builtin_robot_profile().nominal_rad(j)) << j;
  EXPECT_EQ(p.nominal_rad("CHEST_JOINT1"), 0.0);
  // Gains: the effort limit over the saturation error (the knee: 300 N m).
  EXPECT_DOUBLE_EQ(p.gains("RLEG_JOINT3").kp_Nm_per_rad, 300.0 / kDerivedSaturationError_rad);
  EXPECT_DOUBLE_EQ(p.gains("HEAD_JOINT0").kp_Nm_per_rad, 9.6 / kDerivedSaturationError_rad);
  EXPECT_DOUBLE_EQ(p.gains("RLEG_JOINT3").kd_Nms_per_rad, 0.03 * 300.0 / kDerivedSaturationError_rad);
}

TEST(DerivedProfile, TheAnglesFollowTheGeometryNotTheNamesOrTheAxesSigns) {
  // The right knee's axis reversed (and its limits with it) is the same robot: the
  // derived angle changes sign and the posture is the same, pose for pose.
  constexpr double kExact = 1e-9;
  std::string text = edit_joint(builtin_urdf_text(), "RLEG_JOINT3", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 -1 0\"/>");
  text = edit_joint(text, "RLEG_JOINT3", "lower=\"-0.0349066\" upper=\"2.61799\"", "lower=\"-2.61799\" upper=\"0.0349066\"");
  const RobotModel flipped = parse_robot_urdf(text, "flipped.urdf");
  std::vector<std::string> n0, n1;
  const RobotProfile a = derive_robot_profile(builtin_robot(), n0), b = derive_robot_profile(flipped, n1);
  EXPECT_NEAR(b.nominal_rad("RLEG_JOINT3"), -a.nominal_rad("RLEG_JOINT3"), kExact);
  const auto Xa = pose_at(builtin_robot(), a.nominal_posture_rad), Xb = pose_at(flipped, b.nominal_posture_rad);
  ASSERT_EQ(Xa.size(), Xb.size());
  for (std::size_t i = 0; i < Xa.size(); ++i) EXPECT_LT((Xa[i].matrix() - Xb[i].matrix()).norm(), kExact) << i;
  EXPECT_EQ(n0, n1);
}

TEST(DerivedProfile, ALegItCannotBendIsLeftStraightAndTheNoteSaysWhy) {
  // The right knee turned into a roll joint: that leg has two pitch joints.
  const RobotModel rolled =
      parse_robot_urdf(edit_joint(builtin_urdf_text(), "RLEG_JOINT3", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"1 0 0\"/>"), "rolled.urdf");
  std::vector<std::string> notes;
  const RobotProfile p = derive_robot_profile(rolled, notes);
  // Both legs straight: one bent and one not would be a lopsided posture. The arms still forward.
  for (const char* j : {"RLEG_JOINT2", "RLEG_JOINT3", "RLEG_JOINT4", "LLEG_JOINT2", "LLEG_JOINT3", "LLEG_JOINT4"})
    EXPECT_EQ(p.nominal_rad(j), 0.0) << j;
  EXPECT_NE(p.nominal_rad("RARM_JOINT3"), 0.0);
  std::string all;
  for (const auto& n : notes) all += n + "\n";
  EXPECT_NE(all.find("the right leg: 2 pitch joints between the root and its sole (expected 3: hip, knee, ankle); both legs straight"), std::string::npos) << all;
  EXPECT_EQ(all.find("the legs bent at the knee"), std::string::npos) << all;
  // A knee whose limits forbid the flexion: that leg straight, the joint and its limits named.
  const RobotModel stiff = parse_robot_urdf(
      edit_joint(builtin_urdf_text(), "LLEG_JOINT3", "upper=\"2.61799\"", "upper=\"0.5\""), "stiff.urdf");
  notes.clear();
  const RobotProfile q = derive_robot_profile(stiff, notes);
  EXPECT_EQ(q.nominal_rad("LLEG_JOINT3"), 0.0);
  EXPECT_EQ(q.nominal_rad("RLEG_JOINT3"), 0.0);
  all.clear();
  for (const auto& n : notes) all += n + "\n";
  EXPECT_NE(all.find("the left leg: not bent, joint 'LLEG_JOINT3' would need 50 deg, outside its limits [-2 deg, 29 deg]; both legs straight"),
            std::string::npos)
      << all;
}

}  // namespace
}  // namespace pivotal::models
