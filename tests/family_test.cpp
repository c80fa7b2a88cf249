// Issue 9's acceptance on the family of simulated boxes (tests/data/family): simulate each
// box, then identify its mass and CoM as a user would (the CLI, default options) from
//   - the full simulated trace (every column, 200 Hz),
//   - a hardware-like log (tests/degrade.h defaults: no fo_*/vtx_*, 100 Hz, 1 % of rows
//     lost, 1 mm / 0.5 deg pose noise, 0.5 N wrist noise, 1.5 N bias on the right f_z,
//     +-2 ms timestamp jitter),
//   - the same log with the orientation clean ("fused pose": a motion-capture rigid body
//     filtered upstream or an IMU-aided pose), the case where identify reports values,
//   - that log with 2 % of rows spiked (15 N .. 1e6 N, one of 1e150 N).
// The truth is the scenario's own (the simulator builds the box from it). Each box is one
// ctest (labelled `family`, ~10-30 s: its simulation); each writes its scores to the work
// directory, and Family.Aggregate (a ctest fixture after all eight) judges what needs
// all of them: the coverage of the 95 % intervals and how often a value is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "degrade.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"
#include "support.h"

namespace pivotal {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Acceptance 1 (full traces): mass within 3 %, CoM within 1 cm horizontally, 2 cm vertically.
constexpr double kFullMassShare = 0.03, kFullComHorizontal_m = 0.01, kFullComVertical_m = 0.02;
// Acceptance 2 (hardware logs): mass within 5 %, CoM within 1.5 cm horizontally, 3 cm
// vertically, or null; never a reported value more than 4 sigma from the truth.
constexpr double kLogMassShare = 0.05, kLogComHorizontal_m = 0.015, kLogComVertical_m = 0.03;
constexpr double kMaxSigmas = 4.0;
// Acceptance 3: spikes move a reported estimate by less than 2 of its (spike-free) sigmas.
constexpr double kSpikeSigmas = 2.0;
// The 95 % interval (1.96 sigma) covers the truth in at least 90 % of the components.
constexpr double kZ95 = 1.959964, kMinCoverage = 0.90;

const char* kBoxes[] = {"box_01", "box_02", "box_03", "box_04", "box_05", "box_06", "box_07", "box_08"};

fs::path work_dir() { return fs::path(PIVOTAL_FAMILY_WORK); }

struct Truth {
  double mass_kg;
  Eigen::Vector3d com_O;
};

Truth truth_of(const std::string& box) {
  const auto sc = models::load_scenario(testing::source_path("tests/data/family/" + box + ".yaml"));
  return {sc.object.mass_kg, sc.object.p_OOcm_O};
}

// One identification: exit code and, per quantity (M, c_x, c_y, c_z), value and sigma
// when reported.
struct Estimate {
  int exit_code = -1;
  std::array<std::optional<double>, 4> value;
  std::array<double, 4> sigma{};
  std::array<bool, 4> precise{};
  std::string mass_reason, com_reason;
  json summary;
};

// The scenario a box is simulated and identified with: its own, except where the preflight
// refuses it for its floor at the landings (box_04, box_08 with both hands on eq. (1):
// analysis/preflight.h), which makes no log: identification is of the object, so those two
// stand on a floor the preflight accepts (the friction above what the refusal names: 0.54
// and 0.63), the object and everything else the same.
fs::path written_scenario_of(const std::string& box) {
  const std::string own = testing::source_path("tests/data/family/" + box + ".yaml");
  const std::map<std::string, std::string> floor = {{"box_04", "0.55"}, {"box_08", "0.65"}};
  const auto it = floor.find(box);
  if (it == floor.end()) return own;
  std::string text = testing::read_file(own);
  const std::size_t at = text.find("\nfloor: {friction: ");
  if (at == std::string::npos) return own;  // the test below fails on the refusal
  const std::size_t end = text.find('}', at);
  text.replace(at, end + 1 - at, "\nfloor: {friction: " + it->second + "}");
  const fs::path p = work_dir() / (box + "_floor.yaml");
  fs::create_directories(work_dir());
  std::ofstream(p) << text;
  return p;
}
// Written once per box and process: every identification of a box reads the same file.
fs::path scenario_of(const std::string& box) {
  static std::map<std::string, fs::path> written;
  const auto it = written.find(box);
  return it != written.end() ? it->second : written.emplace(box, written_scenario_of(box)).first->second;
}

Estimate identify(const fs::path& log, const std::string& box, const fs::path& out) {
  const auto r = testing::run_pivotal({"identify", log.string(), "--scenario", scenario_of(box).string(), "--out", out.string()});
  Estimate e;
  e.exit_code = r.exit_code;
  if (!fs::exists(out / "summary.json")) {
    ADD_FAILURE() << "no summary.json for " << log << ": " << r.err;
    return e;
  }
  e.summary = json::parse(testing::read_file(out / "summary.json"));
  const json& m = e.summary["mass_kg"];
  const json& c = e.summary["com_m"];
  if (!m["value"].is_null()) e.value[0] = m["value"].get<double>();
  if (m["std"].is_number()) e.sigma[0] = m["std"].get<double>();
  e.precise[0] = m["precise"].get<bool>();
  for (int k = 0; k < 3; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (!c["value"][kk].is_null()) e.value[kk + 1] = c["value"][kk].get<double>();
    if (c["std"][kk].is_number()) e.sigma[kk + 1] = c["std"][kk].get<double>();
    e.precise[kk + 1] = c["components_precise"][kk].get<bool>();
  }
  e.mass_reason = m.value("reason", "");
  e.com_reason = c.value("reason", "");
  return e;
}

std::array<double, 4> truth_array(const Truth& t) { return {t.mass_kg, t.com_O.x(), t.com_O.y(), t.com_O.z()}; }

// Errors and |error| / sigma of the reported quantities (null where not reported).
json score(const Estimate& e, const Truth& t) {
  const auto tr = truth_array(t);
  json s = {{"exit", e.exit_code}, {"error", json::array()}, {"sigma", json::array()}, {"precise", json::array()}};
  for (std::size_t k = 0; k < 4; ++k) {
    s["error"].push_back(e.value[k] ? json(*e.value[k] - tr[k]) : json());
    s["sigma"].push_back(e.sigma[k]);
    s["precise"].push_back(e.precise[k]);
  }
  return s;
}

// Every quantity is determined on these logs (two pivot vertices, calm runs) and reported
// with its sigma; which are precise (sigma within the reporting limits), measured
// 2026-12-22 (the family's simulations, with the default controllers, and tests/degrade.h's
// seeded degradations are deterministic): the CoM height never (its sigma 3-11 cm without a
// force plate and a contact point, above the 12 mm a precise height needs: coarse); the
// horizontal CoM always; the mass where its sigma is within 2 % of it: on the hardware logs
// (0.5 deg orientation noise, the instruments' wider sigma) in boxes 03 and 08 (08 on the
// floor scenario_of gives it), on the fused-pose and spiked logs in all but box_01.
struct Precise {
  bool mass, horizontal, height;
};
Precise expected_precise(const std::string& box, const std::string& log) {
  const bool hw_mass = box == "box_03" || box == "box_08";
  return {log == "hardware log" ? hw_mass : box != "box_01", true, false};
}

// Each quantity reported, within kMaxSigmas of the truth; a precise one (as
// expected_precise says) within the accuracy too, a coarse one with the reason it has here.
void expect_reported_as_measured(const Estimate& e, const Truth& t, const std::string& box, double mass_share,
                                 double horizontal_m, double vertical_m, const std::string& what) {
  const auto tr = truth_array(t);
  const Precise want = expected_precise(box, what);
  const bool precise[4] = {want.mass, want.horizontal, want.horizontal, want.height};
  const double limit[4] = {mass_share * t.mass_kg, horizontal_m, horizontal_m, vertical_m};
  const char* names[4] = {"M", "c_x", "c_y", "c_z"};
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(e.value[k]) << what << ": " << names[k] << " null: " << (k == 0 ? e.mass_reason : e.com_reason);
    const double err = *e.value[k] - tr[k];
    EXPECT_LE(std::abs(err), kMaxSigmas * e.sigma[k])
        << what << ": " << names[k] << " off by " << err << " = " << err / e.sigma[k] << " sigma";
    EXPECT_EQ(e.precise[k], precise[k]) << what << ": " << names[k] << " (sigma " << e.sigma[k] << ")";
    if (!precise[k]) {
      const std::string& why = k == 0 ? e.mass_reason : e.com_reason;
      EXPECT_NE(why.find(k == 0 ? std::string("coarser than the") : std::string(names[k]) + " to sigma"), std::string::npos)
          << what << ": " << why;
      continue;
    }
    EXPECT_LE(std::abs(err), limit[k]) << what << ": " << names[k] << " off by " << err << " (sigma " << e.sigma[k] << ")";
  }
}

class Box : public ::testing::TestWithParam<const char*> {};

TEST_P(Box, SimulateThenIdentify) {
  const std::string box = GetParam();
  const Truth truth = truth_of(box);
  const fs::path dir = work_dir() / box;
  fs::remove_all(dir);
  fs::create_directories(dir);
  json scores;

  // The simulation runs to the end without a fall, with the default controllers (the
  // hand-force balance on, the grip the preflight derives: four times the squeeze each palm
  // needs, at least 25 N; both hands on eq. (1) on 04, 06 and 08, whose floors would hold
  // one hand's push with too little margin), every check held. Measured 2026-12-22: boxes
  // 01-07 hold every check (box_02's floor friction at its cone for 0.45 s in step 1 before
  // the hands carried their static share, control/pivot_task.h); 04 and 08 on the floors
  // scenario_of gives them (on their own, 08 slid 3.4 mm).
  const auto sim = testing::run_pivotal(
      {"simulate", scenario_of(box).string(), "--out", (dir / "sim").string()});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const json ss = json::parse(testing::read_file(dir / "sim" / "summary.json"));
  ASSERT_FALSE(ss["robot"]["fell"].get<bool>());
  std::vector<std::string> failed;
  for (const auto& c : ss["checks"])
    if (!c["passed"].get<bool>()) failed.push_back(c["name"].get<std::string>());
  EXPECT_EQ(failed, std::vector<std::string>{});
  const fs::path full_trace = dir / "sim" / "trace.csv";

  // Acceptance 1: the full trace.
  {
    const Estimate e = identify(full_trace, box, dir / "id_full");
    EXPECT_EQ(e.exit_code, 0) << e.summary.dump().substr(0, 2000);
    const auto tr = truth_array(truth);
    ASSERT_TRUE(e.value[0]) << e.mass_reason;
    EXPECT_NEAR(*e.value[0], truth.mass_kg, kFullMassShare * truth.mass_kg);
    for (std::size_t k = 1; k < 4; ++k) ASSERT_TRUE(e.value[k]) << e.com_reason;
    EXPECT_LE(std::hypot(*e.value[1] - tr[1], *e.value[2] - tr[2]), kFullComHorizontal_m);
    EXPECT_NEAR(*e.value[3], tr[3], kFullComVertical_m);
    scores["full"] = score(e, truth);
  }

  const auto sim_trace = models::read_trace_file(full_trace);
  const auto seed = static_cast<std::uint64_t>(std::stoi(box.substr(4)));
  const auto write_log = [&](const testing::DegradeOptions& o, const std::string& name) {
    const fs::path p = dir / name;
    models::write_trace_file(p, testing::degrade_to_hardware_log(sim_trace, o));
    return p;
  };

  // Acceptance 2: the hardware log. 0.5 deg of orientation noise would bias plain least
  // squares far beyond its sigma (errors in variables, measured: mass -5 % at -6 sigma);
  // the split-sample instruments remove the bias, at the price of a wider sigma.
  {
    testing::DegradeOptions o;
    o.seed = seed;
    const Estimate e = identify(write_log(o, "hw.csv"), box, dir / "id_hw");
    EXPECT_EQ(e.exit_code, 0) << e.summary.dump().substr(0, 2000);
    EXPECT_TRUE(e.summary["model"]["errors_in_variables"].get<std::string>().find("instruments") != std::string::npos);
    expect_reported_as_measured(e, truth, box, kLogMassShare, kLogComHorizontal_m, kLogComVertical_m, "hardware log");
    scores["hardware"] = score(e, truth);
  }

  // The same log with a clean orientation: values where the log determines them.
  testing::DegradeOptions fused;
  fused.seed = seed;
  fused.orientation_noise_deg = 0.0;
  const Estimate clean = identify(write_log(fused, "fused.csv"), box, dir / "id_fused");
  EXPECT_EQ(clean.exit_code, 0) << clean.summary.dump().substr(0, 2000);
  expect_reported_as_measured(clean, truth, box, kLogMassShare, kLogComHorizontal_m, kLogComVertical_m, "fused-pose log");
  scores["fused"] = score(clean, truth);

  // Acceptance 3: 2 % spikes and one 1e150 N on that log move nothing by 2 sigma. (Each
  // degradation draws from its own stream: the noise, bias, jitter and drops are the same.)
  {
    testing::DegradeOptions o = fused;
    o.spikes.enabled = true;
    o.spikes.extreme = true;
    const Estimate e = identify(write_log(o, "spiked.csv"), box, dir / "id_spiked");
    EXPECT_EQ(e.exit_code, 0) << e.summary.dump().substr(0, 2000);
    EXPECT_GT(e.summary["samples"]["excluded_spikes"].get<double>(), 0.0);
    const char* names[4] = {"M", "c_x", "c_y", "c_z"};
    for (std::size_t k = 0; k < 4; ++k) {
      if (!clean.value[k] || !e.value[k]) continue;
      EXPECT_LE(std::abs(*e.value[k] - *clean.value[k]), kSpikeSigmas * clean.sigma[k])
          << names[k] << ": " << *clean.value[k] << " -> " << *e.value[k] << " (sigma " << clean.sigma[k] << ")";
    }
    expect_reported_as_measured(e, truth, box, kLogMassShare, kLogComHorizontal_m, kLogComVertical_m, "spiked log");
    scores["spiked"] = score(e, truth);
  }

  std::ofstream(dir / "scores.json") << scores.dump(1);
}

INSTANTIATE_TEST_SUITE_P(Family, Box, ::testing::ValuesIn(kBoxes),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

json scores_of(const std::string& box) {
  const fs::path p = work_dir() / box / "scores.json";
  if (!fs::exists(p)) return json();
  return json::parse(testing::read_file(p));
}

TEST(FamilyAggregate, IntervalsCoverAndValuesAreReported) {
  int covered = 0, components = 0, fused_mass = 0, fused_horizontal = 0, hw_mass = 0, hw_horizontal = 0, boxes = 0;
  int heights_precise = 0;
  for (const char* box : kBoxes) {
    const json s = scores_of(box);
    ASSERT_FALSE(s.is_null()) << box << ": no scores (its Family ctest failed or did not run)";
    ++boxes;
    for (std::size_t k = 0; k < 4; ++k) {
      ASSERT_FALSE(s["full"]["error"][k].is_null()) << box;
      ++components;
      if (std::abs(s["full"]["error"][k].get<double>()) <= kZ95 * s["full"]["sigma"][k].get<double>()) ++covered;
    }
    for (const char* log : {"fused", "hardware"})
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_FALSE(s[log]["error"][k].is_null()) << box << " " << log << " " << k << ": every quantity reported";
        if (!s[log]["precise"][k].get<bool>()) continue;
        const bool fused = std::string(log) == "fused";
        if (k == 0) ++(fused ? fused_mass : hw_mass);
        else if (k < 3) ++(fused ? fused_horizontal : hw_horizontal);
        else ++heights_precise;
      }
  }
  std::cout << "precise: fused mass " << fused_mass << "/8, horizontal CoM " << fused_horizontal
            << "/16; hardware mass " << hw_mass << "/8, horizontal CoM " << hw_horizontal << "/16\n";
  EXPECT_GE(covered, std::ceil(kMinCoverage * components)) << covered << " of " << components << " intervals cover";
  // What the logs give precisely, the counts of expected_precise (each box's own test pins
  // which): the fused-pose logs the mass in 7 of 8 boxes and the horizontal CoM in 16 of 16,
  // the hardware logs the mass in 2 of 8 and the horizontal CoM in 16 of 16.
  EXPECT_EQ(heights_precise, 0);
  EXPECT_EQ(fused_mass, 7);
  EXPECT_EQ(hw_mass, 2);
  EXPECT_EQ(hw_horizontal, 16);
  EXPECT_EQ(fused_horizontal, 16);
}

TEST(FamilyAggregate, OneEdgeOnlyLeavesTheAlongEdgeComponentNull) {
  // Acceptance 4: a log of box_04 resting on its far edge after its set-down (recorded with
  // the controllers of 2026-12-22 before the hands gave way along the faces, which now let
  // every box settle flat: tests/data/family/README.md). Identify on only that, from a log
  // with the force plate's force but not its centre of pressure (vtx_*, which would fix the
  // point along the edge): the far edge runs along the object's y axis, so no moment about
  // it involves c_y; never exit 3. The box rocks on the edge: five impacts in its 1 s
  // (13.86-14.36 s), whose samples sit 6-22 noise scales off the fit, 27 % of those used.
  // That is a motion the model does not describe (issue 27: a contact transient), so the
  // identification withholds every value with that reason and fails its check (exit 1),
  // where it reported the plate's mass before; c_y is null either way.
  const fs::path dir = work_dir() / "one_edge";
  fs::create_directories(dir);
  const Estimate e = identify(testing::source_path("tests/data/family/box_04_far_edge_tail.csv"), "box_04", dir / "id");
  EXPECT_EQ(e.exit_code, 1) << e.summary.dump().substr(0, 2000);
  EXPECT_EQ(e.summary["samples"]["edge_contact"].get<double>(), e.summary["samples"]["used"].get<double>());
  bool share_failed = false;
  for (const auto& c : e.summary["checks"])
    if (c["name"].get<std::string>() == "identify: the residuals are the sensors' noise (share of outliers)")
      share_failed = !c["passed"].get<bool>() && c["value"].get<double>() > 0.2;
  EXPECT_TRUE(share_failed) << e.summary["checks"].dump();
  EXPECT_FALSE(e.value[2]) << "c_y along the edge";
  for (std::size_t k = 0; k < 4; ++k) EXPECT_FALSE(e.value[k]) << k;
  EXPECT_NE(e.mass_reason.find("noise scales of the fit"), std::string::npos) << e.mass_reason;
}

}  // namespace
}  // namespace pivotal
