// Identification on robot-like logs (issue 27, acceptance 1): never confidently wrong. The
// family's simulated boxes (tests/data/family/ 01-08, simulated by the Family tests with the
// default controllers: calm runs) and four of them simulated here with the IK's full
// Gauss-Newton step (the loop issue 26 found chattering: a limit cycle at the control rate,
// hands slipping, the box rocking on its corners), each made into what a robot logs
// (tests/degrade.h: no force plate, no contact point, 100 Hz, 1 % of rows dropped, +-2 ms
// jitter, 0.5 N wrist noise, a 1.5 N wrist bias, 1 mm / 0.5 deg pose noise, on Simbody's
// compliant floor), with and without the palm couples: 24 logs. On every one, no value
// identify reports (the mass, a CoM component, a first moment) is more than 4 of its sigma
// from the truth, the closed form is a diagnostic only, and the counts of what is reported
// are pinned as measured (2026-12-22); and margins finds no friction failure on the calm
// runs' logs that their full traces do not have.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "degrade.h"
#include "pivotal/analysis/margins.h"
#include "pivotal/estimation/identify.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"
#include "pivotal/sim/simulation.h"
#include "support.h"

namespace pivotal {
namespace {

namespace fs = std::filesystem;
using estimation::IdentifySummary;

constexpr double kMaxSigmas = 4.0;  // the bound on |estimate - truth| / sigma

struct Source {
  std::string name;
  models::Scenario scenario;
  models::Trace trace;
};

models::Scenario family_scenario(const std::string& box) {
  return models::load_scenario(testing::source_path("tests/data/family/" + box + ".yaml"));
}

// A robot that logs forces only (3-axis wrist sensors, or the moments not recorded).
models::Trace without_couples(models::Trace t) {
  for (const char* c : {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"}) {
    const int i = t.find(c);
    if (i < 0) continue;
    t.names.erase(t.names.begin() + i);
    t.columns.erase(t.columns.begin() + i);
  }
  return t;
}

struct Score {
  std::string name;
  int reported = 0, quantities = 0;
  double worst_sigmas = 0.0;  // the largest |error| / sigma of a reported value
  bool mass = false, com_horizontal = false;
  std::string withheld_why;
};

Score score(const std::string& name, const IdentifySummary& r, const models::BoxObject& truth) {
  Score s;
  s.name = name;
  const auto judge = [&](const std::optional<double>& value, double sigma, double true_value, const std::string& what) {
    ++s.quantities;
    if (!value) return;
    ++s.reported;
    const double z = std::abs(*value - true_value) / sigma;
    s.worst_sigmas = std::max(s.worst_sigmas, z);
    EXPECT_LE(z, kMaxSigmas) << name << ": " << what << " " << *value << " +- " << sigma << " against " << true_value;
  };
  const auto& est = r.robust;
  judge(est.mass.value, est.mass.std, truth.mass_kg, "M");
  for (std::size_t k = 0; k < 3; ++k)
    judge(est.com.value[k], est.com.std[k], truth.p_OOcm_O(static_cast<Eigen::Index>(k)), std::string("c_") + "xyz"[k]);
  for (const auto& fm : est.first_moments) {
    const Eigen::Vector3d h = truth.mass_kg * (truth.p_OOcm_O - models::vertex_position_O(truth, fm.vertex));
    for (std::size_t k = 0; k < 3; ++k)
      judge(fm.value.value[k], fm.value.std[k], h(static_cast<Eigen::Index>(k)),
            std::string("M (c - v)_") + "xyz"[k] + " about " + std::string(models::to_string(fm.vertex)));
  }
  s.mass = est.mass.value.has_value();
  s.com_horizontal = est.com.value[0] && est.com.value[1];
  if (!s.mass) s.withheld_why = est.mass.reason;
  // The closed form is shown beside the estimate, never as one.
  EXPECT_TRUE(r.closed_form.diagnostic) << name;
  EXPECT_FALSE(r.closed_form.mass.identifiable) << name;
  for (std::size_t k = 0; k < 3; ++k) EXPECT_FALSE(r.closed_form.com.component_identifiable[k]) << name;
  return s;
}

TEST(IdentifyRobotLogs, NoReportedValueIsConfidentlyWrong) {
  std::vector<Source> calm, chattering;
  for (const char* box : {"box_01", "box_02", "box_03", "box_04", "box_05", "box_06", "box_07", "box_08"}) {
    const fs::path trace = fs::path(PIVOTAL_FAMILY_WORK) / box / "sim" / "trace.csv";
    ASSERT_TRUE(fs::exists(trace)) << trace << ": the Family tests simulate it";
    calm.push_back({box, family_scenario(box), models::read_trace_file(trace)});
  }
  // Chattering: the full step (sim/simulation.h ik_step_fraction 1). Measured: box_01 and
  // box_09 ripple 20-31 N from tick to tick but hold the box; box_05 and box_06 lift it off
  // the floor and slide it (ripple 94-137 N).
  for (const char* box : {"box_01", "box_05", "box_06", "box_09"}) {
    sim::SimulationOptions o;
    o.ik_step_fraction = 1.0;
    const models::Scenario sc = family_scenario(box);
    const sim::SimulationResult r = sim::simulate(sc, o);
    ASSERT_FALSE(r.failed) << box << ": " << r.failure;
    chattering.push_back({std::string(box) + " chattering", sc, r.trace});
  }
  std::vector<Score> scores;
  std::vector<Source> calm_logs;  // the calm runs' robot-like logs, for the margins below
  std::uint64_t seed = 0;
  const fs::path logs = fs::path(PIVOTAL_FAMILY_WORK) / "robot_logs";
  fs::create_directories(logs);
  std::ofstream index(logs / "index.csv");
  index << "log,scenario\n";
  for (const auto* set : {&calm, &chattering})
    for (const Source& src : *set)
      for (const bool couples : {true, false}) {
        testing::DegradeOptions o;
        o.seed = ++seed;
        models::Trace log = testing::degrade_to_hardware_log(src.trace, o);
        if (!couples) log = without_couples(std::move(log));
        log.source = src.name + (couples ? "" : " (no couples)");
        // Kept for a look with the command line (`pivotal identify LOG --scenario ...`).
        std::string file = log.source;
        for (char& c : file)
          if (c == ' ' || c == '(' || c == ')') c = '_';
        models::write_trace_file(logs / (file + ".csv"), log);
        index << file << ".csv," << src.scenario.source << "\n";
        const IdentifySummary r = estimation::identify_object(log, src.scenario);
        if (set == &calm) calm_logs.push_back({log.source, src.scenario, log});
        EXPECT_EQ(r.hand_couples_logged, couples);
        EXPECT_EQ(r.couples.warning.empty(), couples) << log.source << ": " << r.couples.warning;
        scores.push_back(score(log.source, r, src.scenario.object));
      }
  int reported = 0, quantities = 0, calm_mass = 0, calm_horizontal = 0, chattering_withheld = 0;
  std::printf("%-28s %9s %10s  %s\n", "log", "reported", "worst z", "withheld: why");
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const Score& s = scores[i];
    std::printf("%-28s %4d / %-3d %9.2f  %s\n", s.name.c_str(), s.reported, s.quantities, s.worst_sigmas,
                s.withheld_why.substr(0, 90).c_str());
    reported += s.reported;
    quantities += s.quantities;
    if (i < 2 * calm.size()) {
      calm_mass += s.mass;
      calm_horizontal += s.com_horizontal;
    } else if (s.reported == 0) {
      ++chattering_withheld;
      // Withheld by one of the checks of the fit against the log, which says so.
      const bool says = s.withheld_why.find("noise scales of the fit") != std::string::npos ||
                        s.withheld_why.find("times the wrist sensors' noise") != std::string::npos ||
                        s.withheld_why.find("without converging") != std::string::npos;
      EXPECT_TRUE(says) << s.name << ": " << s.withheld_why;
    }
  }
  std::printf("reported %d of %d quantities (%.0f %%)\n", reported, quantities, 100.0 * reported / quantities);
  // Every calm log, with the couples or without, reports the mass and the horizontal CoM
  // (the height too, coarse). Of the chattering runs' eight logs five are withheld, each
  // with its reason: box_05's two (the residuals spread 10-12 times the sensors' noise),
  // box_06's (its robust fit did not converge; 5.9 % of the samples beyond 4 noise
  // scales), box_01's with the couples (6.3 % beyond: without that check its c_y was 4.4
  // sigma off); box_01's without the couples and box_09's two are reported.
  EXPECT_EQ(calm_mass, 16);
  EXPECT_EQ(calm_horizontal, 16);
  EXPECT_EQ(chattering_withheld, 5);

  // Advice (issue 27, acceptance 3): box_01's log gives its mass coarse (sigma 3 % of it);
  // the force plate's predicted sigma against that of the same run logged with one (its
  // fo_* kept, with 0.5 N of noise like the wrists'), within 30 %.
  {
    constexpr double kPrediction = 0.3;
    testing::DegradeOptions o;
    o.seed = 1;
    const IdentifySummary without = estimation::identify_object(testing::degrade_to_hardware_log(calm[0].trace, o), calm[0].scenario);
    ASSERT_FALSE(without.robust.mass.precise) << without.robust.mass.reason;
    const auto plate = std::find_if(without.advice.begin(), without.advice.end(),
                                    [](const IdentifySummary::Advice& a) { return a.addition.find("force plate") != std::string::npos; });
    ASSERT_NE(plate, without.advice.end());
    o.drop_simulator_columns = false;
    models::Trace with = testing::degrade_to_hardware_log(calm[0].trace, o);
    for (std::size_t c = with.names.size(); c-- > 0;)
      if (with.names[c].rfind("vtx_", 0) == 0 || with.names[c].find("_true_") != std::string::npos) {
        with.names.erase(with.names.begin() + static_cast<long>(c));
        with.columns.erase(with.columns.begin() + static_cast<long>(c));
      }
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, o.force_noise_N);
    for (const char* f : {"fo_fx", "fo_fy", "fo_fz"})
      for (double& v : with.columns[static_cast<std::size_t>(with.find(f))]) v += noise(rng);
    const IdentifySummary r = estimation::identify_object(with, calm[0].scenario);
    ASSERT_TRUE(r.floor_force_logged);
    ASSERT_TRUE(r.robust.mass.value) << r.robust.mass.reason;
    std::printf("box_01: sigma(M) %.4f kg without a plate; predicted with one %.4f, achieved %.4f\n", without.robust.mass.std,
                plate->sigma[0], r.robust.mass.std);
    EXPECT_NEAR(plate->sigma[0], r.robust.mass.std, kPrediction * r.robust.mass.std);
  }

  // Margins on the calm runs' logs (issue 27, acceptance 4): no friction check fails that
  // the full trace passes (before the shared tare and the contact hysteresis, a free hand's
  // 1.5 N wrist bias read as a slide in 7 of 8), each against the scenario it ran (04 and
  // 08 on the Family tests' floors).
  const auto friction_failures = [](const analysis::MarginsSummary& m) {
    std::set<std::string> f;
    for (const Check& c : m.checks)
      if (!c.passed && c.name.find("friction") != std::string::npos) f.insert(c.name);
    return f;
  };
  for (std::size_t b = 0; b < calm.size(); ++b) {
    const fs::path floor = fs::path(PIVOTAL_FAMILY_WORK) / (calm[b].name + "_floor.yaml");
    const models::Scenario sc = fs::exists(floor) ? models::load_scenario(floor.string()) : calm[b].scenario;
    const std::set<std::string> full = friction_failures(analysis::compute_margins(calm[b].trace, sc));
    EXPECT_TRUE(full.empty()) << calm[b].name << ": " << *full.begin();
    for (std::size_t k = 2 * b; k < 2 * b + 2; ++k)
      for (const std::string& f : friction_failures(analysis::compute_margins(calm_logs[k].trace, sc)))
        EXPECT_TRUE(full.count(f)) << calm_logs[k].name << ": " << f << " fails where the full trace's holds";
  }
}

}  // namespace
}  // namespace pivotal
