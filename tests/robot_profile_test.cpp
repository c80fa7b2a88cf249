// Robot profiles: the built-in one loads against the built-in URDF, a profile naming a
// joint the URDF does not have is bad input naming the file, the line and the joint
// (exit 2 from the command line, before anything runs).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pivotal/models/error.h"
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

TEST(RobotProfile, WithoutAProfileFileTheDefaultAndAWarning) {
  testing::ScratchDir d;
  std::string warning;
  const RobotProfile p = resolve_robot_profile((d.path() / "x.urdf").string(), builtin_robot(), warning);
  EXPECT_TRUE(p.is_default);
  EXPECT_EQ(p.gains("anything").kp_Nm_per_rad, 1e4);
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

}  // namespace
}  // namespace pivotal::models
