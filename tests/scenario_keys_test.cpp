// Scenario keys are honoured or refused, never dropped silently: every simulation key is in
// the loop now (the impedance grip, the balance, the stepping), so nothing is listed in
// summary.json "ignored_inputs"; robot.mass_kg and robot.sole_m overrides and a step too
// long for the legs are refused by a simulation (exit 2, file:line and key).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

#include "pivotal/models/error.h"
#include "pivotal/models/scenario.h"
#include "support.h"

namespace pivotal::models {
namespace {

constexpr const char* kUnbuilt = R"(version: 1
grasp:
  impedance:
    hand: left
    mass_kg: 12.0
    damping_Ns_per_m: 250.0
    both_hands: false
pivot:
  step_threshold_m: 0.1
control:
  balance: false
)";

TEST(ScenarioKeys, EveryKeyOffThePapersValueIsHonouredNoneListed) {
  const Scenario sc = parse_scenario(kUnbuilt, "u.yaml");
  EXPECT_TRUE(simulation_ignored_inputs(sc).empty());
  EXPECT_FALSE(sc.control.balance);
  EXPECT_EQ(sc.grasp.impedance.hand, Hand::Left);
  EXPECT_EQ(sc.pivot.step_threshold_m, 0.1);
}

TEST(ScenarioKeys, ThePapersOwnValuesAreNotListed) {
  EXPECT_TRUE(simulation_ignored_inputs(paper_scenario()).empty());
  const Scenario same = parse_scenario("version: 1\ncontrol: {balance: true}\ngrasp: {impedance: {hand: right}}\n", "s.yaml");
  EXPECT_TRUE(simulation_ignored_inputs(same).empty());
}

TEST(ScenarioKeys, ASimulationRefusesARobotMassOverrideNamingFileLineAndKey) {
  const Scenario sc = parse_scenario("version: 1\nrobot:\n  model: hrp2-like\n  mass_kg: 70\n", "m.yaml");
  try {
    check_simulation_inputs(sc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("m.yaml:4: 'robot.mass_kg': the simulation's robot is its URDF"), std::string::npos)
        << e.what();
  }
  // No override, no refusal.
  EXPECT_NO_THROW(check_simulation_inputs(parse_scenario("version: 1\nrobot: {model: hrp2-like}\n", "ok.yaml")));
}

TEST(ScenarioKeys, SimulateRefusesTheOverrideWithExit2BeforeSimulating) {
  testing::ScratchDir d;
  const auto sc = d.write("heavy.yaml", "version: 1\nrobot:\n  sole_m: [0.3, 0.2]\n");
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(sc.string() + ":3: 'robot.sole_m': the simulation's robot is its URDF"), std::string::npos) << r.err;
}

// The whole simulation with those keys set: no warning, nothing listed, and the balance off
// shows in the summary (balance_in_loop false). Measured 2026-12-22: exit 0, every check
// held. (The damping was 100 N s/m until then: on 12 kg that loop settles only on faces
// softer than 2.3 kN/m, control::grip_loop_stiffness_limit, against the palm's ~5.5 kN/m,
// and the left hand's force swung +-15 N at ~2 Hz; 250 puts the limit at 6.5 kN/m.)
TEST(ScenarioKeys, SimulateHonoursTheKeysWithoutWarnings) {
  testing::ScratchDir d;
  const auto sc = d.write("unbuilt.yaml", kUnbuilt);
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  std::set<std::string> failed;
  for (const auto& c : s["checks"])
    if (!c["passed"].get<bool>()) failed.insert(c["name"].get<std::string>());
  EXPECT_EQ(failed, (std::set<std::string>{}));
  EXPECT_TRUE(s.at("ignored_inputs").empty());
  EXPECT_FALSE(s["paper"]["balancing_point_x_m"]["balance_in_loop"].get<bool>());
}

// A step longer than the simulated robot's legs allow is refused before simulating, and
// pivot.stepping is a boolean.
TEST(ScenarioKeys, ASimulationRefusesAStepLongerThanTheLegsAllow) {
  const Scenario sc = parse_scenario("version: 1\npivot:\n  stepping: true\n  step_threshold_m: 0.5\n", "far.yaml");
  try {
    check_simulation_inputs(sc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("far.yaml:4: 'pivot.step_threshold_m': the simulated robot steps by D"), std::string::npos)
        << e.what();
  }
  // Without stepping, D is the plan's threshold alone.
  EXPECT_NO_THROW(check_simulation_inputs(parse_scenario("version: 1\npivot: {stepping: false, step_threshold_m: 0.5}\n", "ok.yaml")));
  EXPECT_THROW(parse_scenario("version: 1\npivot: {stepping: 3}\n", "b.yaml"), InputError);
}

}  // namespace
}  // namespace pivotal::models
