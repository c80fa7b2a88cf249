// Sweeps of the paper scenario through `pivotal simulate` (issue 11, acceptance 7): each
// variation either succeeds or fails loudly, with exactly the checks that say why, and
// never passes silently. The verdicts are the simulation's on 2026-12-15 (CVODE, 1e-4).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
  EXPECT_FALSE(s["robot"]["fell"].get<bool>());
  std::set<std::string> failed;
  for (const auto& c : s["checks"])
    if (!c["passed"].get<bool>()) failed.insert(c["name"].get<std::string>());
  EXPECT_EQ(failed, w.failed);
  EXPECT_EQ(s["passed"].get<bool>(), w.failed.empty());
  if (*w.why) {
    EXPECT_NE(r.err.find(w.why), std::string::npos) << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Paper, SimulateSweep,
    ::testing::Values(
        // Halving the hand friction (1.0 -> 0.5) does not make the grip slip: the palms stay
        // inside their cones (least grip 20 N) and, carrying less of the box, leave the
        // floor more of its weight, so even the paper's near-slide at the floor goes away.
        Sweep{"hand_friction_half", "grasp: {friction: 0.5}\n", 0, {}, ""},
        // At 0.3 both palms reach their friction cones: the grip slips, and says so.
        Sweep{"hand_friction_0_3", "grasp: {friction: 0.3}\n", 1,
              {"margins: grip friction: right hand", "margins: grip friction: left hand"},
              "check failed: margins: grip friction: right hand"},
        // A 10 kg box: the position-controlled left hand slips on its face (its normal force
        // falls to 8.7 N while it carries the heavier box).
        Sweep{"box_10_kg", "object: {mass_kg: 10.0}\n", 1, {"margins: grip friction: left hand"},
              "check failed: margins: grip friction: left hand"},
        // A 2 kg box: the hands lift it off its pivot (no floor force for 2.4 s), and the
        // drift of its vertex is reported as that, not as a slide.
        Sweep{"box_2_kg", "object: {mass_kg: 2.0}\n", 1,
              {"object does not slip on the floor", "object stays on the floor",
               "margins: floor friction at the object's contact"},
              "the box was lifted off the floor"},
        // The left hand impedance-controlled instead of the right: the right hand, now in
        // position, pushes harder through the rotations and the pivot vertex slides in step 4.
        Sweep{"impedance_left", "grasp: {impedance: {hand: left}}\n", 1,
              {"object does not slip on the floor", "margins: floor friction at the object's contact"},
              "check failed: object does not slip on the floor"},
        // Both hands impedance-controlled: every check holds.
        Sweep{"impedance_both", "grasp: {impedance: {both_hands: true}}\n", 0, {}, ""}),
    [](const ::testing::TestParamInfo<Sweep>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace pivotal
