// Sweeps of the paper scenario through `pivotal simulate` (issue 11, acceptance 7): each
// variation either succeeds or fails loudly, with exactly the checks that say why, and
// never passes silently. The verdicts are the simulation's on 2026-12-15 (CVODE, 1e-4).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <string>

#include "support.h"

namespace pivotal {
namespace {

struct Sweep {
  const char* name;
  const char* yaml;  // added to "version: 1"
  int exit_code;
  std::set<std::string> failed;  // the checks that fail, exactly
  const char* why;               // what the stderr says, if anything fails
  // A bound the least grip force (of both hands, over the sequence) must fall under (0:
  // none): the grip's collapse, pinned beside the checks' verdicts.
  double least_grip_below_N = 0.0;
};

std::ostream& operator<<(std::ostream& os, const Sweep& s) { return os << s.name; }

class SimulateSweep : public ::testing::TestWithParam<Sweep> {};

TEST_P(SimulateSweep, FailsLoudlyOrSucceeds) {
  const Sweep& w = GetParam();
  testing::ScratchDir d;
  const auto sc = d.write(std::string(w.name) + ".yaml", std::string("version: 1\nname: ") + w.name + "\n" + w.yaml);
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, w.exit_code) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  // A task the preflight refuses is not simulated (summary.json "simulated": false).
  const bool simulated = !s.contains("simulated") || s["simulated"].get<bool>();
  if (simulated) {
    EXPECT_FALSE(s["robot"]["fell"].get<bool>());
  }
  std::set<std::string> failed;
  for (const auto& c : s["checks"])
    if (!c["passed"].get<bool>()) failed.insert(c["name"].get<std::string>());
  EXPECT_EQ(failed, w.failed);
  if (w.least_grip_below_N > 0) {
    const auto& least = s["grasp"]["force_N"]["min"];
    EXPECT_LT(std::min(least[0].get<double>(), least[1].get<double>()), w.least_grip_below_N) << least.dump();
  }
  EXPECT_EQ(s["passed"].get<bool>(), w.failed.empty());
  if (*w.why) {
    EXPECT_NE(r.err.find(w.why), std::string::npos) << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Paper, SimulateSweep,
    ::testing::Values(
        // Measured 2026-12-22, with the IK's hands near-hard and its half step (sim/src/ik.h):
        // before, the IK's compromise with an out-of-reach CoM left the hands millimetres off
        // their targets and the verdicts below were failures (the grip at its cone, the
        // vertex sliding, the box lifted).
        // Halving the hand friction (1.0 -> 0.5): every check holds (least grip 21 N).
        Sweep{"hand_friction_half", "grasp: {friction: 0.5}\n", 0, {}, ""},
        // At 0.3 the preflight refuses the task, nothing simulated: the palms reached their
        // cones at every grip tried (25, 33, 44 N), under the 0.5 the grip is built for
        // (analysis/preflight.h).
        Sweep{"hand_friction_0_3", "grasp: {friction: 0.3}\n", 1, {"preflight: the palms' friction is within the controllers' range"},
              "the task cannot be done: the palms' friction 0.3 is below the 0.5"},
        // A 10 kg box, the grip not set: the preflight derives 76 N (each palm must squeeze
        // 19 N; four times that), and every check holds (least grip 57 N). On the paper's
        // 25 N both palms sat at their cones.
        Sweep{"box_10_kg", "object: {mass_kg: 10.0}\n", 0, {}, ""},
        // A 2 kg box: every check holds since the hands close without dragging their faces
        // (control/pivot_task.h, close_admittance_m_per_Ns); before, the floor's friction at
        // the vertex reached its cone (the floor carries little of so light a box).
        Sweep{"box_2_kg", "object: {mass_kg: 2.0}\n", 0, {}, ""},
        // The left hand impedance-controlled instead of the right: every check holds.
        Sweep{"impedance_left", "grasp: {impedance: {hand: left}}\n", 0, {}, ""},
        // Both hands impedance-controlled: every check holds.
        Sweep{"impedance_both", "grasp: {impedance: {both_hands: true}}\n", 0, {}, ""}),
    [](const ::testing::TestParamInfo<Sweep>& i) { return std::string(i.param.name); });

// The paper's Fig. 10 claim, both ways: without its balance x_s "would keep increasing" as
// the arms extend; with it (the paper scenario, cli_test) it stays within 15 mm of the
// centre. Measured without: 30 mm in front of the soles' centre at the sequence's start,
// 58 mm at the most; the waist moves 4 mm forward (2026-12-22, the hands carrying their
// static share; 31 and 60 mm before; 63 and 46 mm before the IK held its hands to their
// targets).
TEST(FigTen, WithoutTheBalanceTheBalancingPointDriftsForward) {
  constexpr double kAtStart_m = 0.030, kMax_m = 0.058;
  constexpr double kPin_m = 0.002;  // the run's rounding across integrator paths is far below
  testing::ScratchDir d;
  const auto sc = d.write("off.yaml", "version: 1\nname: off\ncontrol: {balance: false}\n");
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  const auto& b = s["paper"]["balancing_point_x_m"];
  EXPECT_FALSE(b["balance_in_loop"].get<bool>());
  EXPECT_NEAR(b["at_start"].get<double>(), kAtStart_m, kPin_m);
  EXPECT_NEAR(b["max_during"].get<double>(), kMax_m, kPin_m);
  EXPECT_GT(b["max_during"].get<double>(), b["at_start"].get<double>() + 0.02) << "it drifts forward";
}

}  // namespace
}  // namespace pivotal
