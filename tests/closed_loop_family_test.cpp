// The closed loop beyond the paper's one box (issue 26): every box of the family
// (tests/data/family/, 16 boxes: 1.5-12 kg, 0.6-1.0 m tall, placed 0.42-0.52 m, CoM offsets
// to 4 cm, floor friction 0.40-1.0, palm friction 0.6-1.0) through `pivotal simulate` with
// the default controllers (the grip and its mode the preflight derives). Each is refused by the preflight with its reason or simulated;
// the verdicts are pinned as measured (2026-12-22), and on every simulated box the loop
// does not chatter (the margins' ripple check, and the 95th percentile of the per-tick
// change of every hand-force component under 3 N, computed here from the trace) and the
// balancing point stays within 40 mm of the soles' centre for 99 % of the sequence.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pivotal/models/phase.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"
#include "pivotal/models/trace_schema.h"
#include "support.h"

namespace pivotal {
namespace {

// The figures.
constexpr double kPerTickChange_N = 3.0;   // p95 of |f_k - f_{k-1}| of every hand-force component
constexpr double kBalancingPointBound_m = 0.04;  // p_s from the soles' centre, 99 % of the sequence

struct Verdict {
  const char* box;
  bool refused;                  // by the preflight: nothing simulated
  std::set<std::string> failed;  // the failed checks (of the simulation, or the preflight's)
  const char* why;               // a phrase of the refusal's sentence
  // p_s's bound for 99 % of the sequence: the 40 mm.
  double ps_bound_m = kBalancingPointBound_m;
  // The grip's mode the preflight derives (analysis/preflight.h): both hands on eq. (1)
  // where one would use over 0.8 of the floor's friction.
  bool both_hands = false;
};

// Measured 2026-12-22. With one impedance hand the roll moment about the corner vertex is
// held by a push across the faces that the floor must hold; the preflight puts both hands on
// eq. (1) where that would use over 0.8 of the floor's friction: boxes 04 (floor 0.50, one
// hand's model 1.02), 06 (0.40, 1.11) and 08 (0.45, 1.18). With both hands the landings ask
// the floor for about twice what the couple's statics do (analysis/preflight.h: 1.78-2.03
// times over seven runs; the factor 2.05), so the preflight refuses 04 (the couple's model 0.53: it held,
// its floor at 0.94 of its cone at a landing) and 08 (0.67: it slid 3.4 mm, pushed 10-18 N
// forward just as it landed); 06 (0.48) holds. The hands close without dragging
// their faces (close_admittance_m_per_Ns) and, with one impedance hand, carry their static
// share (hand_share_m_per_Ns, control/pivot_task.h): box_02 (3 kg, floor 0.6), whose hand
// over the vertex carried 12.8 N of its 29 N and its floor at its cone for 0.45 s, holds;
// and the hands give way along the faces once the box is back on one
// (hand_share_tangential_m_per_Ns): the 11 kg box 13 (floor 0.80), which slid 2.2 mm as it
// was tipped onto its far edge by the hands' push, holds (0.8 mm). Box 14 (12 kg, mu 0.6)
// needs a grip of 150.3 N, over a hand's 150. The vertex's drift is that of where
// the box touches, its rounded corner's centre (analysis/simulate_checks.cpp): the sharp
// corner turned 0.7 mm about it in every rotation.
const std::string kLandings = "preflight: the floor's friction holds the landings";
const std::vector<Verdict> kVerdicts = {
    {"box_01", false, {}, ""},
    {"box_02", false, {}, ""},
    {"box_03", false, {}, ""},
    {"box_04", true, {kLandings}, "with both hands on eq. (1) the plan's statics use at most 0.53 of the floor's friction (mu 0.5, "
                                  "t = 0.26 s of the plan); the closed loop's landings were measured to ask up to 2.05 times that: "
                                  "1.08; it needs a floor of mu 0.54 or more"},
    {"box_05", false, {}, ""},
    {"box_06", false, {}, "", kBalancingPointBound_m, true},
    {"box_07", false, {}, ""},
    {"box_08", true, {kLandings}, "use at most 0.67 of the floor's friction (mu 0.45, t = 0.24 s of the plan); the closed loop's "
                                  "landings were measured to ask up to 2.05 times that: 1.38; it needs a floor of mu 0.63 or more"},
    {"box_09", false, {}, ""},
    {"box_10", false, {}, ""},
    {"box_11", false, {}, ""},
    {"box_12", false, {}, ""},
    // 38.5 mm, the family's farthest: 78 mm while the hands' vertical share wound up to
    // 3 cm, 60 mm at 8 mm (hand_share_max_vertical_m), 43 mm once the position hand closed
    // on to the grip through the settle (settle_admittance_m_per_Ns), 38.5 mm with the
    // plan's statics fed forward to the balance (balance_planned_feedforward_s).
    {"box_13", false, {}, ""},
    {"box_14", true, {"preflight: the grip is within the hands' strength"}, "to hold 12 kg at mu 0.6"},
    {"box_15", false, {}, ""},
    {"box_16", false, {}, ""},
};

std::ostream& operator<<(std::ostream& os, const Verdict& v) { return os << v.box; }

// The three quarters, over the verdicts each box's own test pins: 13 of 16 hold
// every check (a refusal is not a pass).
TEST(ClosedLoopFamilyCount, AtLeastThreeQuartersHoldEveryCheck) {
  std::size_t held = 0;
  for (const Verdict& v : kVerdicts) held += !v.refused && v.failed.empty() ? 1 : 0;
  EXPECT_GE(kVerdicts.size(), 16u);
  EXPECT_GE(4 * held, 3 * kVerdicts.size()) << held << " of " << kVerdicts.size();
  EXPECT_EQ(held, 13u);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

class ClosedLoopFamily : public ::testing::TestWithParam<Verdict> {};

TEST_P(ClosedLoopFamily, HoldsOrIsRefusedAndNeverChatters) {
  const Verdict& w = GetParam();
  testing::ScratchDir d;
  const auto out = d.path() / "sim";
  const auto r = testing::run_pivotal(
      {"simulate", testing::source_path(std::string("tests/data/family/") + w.box + ".yaml"), "--out", out.string()});
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  std::set<std::string> failed;
  for (const auto& c : s["checks"])
    if (!c["passed"].get<bool>()) failed.insert(c["name"].get<std::string>());
  EXPECT_EQ(failed, w.failed);
  EXPECT_EQ(r.exit_code, w.failed.empty() ? 0 : 1) << r.err;
  if (w.refused) {
    EXPECT_FALSE(s["simulated"].get<bool>());
    EXPECT_NE(r.err.find("the task cannot be done: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(w.why), std::string::npos) << r.err;
    // The floor's refusal: its check's figure is the couple's statics (summary.json's,
    // which preflight_test computes by a second algorithm) times the landing factor, and
    // the friction it names the box's own mu times that, rounded up (the use goes as 1 / mu).
    if (w.failed.count(kLandings) > 0) {
      ASSERT_TRUE(s["preflight"]["grip_mode"]["both_hands"].get<bool>());
      const double use = s["preflight"]["grip_mode"]["floor_use_both_hands"].get<double>();
      for (const auto& c : s["checks"])
        if (c["name"] == kLandings) {
          EXPECT_NEAR(c["value"].get<double>(), 2.05 * use, 1e-12);
        }
      const double mu = models::load_scenario(testing::source_path(std::string("tests/data/family/") + w.box + ".yaml")).floor.friction;
      char needed[64];
      std::snprintf(needed, sizeof needed, "it needs a floor of mu %.2f or more", std::ceil(100.0 * 2.05 * use * mu) / 100.0);
      EXPECT_NE(r.err.find(needed), std::string::npos) << r.err;
    }
    return;
  }
  EXPECT_FALSE(s["robot"]["fell"].get<bool>());
  // The grip and its mode where the family sets none: the preflight's.
  EXPECT_EQ(s["preflight"]["grip"]["source"], "derived");
  EXPECT_EQ(s["preflight"]["grip_mode"]["source"], "derived");
  EXPECT_EQ(s["preflight"]["grip_mode"]["both_hands"].get<bool>(), w.both_hands);
  // No chatter: the margins' ripple check on each hand, and every component's per-tick change.
  for (const char* c : {"margins: hand force ripple: right hand", "margins: hand force ripple: left hand"}) {
    bool found = false;
    for (const auto& k : s["checks"])
      if (k["name"] == c) {
        found = true;
        EXPECT_TRUE(k["passed"].get<bool>()) << c << ": " << k["value"];
      }
    EXPECT_TRUE(found) << c;
  }
  const auto tr = models::read_trace_file(out / "trace.csv");
  const auto& phase = tr.column(models::kPhaseColumn);
  const auto sequence = [&](std::size_t i) { return phase[i] == static_cast<double>(models::kPhaseSequenceCode); };
  for (const char* c : {"rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz"}) {
    const auto& f = tr.column(c);
    std::vector<double> change;
    for (std::size_t i = 1; i < tr.rows(); ++i)
      if (sequence(i) && sequence(i - 1)) change.push_back(std::abs(f[i] - f[i - 1]));
    EXPECT_LT(quantile(change, 0.95), kPerTickChange_N) << c;
  }
  // The balancing point (the controller's, from its wrist sensors) about the soles' centre.
  const auto &px = tr.column("ps_ctrl_x"), &py = tr.column("ps_ctrl_y");
  const auto &lx = tr.column("lf_x"), &ly = tr.column("lf_y"), &rx = tr.column("rf_x"), &ry = tr.column("rf_y");
  std::vector<double> off;
  for (std::size_t i = 0; i < tr.rows(); ++i)
    if (sequence(i)) off.push_back(std::hypot(px[i] - 0.5 * (lx[i] + rx[i]), py[i] - 0.5 * (ly[i] + ry[i])));
  EXPECT_LT(quantile(off, 0.99), w.ps_bound_m);
}

INSTANTIATE_TEST_SUITE_P(Family, ClosedLoopFamily, ::testing::ValuesIn(kVerdicts),
                         [](const ::testing::TestParamInfo<Verdict>& i) { return std::string(i.param.box); });

}  // namespace
}  // namespace pivotal
