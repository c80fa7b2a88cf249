// Scenario keys whose behaviour is not built yet are honoured or refused, never dropped
// silently: control.balance is listed (summary.json "ignored_inputs", stderr warning) when
// set to a value other than the paper's; robot.mass_kg and robot.sole_m overrides are
// refused by a simulation (exit 2, file:line and key).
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
    damping_Ns_per_m: 100.0
    both_hands: false
pivot:
  step_threshold_m: 0.1
control:
  balance: false
)";

TEST(ScenarioKeys, UnbuiltKeysSetOffThePapersValueAreListedWithTheirLines) {
  const Scenario sc = parse_scenario(kUnbuilt, "u.yaml");
  const auto ignored = simulation_ignored_inputs(sc);
  std::map<std::string, std::pair<int, std::string>> got;
  for (const auto& in : ignored) {
    EXPECT_EQ(in.file, "u.yaml");
    EXPECT_FALSE(in.why.empty());
    got[in.key] = {in.line, in.value};
  }
  // The impedance keys are honoured (the grip, eq. 1, is in the loop), and so is the step
  // length D (pivot.step_threshold_m: the robot steps by it): not listed.
  const std::map<std::string, std::pair<int, std::string>> expected = {{"control.balance", {11, "false"}}};
  EXPECT_EQ(got, expected);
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

// The whole simulation with every unbuilt key set: it runs (exit 1: with the left hand
// impedance-controlled the pivot vertex slides in step 4), warns once per unbuilt key
// with its file and line, lists them all in summary.json, and not the honoured ones.
TEST(ScenarioKeys, SimulateWarnsAndListsEveryIgnoredKey) {
  testing::ScratchDir d;
  const auto sc = d.write("unbuilt.yaml", kUnbuilt);
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("pivotal: warning: " + sc.string() + ":11: 'control.balance' = false is ignored"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("grasp.impedance"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("step_threshold_m"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  std::set<std::string> keys;
  for (const auto& in : s.at("ignored_inputs")) keys.insert(in.at("key").get<std::string>());
  EXPECT_EQ(keys, (std::set<std::string>{"control.balance"}));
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
