// The simulated robot: it stands, its soles carry its weight, its centre of pressure
// stays inside its soles (judged by the analysis library's support polygon, a second
// code path), and its trace passes the trace reader.
#include <gtest/gtest.h>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/support.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/error.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/scenario.h"
#include "pivotal/sim/simulation.h"
#include "support.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace pivotal::models {
namespace {
using namespace pivotal::sim;  // the simulation under test

constexpr double kWeightTolerance = 0.005;  // acceptance: sole forces = weight within 0.5 %

TEST(SimRobot, BuiltInModelIsHrp2Class) {
  const RobotModel& m = builtin_robot();
  EXPECT_EQ(m.actuated().size(), 30u);
  EXPECT_NEAR(m.mass_kg, 58.0, 0.05);
  EXPECT_GT(m.sole_size_m.minCoeff(), 0.1);
}

TEST(SimRobot, StandsTenSecondsOnItsSoles) {
  SimulationOptions o;
  o.task = SimulationTask::Stand;
  o.duration_s = 10.0;
  const SimulationResult r = simulate(paper_scenario(), o);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_FALSE(r.fell) << r.fell_reason << " at " << r.fell_t_s;
  EXPECT_NEAR(r.sim_s, 10.0, 1e-9);
  const Trace& t = r.trace;
  const double weight = builtin_robot().mass_kg * kStandardGravity_mps2;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (t.column("t")[i] >= 9.0) sum += t.column("lf_fz")[i] + t.column("rf_fz")[i], ++n;
  EXPECT_NEAR(sum / n, weight, kWeightTolerance * weight);
  // The CoP inside the soles at every sample.
  const Eigen::Vector2d sole = builtin_robot().sole_size_m;
  double worst = 1e9;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::array<analysis::SolePlacement, 2> feet = {
        analysis::SolePlacement{{t.column("lf_x")[i], t.column("lf_y")[i]}, t.column("lf_yaw")[i], t.column("lf_contact")[i] > 0},
        analysis::SolePlacement{{t.column("rf_x")[i], t.column("rf_y")[i]}, t.column("rf_yaw")[i], t.column("rf_contact")[i] > 0}};
    worst = std::min(worst, analysis::signed_margin(analysis::support_polygon(feet, sole),
                                                    {t.column("zmp_x")[i], t.column("zmp_y")[i]}).signed_distance_m);
  }
  EXPECT_GT(worst, 0.0);
  // The CoP settles under the CoM (quasi-static): within 2 mm over the last second.
  const std::size_t last = t.rows() - 1;
  EXPECT_NEAR(t.column("zmp_x")[last], t.column("com_x")[last], 0.002);
  EXPECT_NEAR(t.column("zmp_y")[last], t.column("com_y")[last], 0.002);
}

}  // namespace
}  // namespace pivotal::models

namespace pivotal::models {
namespace {
using namespace pivotal::sim;  // the simulation under test

double max_difference(const Trace& a, const Trace& b, std::initializer_list<const char*> cols) {
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.rows(), b.rows()); ++i)
    for (const char* c : cols) d = std::max(d, std::abs(a.column(c)[i] - b.column(c)[i]));
  return d;
}

TEST(SimRobot, SimbodyAndCvodeAgreeOnARobotStandingBesideTheBox) {
  // Two independent error-controlled BDF codes, Simbody's CPodes and SUNDIALS' CVODE
  // (through the shim), on the same system for 2 s. Each keeps its local error within
  // the accuracy (1e-4 relative; absolute 1e-6 on positions, 1e-5 on velocities for
  // CVODE, Simbody's own unit weights for CPodes); over a well-damped standing motion the
  // global difference stays within a few times the absolute tolerance on a 1 m scale:
  // 1e-5 m. At ten times tighter accuracy the difference must shrink (convergence).
  SimulationOptions o;
  o.task = SimulationTask::StandWithBox;
  o.duration_s = 2.0;
  o.accuracy = 1e-4;
  o.integrator = IntegratorKind::CPodes;
  const SimulationResult a = simulate(paper_scenario(), o);
  o.integrator = IntegratorKind::Cvode;
  const SimulationResult b = simulate(paper_scenario(), o);
  ASSERT_FALSE(a.failed) << a.failure;
  ASSERT_FALSE(b.failed) << b.failure;
  ASSERT_EQ(a.trace.rows(), b.trace.rows());
  constexpr double kAgreement_m = 1e-5;
  const double com = max_difference(a.trace, b.trace, {"com_x", "com_y", "com_z"});
  const double box = max_difference(a.trace, b.trace, {"obj_x", "obj_y", "obj_z"});
  EXPECT_LT(com, kAgreement_m);
  EXPECT_LT(box, 10 * kAgreement_m);  // the box rests on four stiff corners: its settling is the stiffest part
  o.accuracy = 1e-5;
  o.integrator = IntegratorKind::CPodes;
  const SimulationResult a2 = simulate(paper_scenario(), o);
  o.integrator = IntegratorKind::Cvode;
  const SimulationResult b2 = simulate(paper_scenario(), o);
  EXPECT_LT(max_difference(a2.trace, b2.trace, {"com_x", "com_y", "com_z"}), com);
}

}  // namespace
}  // namespace pivotal::models

namespace pivotal::models {
namespace {
using namespace pivotal::sim;  // the simulation under test

// The built-in URDF with every joint and link renamed to a number (only the frame
// contract's names kept) and every mass and inertia scaled by `scale`; `names` gets the
// renaming (old name -> new name).
std::string renamed_urdf(double scale, std::map<std::string, std::string>& names) {
  std::ifstream in(testing::source_path("models/robots/hrp2_like.urdf"));
  std::stringstream buf;
  buf << in.rdbuf();
  std::string urdf = buf.str();
  const std::set<std::string> contract = {"r_sole", "l_sole", "r_hand_contact", "l_hand_contact",
                                          "r_wrist_ft", "l_wrist_ft", "r_ankle_ft", "l_ankle_ft"};
  std::vector<std::string> list;
  const std::regex named(R"re(<(link|joint) name="([^"]+)")re");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), named); it != std::sregex_iterator(); ++it)
    if (!contract.count((*it)[2].str())) list.push_back((*it)[2].str());
  for (std::size_t k = 0; k < list.size(); ++k) {
    names[list[k]] = "part_" + std::to_string(k);
    urdf = std::regex_replace(urdf, std::regex("\"" + list[k] + "\""), "\"part_" + std::to_string(k) + "\"");
  }
  if (scale == 1.0) return urdf;
  const std::regex scaled(R"re(((?:value|ixx|iyy|izz|ixy|ixz|iyz)=")([-0-9.eE+]+)")re");
  std::string out;
  auto last = urdf.cbegin();
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), scaled); it != std::sregex_iterator(); ++it) {
    const bool mass_or_inertia = (*it)[1].str() != "value=\"" || urdf.compare(static_cast<std::size_t>(it->position()) - 6, 6, "<mass ") == 0;
    out.append(last, urdf.cbegin() + it->position());
    out += (*it)[1].str() + (mass_or_inertia ? std::to_string(std::stod((*it)[2].str()) * scale) : (*it)[2].str()) + "\"";
    last = urdf.cbegin() + it->position() + it->length();
  }
  out.append(last, urdf.cend());
  return out;
}

// The built-in robot profile with its joint names renamed as in `names`.
std::string renamed_profile(const std::map<std::string, std::string>& names) {
  std::ifstream in(testing::source_path("models/robots/hrp2_like.profile.yaml"));
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  for (const auto& [from, to] : names) text = std::regex_replace(text, std::regex("\\b" + from + "\\b"), to);
  return text;
}

// "Any humanoid URDF with the documented frames": the built-in file with every joint and
// link renamed to a number (only the frame contract's names kept) and every mass and
// inertia 1.2 times larger loads, weighs 1.2 x 58 kg and stands on its soles.
TEST(SimRobot, AnotherHumanoidUrdfWithTheDocumentedFramesStands) {
  constexpr double kScale = 1.2;
  std::map<std::string, std::string> names;
  const std::string out = renamed_urdf(kScale, names);
  testing::ScratchDir d;
  const auto path = d.write("other.urdf", out);
  const RobotModel other = load_robot_urdf(path.string());
  EXPECT_EQ(other.actuated().size(), 30u);
  EXPECT_NEAR(other.mass_kg, kScale * builtin_robot().mass_kg, 1e-3);
  EXPECT_EQ(other.links[static_cast<std::size_t>(other.r_hand)].name, "r_hand_contact");
  for (int j : other.actuated()) EXPECT_EQ(other.links[static_cast<std::size_t>(j)].joint.rfind("part_", 0), 0u);
  Scenario sc = paper_scenario();
  sc.robot.use_urdf(path.string());
  SimulationOptions o;
  o.task = SimulationTask::Stand;
  o.duration_s = 3.0;
  const SimulationResult r = simulate(sc, o);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_FALSE(r.fell) << r.fell_reason;
  const Trace& t = r.trace;
  const double weight = other.mass_kg * kStandardGravity_mps2;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (t.column("t")[i] >= 2.0) sum += t.column("lf_fz")[i] + t.column("rf_fz")[i], ++n;
  EXPECT_NEAR(sum / n, weight, kWeightTolerance * weight);
}

}  // namespace
}  // namespace pivotal::models

namespace pivotal::models {
namespace {
using namespace pivotal::sim;  // the simulation under test

// The whole pivot task (contacts made and broken, the box on a vertex, the controller
// every 5 ms), simulated once by each BDF code at accuracy 1e-4 for the tests below.
class PivotTask : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimulationOptions o;
    o.task = SimulationTask::Pivot;
    o.integrator = IntegratorKind::CPodes;
    cpodes_ = new SimulationResult(simulate(paper_scenario(), o));
    o.integrator = IntegratorKind::Cvode;
    cvode_ = new SimulationResult(simulate(paper_scenario(), o));
  }
  static void TearDownTestSuite() {
    delete cpodes_;
    delete cvode_;
  }
  static SimulationResult* cpodes_;
  static SimulationResult* cvode_;
};
SimulationResult* PivotTask::cpodes_ = nullptr;
SimulationResult* PivotTask::cvode_ = nullptr;

TEST_F(PivotTask, SimbodyAndCvodeAgree) {
  // 1 mm: what a user reads off a displacement, and far above either code's local
  // error; two codes through a grip whose friction sticks and slips need not agree closer.
  constexpr double kAgreement_m = 1e-3;
  ASSERT_FALSE(cpodes_->failed) << cpodes_->failure;
  ASSERT_FALSE(cvode_->failed) << cvode_->failure;
  EXPECT_FALSE(cpodes_->fell);
  EXPECT_FALSE(cvode_->fell);
  const auto end = [](const SimulationResult& r, const char* c) { return r.trace.column(c).back(); };
  for (const char* c : {"obj_x", "obj_y", "com_x", "com_y"})
    EXPECT_NEAR(end(*cpodes_, c), end(*cvode_, c), kAgreement_m) << c;
  // With the impedance grip in the loop the controllers must not amplify the integrators'
  // differences (the issue's figures: grip forces within 0.5 N rms, the centre of pressure
  // within 1 mm rms; measured 0.003 N and 0.05 mm).
  constexpr double kGripAgreement_N = 0.5;
  constexpr double kCopAgreement_m = 1e-3;
  const Trace& a = cpodes_->trace;
  const Trace& b = cvode_->trace;
  ASSERT_EQ(a.rows(), b.rows());
  const auto rms = [&](std::initializer_list<const char*> cols) {
    double ss = 0;
    for (std::size_t i = 0; i < a.rows(); ++i)
      for (const char* c : cols) ss += std::pow(a.column(c)[i] - b.column(c)[i], 2);
    return std::sqrt(ss / static_cast<double>(a.rows()));
  };
  EXPECT_LT(rms({"rh_fx", "rh_fy", "rh_fz"}), kGripAgreement_N);
  EXPECT_LT(rms({"lh_fx", "lh_fy", "lh_fz"}), kGripAgreement_N);
  EXPECT_LT(rms({"zmp_x", "zmp_y"}), kCopAgreement_m);
}

// Acceptance of the robot profiles: the same robot under other joint and link names, with
// its profile renamed alike, is the same physics: the whole pivot task gives the same
// trace. 1e-9: nothing but the names differs, so the two runs do the same arithmetic; the
// tolerance only allows for a summation whose order a name could change (none known).
TEST_F(PivotTask, ARenamedHumanoidWithItsOwnProfileRunsTheSameTask) {
  constexpr double kSamePhysics = 1e-9;
  std::map<std::string, std::string> names;
  testing::ScratchDir d;
  const auto urdf = d.write("renamed.urdf", renamed_urdf(1.0, names));
  d.write("renamed.profile.yaml", renamed_profile(names));
  Scenario sc = paper_scenario();
  sc.robot.use_urdf(urdf.string());
  SimulationOptions o;
  o.task = SimulationTask::Pivot;
  o.integrator = IntegratorKind::Cvode;
  const SimulationResult r = simulate(sc, o);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.robot_profile, d.path() / "renamed.profile.yaml");
  const Trace& a = cvode_->trace;
  const Trace& b = r.trace;
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.names.size(), b.names.size());
  for (std::size_t c = 0; c < a.names.size(); ++c) {
    // A joint-angle column carries its joint's name: q_RLEG_JOINT2 is q_part_N there.
    const std::string& n = a.names[c];
    const std::string expected = n.rfind("q_", 0) == 0 ? "q_" + names.at(n.substr(2)) : n;
    ASSERT_EQ(b.names[c], expected);
    double worst = 0.0;
    for (std::size_t i = 0; i < a.rows(); ++i) worst = std::max(worst, std::abs(a.columns[c][i] - b.columns[c][i]));
    EXPECT_LE(worst, kSamePhysics) << n;
  }
  const analysis::MarginsSummary ma = analysis::compute_margins(a, paper_scenario());
  const analysis::MarginsSummary mb = analysis::compute_margins(b, sc);
  EXPECT_NEAR(ma.margin.value, mb.margin.value, kSamePhysics);
}

// Without a profile the renamed robot runs with the documented default and says so.
// The run's budget (issue 14, failure 2) is checked on the task's own timeline before the
// first tick: the stepping pauses the controller adds (which the scenario's check at load
// can only estimate) are counted, and the message names the key and the figures.
TEST(SimRobot, ARunOverItsTickBudgetIsRefusedBeforeItStarts) {
  const Scenario sc = parse_scenario("version: 1\nname: stepping\npivot: {cycles: 3, stepping: true}\n", "stepping.yaml");
  SimulationOptions o;
  o.task = SimulationTask::Pivot;
  o.max_ticks = 1000;
  try {
    (void)simulate(sc, o);
    FAIL() << "ran over its budget";
  } catch (const pivotal::InputError& e) {
    EXPECT_EQ(e.file(), "stepping.yaml");
    EXPECT_EQ(e.line(), 3);
    const std::string what = e.problem();
    std::smatch m;
    std::regex_search(what, m, std::regex("'pivot.cycles': the task's timeline lasts ([0-9.]+) s, ([0-9]+) control ticks"));
    ASSERT_EQ(m.size(), 3u) << e.what();
    const double timeline_s = std::stod(m[1]);
    // Longer than the planned sequence and the settling: the steps' pauses are in it.
    EXPECT_GT(timeline_s, sequence_duration_s(sc) + sc.simulation.settle_s) << e.what();
    EXPECT_EQ(std::stod(m[2]), std::ceil(timeline_s / sc.control.period_s - 1e-9)) << e.what();
  }
}

// Issue 26, acceptance 5: the same robot renamed, with no profile, holds the paper task on
// the profile derived from its URDF (the knees bent, the arms forward, the gains from the
// effort limits: robot_profile.h), and says on stderr and in summary.json what was derived.
// Every check of `pivotal run` is pinned: the derived profile is for a robot like the
// built-in one what the hand-set profile is (measured: 48/48 checks, as with it).
TEST(SimRobot, ARenamedUrdfWithoutAProfileHoldsThePaperTaskOnTheDerivedProfile) {
  std::map<std::string, std::string> names;
  testing::ScratchDir d;
  const auto urdf = d.write("noprofile.urdf", renamed_urdf(1.0, names));
  const auto sc = d.write("s.yaml", "version: 1\nname: noprofile\nrobot: {model: noprofile.urdf}\n");
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"run", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: no robot profile " + (d.path() / "noprofile.profile.yaml").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the legs bent at the knee by 50 deg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(30 of 30 joints"), std::string::npos) << r.err;
  const nlohmann::json s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  EXPECT_TRUE(s["passed"].get<bool>());
  std::size_t held = 0;
  for (const auto& c : s["checks"]) held += c["passed"].get<bool>() ? 1 : 0;
  EXPECT_EQ(held, s["checks"].size());
  EXPECT_GE(held, 40u);  // the whole run's checks (48 measured), not a stage's
  EXPECT_EQ(s["simulate"]["robot_profile"], "derived from the URDF");
}

// One source for the robot: a scenario reads its URDF and profile once, when it is loaded;
// every stage after that (the load-time checks, the simulation) reads that copy. With the
// files gone after loading, they still run, on the profile read then.
TEST(SimRobot, AScenarioReadsItsUrdfOnceAndEveryStageUsesThatCopy) {
  std::map<std::string, std::string> names;
  testing::ScratchDir d;
  const auto urdf = d.write("once.urdf", renamed_urdf(1.0, names));
  const auto profile = d.write("once.profile.yaml", renamed_profile(names));
  const auto yaml = d.write("once.yaml", "version: 1\nrobot: {model: once.urdf}\n");
  const Scenario sc = load_scenario(yaml.string());
  std::filesystem::remove(urdf);
  std::filesystem::remove(profile);
  check_simulation_inputs(sc);
  const Scenario copy = sc;  // a sweep's variation shares the description
  EXPECT_EQ(&copy.robot.robot_model(), &sc.robot.robot_model());
  SimulationOptions o;
  o.task = SimulationTask::Stand;
  o.duration_s = 0.2;
  const SimulationResult r = simulate(copy, o);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_FALSE(r.fell) << r.fell_reason;
  EXPECT_EQ(r.robot_profile, profile.string());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.trace.names.back(), "q_" + copy.robot.robot_model().links[static_cast<std::size_t>(copy.robot.robot_model().actuated().back())].joint);
}

TEST_F(PivotTask, BalancingPointIsTheSimulatedCentreOfPressure) {
  // The paper's claim, checked against the simulated physics: in the quasi-static hold
  // before the sequence (the box gripped at ~25 N per hand) the static balancing point
  // from the robot's CoM and the hand forces (derived eqs. 4-5, analysis/balance.h) is the
  // centre of pressure of the simulated sole forces. 5 mm: the sole pads' compliance and
  // the servos' residual sway (measured: 2.2 mm). Over the tracked sequence, which is not
  // quasi-static, the derived form must still follow the CoP better than the printed one
  // (opposite sign on the f^z term) in rms where the two differ by more than the derived
  // form's quasi-static error (where the hands' vertical forces tell them apart; where those
  // are small the two agree and neither is the better). By how much depends on how much
  // the hands carry: measured 13.2 against 16.6 mm rms over 653 samples; 7.6 against 22 mm
  // over the whole sequence before the hands followed their static share (pivot_task.h),
  // when they carried up to 13 N more. The dynamic phases' own check is the margins'
  // dynamic balancing point against the CoP.
  constexpr double kQuasiStatic_m = 0.005;
  constexpr double kPrintedWorseFactor = 1.0;
  constexpr std::size_t kLeastSamples = 100;  // 0.5 s of the sequence: not a handful
  const SimulationResult& r = *cvode_;
  ASSERT_FALSE(r.failed) << r.failure;
  const analysis::MarginsSummary m = analysis::compute_margins(r.trace, paper_scenario());
  const auto& t = r.trace.column("t");
  const auto& zx = r.trace.column("zmp_x");
  const auto& zy = r.trace.column("zmp_y");
  const double hold_from = r.timeline.sequence_start_s - 0.9 * paper_scenario().simulation.settle_s;
  double worst_hold = 0, ss_derived = 0, ss_printed = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector2d cop(zx[i], zy[i]);
    const double d = (m.series.p_s[i] - cop).norm(), p = (m.series.p_s_printed[i] - cop).norm();
    if (t[i] >= hold_from && t[i] <= r.timeline.sequence_start_s) worst_hold = std::max(worst_hold, d);
    if (t[i] > r.timeline.sequence_start_s && (m.series.p_s[i] - m.series.p_s_printed[i]).norm() > kQuasiStatic_m)
      ss_derived += d * d, ss_printed += p * p, ++n;
  }
  EXPECT_LT(worst_hold, kQuasiStatic_m);
  ASSERT_GT(n, kLeastSamples);
  EXPECT_GT(std::sqrt(ss_printed / n), kPrintedWorseFactor * std::sqrt(ss_derived / n))
      << "rms derived " << std::sqrt(ss_derived / n) << " m, printed " << std::sqrt(ss_printed / n) << " m over " << n;
}

// The grip of eq. (1) is on the hand grasp.impedance.hand names (both with both_hands):
// once closed, an impedance hand's depth into its face moves until its normal force is
// f_d, and a position hand's stays where it stopped closing. Through the settle phase
// (3.5 s: approach, close, settle), the paper's box at rest on the floor.
TEST(SimRobot, TheImpedanceKeysNameTheForceControlledHands) {
  // Acceptance asks 25 +- 2 N before the first step; measured: within 0.1 N.
  constexpr double kSettledGrip_N = 1.0;
  // A depth that moves: the impedance hand backs off the 28 N the closing overshoots to
  // by 0.3-0.5 mm; a position hand's depth does not move at all.
  constexpr double kMoves_m = 1e-4;
  struct Case {
    const char* yaml;
    bool right, left;
  };
  for (const Case& c : {Case{"version: 1\n", true, false},
                        Case{"version: 1\ngrasp: {impedance: {hand: left}}\n", false, true},
                        Case{"version: 1\ngrasp: {impedance: {both_hands: true}}\n", true, true}}) {
    const Scenario sc = parse_scenario(c.yaml, "grip.yaml");
    SimulationOptions o;
    o.task = SimulationTask::Pivot;
    o.duration_s = 3.5;
    const SimulationResult r = simulate(sc, o);
    ASSERT_FALSE(r.failed) << r.failure;
    const Trace& t = r.trace;
    const auto& phase = t.column("phase");
    std::size_t first = t.rows(), last = 0;
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (phase[i] == 2.0) first = std::min(first, i), last = i;
    ASSERT_LT(first, last) << c.yaml;
    for (const auto& [prefix, impedance] : {std::pair{"rh", c.right}, std::pair{"lh", c.left}}) {
      const auto& depth = t.column(std::string(prefix) + "_depth");
      const auto [lo, hi] = std::minmax_element(depth.begin() + static_cast<long>(first), depth.begin() + static_cast<long>(last) + 1);
      // The normal force on a side face of the box at rest: |f_y|.
      const double f = std::abs(t.column(std::string(prefix) + "_fy")[last]);
      if (impedance) {
        EXPECT_GT(*hi - *lo, kMoves_m) << c.yaml << prefix;
        EXPECT_NEAR(f, sc.grasp.impedance.force_N, kSettledGrip_N) << c.yaml << prefix;
      } else {
        EXPECT_EQ(*hi, *lo) << c.yaml << prefix;
      }
    }
  }
}

}  // namespace
}  // namespace pivotal::models
