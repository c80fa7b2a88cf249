// `pivotal` run as a user runs it: files written, summary.json keys of SPEC.md, exit
// codes, and the one-line `pivotal: error: FILE:LINE[:COL]: ...` for every bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <algorithm>
#include <regex>
#include <set>
#include <sstream>
#include <Eigen/Geometry>

#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"
#include "support.h"

namespace pivotal {
namespace {

using testing::read_file;
using testing::run_pivotal;
using testing::ScratchDir;

nlohmann::json summary_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(read_file(dir / "summary.json"));
}

void expect_common_summary_keys(const nlohmann::json& s, const std::string& command) {
  for (const char* k : {"command", "version", "scenario", "inputs", "checks", "passed", "wall_s"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["command"], command);
  ASSERT_TRUE(s["checks"].is_array());
  for (const auto& c : s["checks"])
    for (const char* k : {"name", "value", "limit", "passed"}) EXPECT_TRUE(c.contains(k)) << k;
}

std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Cli, PlanPaperWritesTheThreeFiles) {
  ScratchDir d;
  const auto out = d.path() / "new" / "dir";
  const auto r = run_pivotal({"plan", "paper", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The three files, and nothing half-written beside them.
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"plan.csv", "report.html", "summary.json"}));
  const auto s = summary_of(out);
  expect_common_summary_keys(s, "plan");
  EXPECT_EQ(s["scenario"], "paper");
  EXPECT_TRUE(s["passed"].get<bool>());
  ASSERT_EQ(s["object"]["displacement_m"].size(), 2u);
  EXPECT_NEAR(s["object"]["displacement_m"][0].get<double>(), 0.0906, 1e-4);
  EXPECT_NEAR(s["object"]["final_yaw_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(s["duration_s"], 10.0);
  // plan.csv passes the trace reader with the columns SPEC.md names for it.
  models::TraceReadOptions opt;
  opt.required = models::kObjectPoseColumns;
  opt.required.insert(opt.required.end(), models::kHandPointColumns.begin(), models::kHandPointColumns.end());
  opt.required.insert(opt.required.end(), {"com_obj_x", "com_obj_y", "com_obj_z"});
  const auto tr = models::read_trace_file(out / "plan.csv", opt);
  EXPECT_EQ(tr.rows(), 2001u);
  EXPECT_NEAR(tr.column("com_obj_x").back() - tr.column("com_obj_x").front(),
              s["object"]["displacement_m"][0].get<double>(), 1e-12);
  EXPECT_NE(read_file(out / "report.html").find("\"view\":\"plan\""), std::string::npos);
}

TEST(Cli, InfeasibleSequenceIsAFailedCheckNamingTheStep) {
  ScratchDir d;
  const auto sc = d.write("wrong.yaml",
                          "version: 1\npivot:\n  steps:\n"
                          "    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: -5, duration_s: 1}\n"
                          "    - {type: incline_back, vertex: near-right, angle_deg: 5, duration_s: 1}\n");
  const auto r = run_pivotal({"plan", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto s = summary_of(d.path() / "o");
  EXPECT_FALSE(s["passed"].get<bool>());
  EXPECT_NE(r.err.find("check failed: step 1 (cycle 1, #1) incline near-right: no corner below the floor"),
            std::string::npos)
      << r.err;
}

TEST(Cli, RunDefaultsToThePaperAndChainsTheStages) {
  // Issue 4's tolerance on the identified mass; the simulated object is the scenario's.
  constexpr double kMassShare = 0.03;
  ScratchDir d;
  const auto out = d.path() / "o";
  const auto r = run_pivotal({"run", "--out", out.string()});
  // Every stage passes (issue 11, acceptance 1): the robot stays up, the vertex slides under
  // 1 mm, every contact stays inside its friction cone, the margin is positive.
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"margins.csv", "plan.csv", "report.html", "residuals.csv",
                                                      "summary.json", "trace.csv", "validate.csv"}));
  const auto s = summary_of(out);
  expect_common_summary_keys(s, "run");
  EXPECT_EQ(s["scenario"], "paper");
  EXPECT_TRUE(s["passed"].get<bool>());
  for (const char* k : {"plan", "simulate", "identify", "validate"}) {
    EXPECT_TRUE(s["stages"][k]["ran"].get<bool>()) << k;
    for (const char* key : {"ran", "passed", "files"}) EXPECT_TRUE(s["stages"][k].contains(key)) << k << " " << key;
  }
  EXPECT_TRUE(s["stages"]["plan"]["passed"].get<bool>());
  EXPECT_EQ(s["stages"]["plan"]["files"], nlohmann::json::array({"plan.csv"}));
  for (const char* k : {"plan", "simulate", "identify", "validate"}) EXPECT_TRUE(s["stages"][k]["passed"].get<bool>()) << k;
  for (const auto& c : s["checks"]) EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
  EXPECT_FALSE(s.contains("stages_not_built"));
  // Validated against the paper's figures (models/references/paper_figures.yaml): one
  // check per figure, every one evaluated.
  EXPECT_EQ(s["stages"]["validate"]["files"], nlohmann::json::array({"validate.csv"}));
  EXPECT_EQ(s["validate"]["reference"]["source"], "paper-figures");
  EXPECT_EQ(s["validate"]["comparison"]["figures"].size(), 8u);
  for (const auto& f : s["validate"]["comparison"]["figures"]) EXPECT_TRUE(f["why_not"].is_null()) << f.dump();
  EXPECT_NE(r.err.find("pivotal run: paper: passed"), std::string::npos) << r.err;
  // The plan stage is the plan command's (closed form checked in Independent/Sequences).
  EXPECT_NEAR(s["plan"]["object"]["displacement_m"][0].get<double>(), 0.0906, 1e-4);
  // `run` carries the simulate keys of SPEC.md at its top level.
  for (const char* k : {"object", "robot", "grasp", "balance", "equilibrium", "performance"}) EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_FALSE(s["robot"]["fell"].get<bool>());
  // The object identified from the simulated log is the one that was simulated (3 kg).
  EXPECT_NEAR(s["identify"]["mass_kg"]["value"].get<double>(), 3.0, kMassShare * 3.0);
  EXPECT_NE(read_file(out / "report.html").find("\"view\":\"run\""), std::string::npos);
}

// A run whose identification cannot run is a failed run: before, its summary said
// "passed": true and it exited 0, every check of the stages that ran having held. The
// sequence tilts the box by 0.02 degrees (its far corners rise 0.07 mm, far below any
// pose's accuracy), so it never leaves its bottom face, and about a face the moment
// balance does not determine the centre of mass: no log of it identifies the object.
TEST(Cli, RunWhoseIdentificationFailsFails) {
  ScratchDir d;
  const auto sc = d.write("on-its-face.yaml",
                          "version: 1\nname: on-its-face\npivot:\n  steps:\n"
                          "    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: 0.02, duration_s: 0.2}\n"
                          "    - {type: incline_back, vertex: near-right, angle_deg: -0.02, duration_s: 0.2}\n"
                          "simulation:\n  settle_s: 0.2\n");
  const auto out = d.path() / "o";
  const auto r = run_pivotal({"run", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto s = summary_of(out);
  expect_common_summary_keys(s, "run");
  EXPECT_FALSE(s["passed"].get<bool>());
  for (const char* k : {"plan", "simulate"}) {
    EXPECT_TRUE(s["stages"][k]["ran"].get<bool>()) << k;
    EXPECT_TRUE(s["stages"][k]["passed"].get<bool>()) << k;
    EXPECT_FALSE(s["stages"][k].contains("why")) << k;
  }
  // Identification runs on the face-only log (a log with too little in it is no input
  // error) and fails its checks: the run's verdict fails with it, and says so.
  const auto& id = s["stages"]["identify"];
  EXPECT_TRUE(id["ran"].get<bool>());
  EXPECT_FALSE(id["passed"].get<bool>());
  ASSERT_TRUE(id.contains("why"));
  bool failed_identify_check = false;
  for (const auto& c : s["checks"])
    if (c["name"].get<std::string>().rfind("identify", 0) == 0 && !c["passed"].get<bool>()) failed_identify_check = true;
  EXPECT_TRUE(failed_identify_check);
}

// A run whose robot falls (issue 12, acceptance 4): a 30 kg box inclined 25 degrees with
// the balance off tips the robot over within the incline; the run exits 1, its verdict's
// first sentence is the fall, and the report carries it.
// A 30 kg box inclined 25 deg: the preflight lets it run at a 60 N grip (each palm must
// squeeze 56 N; without the grip set it would derive 223 N, over a hand's 150 N, and refuse
// the task), warning that the controllers want four times the need; the robot falls.
TEST(Cli, RunWhoseRobotFallsSaysSoFirst) {
  ScratchDir d;
  const auto sc = d.write("steep.yaml",
                          "version: 1\nname: steep-incline\nobject: {mass_kg: 30}\ngrasp: {impedance: {force_N: 60}}\n"
                          "control: {balance: false}\npivot:\n  steps:\n"
                          "    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: 25, duration_s: 1}\n"
                          "    - {type: incline_back, vertex: near-right, angle_deg: -25, duration_s: 1}\n");
  const auto out = d.path() / "o";
  const auto r = run_pivotal({"run", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto s = summary_of(out);
  EXPECT_FALSE(s["passed"].get<bool>());
  ASSERT_TRUE(s["robot"]["fell"].get<bool>());
  // It falls during the incline (the sequence starts at 3.5 s, the incline lasts 1 s) or
  // just after it; 30 deg of base tilt is the fall criterion (sim/simulation.h).
  EXPECT_GT(s["robot"]["fell_t_s"].get<double>(), 3.5);
  EXPECT_LT(s["robot"]["fell_t_s"].get<double>(), 6.0);
  const std::string headline = s["headline"].get<std::string>();
  EXPECT_EQ(headline.rfind("The robot fell at t = ", 0), 0u) << headline;
  EXPECT_NE(headline.find("tilted"), std::string::npos) << headline;
  EXPECT_FALSE(s["stages"]["simulate"]["passed"].get<bool>());
  EXPECT_NE(r.err.find("pivotal run: steep-incline: The robot fell at t = "), std::string::npos) << r.err;
  EXPECT_NE(read_file(out / "report.html").find(headline), std::string::npos);
}

// A numerical failure of a stage (SPEC: exit 3): the integrator may take only 3 internal
// steps per control period, which it cannot; the run says so and does not identify.
TEST(Cli, RunWithANumericalFailureExitsThreeAndFails) {
  ScratchDir d;
  const auto sc = d.write("s.yaml", "version: 1\nsimulation:\n  max_steps_per_period: 3\n");
  const auto out = d.path() / "o";
  const auto r = run_pivotal({"run", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto s = summary_of(out);
  EXPECT_FALSE(s["passed"].get<bool>());
  const auto& sim = s["stages"]["simulate"];
  EXPECT_TRUE(sim["ran"].get<bool>());
  EXPECT_FALSE(sim["passed"].get<bool>());
  EXPECT_TRUE(sim["numerical_failure"].get<bool>());
  EXPECT_EQ(sim["why"].get<std::string>().rfind("numerical failure at t = ", 0), 0u) << sim["why"];
  EXPECT_FALSE(s["stages"]["identify"]["ran"].get<bool>());
  EXPECT_EQ(s["stages"]["identify"]["why"], "the simulation failed numerically: no complete log to identify from");
  EXPECT_TRUE(std::filesystem::exists(out / "trace.csv"));
}

struct BadInput {
  const char* label;
  const char* file_name;
  std::string content;
  std::vector<std::string> args;  // "@" stands for the file's path
  int line;
};
void PrintTo(const BadInput& c, std::ostream* os) { *os << c.label; }

class BadInputs : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputs, ExitTwoWithOneLineNamingFileAndLine) {
  const BadInput& c = GetParam();
  ScratchDir d;
  const auto path = d.write(c.file_name, c.content);
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(a == "@" ? path.string() : a == "OUT" ? (d.path() / "o").string() : a);
  const auto r = run_pivotal(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  const std::string prefix = "pivotal: error: " + path.string() + ":" + std::to_string(c.line) + ":";
  EXPECT_EQ(lines[0].rfind(prefix, 0), 0u) << lines[0] << "\nexpected to start with " << prefix;
  EXPECT_NE(lines[0].find("expected"), std::string::npos) << lines[0];
  // Bad input: the set is summary.json alone, saying what was wrong (SPEC.md); inspect
  // writes nothing.
  if (std::find(c.args.begin(), c.args.end(), "OUT") != c.args.end())
    EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "");
  else
    EXPECT_FALSE(std::filesystem::exists(d.path() / "o"));
}

const std::string kPose = "t,obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy,obj_qz\n0,0,0,0,1,0,0,0\n";

INSTANTIATE_TEST_SUITE_P(
    Spec, BadInputs,
    ::testing::Values(
        // Scenarios (SPEC.md): unknown keys, wrong types, an axis of zero length, a non-positive size or mass.
        BadInput{"scenario_unknown_key", "s.yaml", "version: 1\nobject:\n  colour: red\n", {"plan", "@", "--out", "OUT"}, 3},
        BadInput{"scenario_wrong_type", "s.yaml", "version: 1\nfloor:\n  friction: high\n", {"plan", "@", "--out", "OUT"}, 3},
        BadInput{"scenario_zero_axis", "s.yaml",
                 "version: 1\npivot:\n  steps:\n"
                 "    - {type: incline, vertex: near-right, axis: [0, 0, 0], angle_deg: 5, duration_s: 1}\n",
                 {"plan", "@", "--out", "OUT"}, 4},
        BadInput{"scenario_nonpositive_size", "s.yaml", "version: 1\nobject:\n  size_m: [0.2, 0.35, 0]\n",
                 {"plan", "@", "--out", "OUT"}, 3},
        BadInput{"scenario_nonpositive_mass", "s.yaml", "version: 1\nobject:\n  mass_kg: -3\n", {"run", "@", "--out", "OUT"}, 3},
        // Traces (SPEC.md): a missing required column, a non-number, NaN/Inf, time going
        // backwards, a non-unit quaternion.
        BadInput{"trace_missing_column", "t.csv", "t,obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy\n0,0,0,0,1,0,0\n",
                 {"inspect", "@", "--require", "pose"}, 1},
        BadInput{"trace_not_a_number", "t.csv", kPose + "0.1,0,0,x,1,0,0,0\n", {"inspect", "@", "--require", "pose"}, 3},
        BadInput{"trace_nan", "t.csv", kPose + "0.1,NaN,0,0,1,0,0,0\n", {"inspect", "@", "--require", "pose"}, 3},
        BadInput{"trace_inf", "t.csv", kPose + "0.1,0,-inf,0,1,0,0,0\n", {"inspect", "@", "--require", "pose"}, 3},
        BadInput{"trace_time_backwards", "t.csv", kPose + "-0.1,0,0,0,1,0,0,0\n", {"inspect", "@", "--require", "pose"}, 3},
        BadInput{"trace_non_unit_quaternion", "t.csv", kPose + "0.1,0,0,0,1,0.1,0,0\n",
                 {"inspect", "@", "--require", "pose"}, 3}),
    [](const ::testing::TestParamInfo<BadInput>& i) { return std::string(i.param.label); });

TEST(Cli, TraceErrorsNameTheColumnToo) {
  ScratchDir d;
  const auto path = d.write("t.csv", kPose + "0.1,0,0,x,1,0,0,0\n");
  const auto r = run_pivotal({"inspect", path.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path.string() + ":3:9: column 'obj_z': expected a number, found 'x'"), std::string::npos) << r.err;
}

TEST(Cli, InspectAcceptsAGoodTrace) {
  ScratchDir d;
  const auto path = d.write("t.csv", kPose + "0.1,0,0,0,1,0,0,0\n");
  const auto r = run_pivotal({"inspect", path.string(), "--require", "pose"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 rows, 8 columns"), std::string::npos) << r.out;
}

TEST(Cli, UsageErrorsExitTwo) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {}, {"frobnicate"}, {"plan", "paper"}, {"plan", "--out", "x"}, {"run", "--bogus"},
           {"inspect", "x.csv", "--require", "legs"}}) {
    const auto r = run_pivotal(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args) << r.err;
    EXPECT_EQ(r.err_lines().size(), 1u) << ::testing::PrintToString(args) << r.err;
    EXPECT_EQ(r.err.rfind("pivotal: error: ", 0), 0u) << r.err;
  }
}

TEST(Cli, OutputDirThatIsAFileIsBadInput) {
  ScratchDir d;
  const auto f = d.write("file", "x");
  const auto r = run_pivotal({"plan", "paper", "--out", f.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not a directory"), std::string::npos) << r.err;
}

TEST(Cli, MissingScenarioFile) {
  const auto r = run_pivotal({"plan", "/nonexistent.yaml", "--out", "/tmp/never"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent.yaml: no such file"), std::string::npos) << r.err;
}

TEST(Cli, HelpOnEveryCommandAndVersion) {
  for (const char* cmd : {"run", "plan", "simulate", "margins", "identify", "validate", "inspect"}) {
    const auto r = run_pivotal({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("--"), std::string::npos) << cmd;
  }
  const auto top = run_pivotal({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("margins"), std::string::npos);
  const auto v = run_pivotal({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_TRUE(std::regex_search(v.out, std::regex(R"(\d+\.\d+\.\d+)"))) << v.out;
}

// `pivotal validate` as a user runs it: a trace against itself (exit 0, the files of
// SPEC.md), against a copy with one signal moved beyond its tolerance (exit 1, failing on
// that signal alone), against the paper's figures; bad references exit 2 naming the file.
TEST(Cli, ValidateATraceAgainstItselfACopyAndThePaperFigures) {
  ScratchDir d;
  const auto& paper = testing::paper_simulation();
  ASSERT_EQ(paper.result.exit_code, 0) << paper.result.err;
  const auto sim = paper.dir;
  const std::string trace = (sim / "trace.csv").string();
  const auto self = d.path() / "self";
  const auto r = run_pivotal({"validate", trace, "--reference", trace, "--out", self.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(self), (std::vector<std::string>{"report.html", "summary.json", "validate.csv"}));
  const auto s = summary_of(self);
  expect_common_summary_keys(s, "validate");
  EXPECT_EQ(s["comparison"]["kind"], "trace");
  EXPECT_EQ(s["comparison"]["shift_s"].get<double>(), 0.0);
  EXPECT_GE(s["comparison"]["signals"].size(), 14u);
  EXPECT_NE(read_file(self / "report.html").find("\"view\":\"validate\""), std::string::npos);
  // The identify and validate pages draw nothing in 3D: three.js stays out of them.
  EXPECT_EQ(read_file(self / "report.html").find("Three.js Authors"), std::string::npos);

  // One signal beyond its tolerance: the object's x moved 5 cm in the last quarter.
  const std::string text = read_file(sim / "trace.csv");
  std::istringstream in(text);
  std::string header, line, moved;
  std::getline(in, header);
  std::vector<std::string> cols;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  }
  const std::size_t obj_z = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "obj_z") - cols.begin());
  ASSERT_LT(obj_z, cols.size());
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  moved = header + "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream ls(rows[i]);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (i > 3 * rows.size() / 4) f[obj_z] = std::to_string(std::stod(f[obj_z]) + 0.05);
    for (std::size_t k = 0; k < f.size(); ++k) moved += (k ? "," : "") + f[k];
    moved += "\n";
  }
  const auto moved_csv = d.write("moved.csv", moved);
  const auto bad = d.path() / "bad";
  const auto rb = run_pivotal({"validate", moved_csv.string(), "--reference", trace, "--out", bad.string()});
  EXPECT_EQ(rb.exit_code, 1) << rb.err;
  const nlohmann::json bad_summary = summary_of(bad);  // not a temporary's member: the loop would read it freed
  for (const auto& c : bad_summary["checks"])
    EXPECT_EQ(c["passed"].get<bool>(), c["name"].get<std::string>().rfind("obj_z:", 0) != 0) << c.dump();

  const auto fig = d.path() / "fig";
  const auto rf = run_pivotal({"validate", trace, "--reference", "paper-figures", "--out", fig.string()});
  EXPECT_EQ(rf.exit_code, 0) << rf.err;
  EXPECT_EQ(summary_of(fig)["comparison"]["kind"], "figures");

  const auto bad_ref = d.write("ref.yaml", "version: 1\nkind: figures\nfigures:\n  - {name: a, signal: obj_x, statistic: mode, at_most: 1, why: w}\n");
  const auto r2 = run_pivotal({"validate", trace, "--reference", bad_ref.string(), "--out", (d.path() / "x").string()});
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("ref.yaml:4"), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find("expected final, mean"), std::string::npos) << r2.err;
  const auto r3 = run_pivotal({"validate", trace, "--reference", (d.path() / "none.csv").string(), "--out", (d.path() / "y").string()});
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_NE(r3.err.find("none.csv"), std::string::npos) << r3.err;
}

}  // namespace
}  // namespace pivotal

namespace pivotal {
namespace {

// `pivotal simulate paper` (issue 5, acceptance 4): the whole Table 2 sequence in tracking
// mode, the robot up at the end, a trace the foundation's reader takes.
TEST(CliSimulate, PaperRunsTheWholeSequenceWithoutAFall) {
  // The plan assumes rigid, non-slipping contacts; 3 cm is the gap between the plan and
  // the paper's own simulated result (0.091 vs 0.073 m).
  constexpr double kPlanAgreement_m = 0.03;
  constexpr double kFallTilt_deg = 30.0;  // a base tilted further is a fall by any account
  const auto& paper = testing::paper_simulation();
  const auto& out = paper.dir;
  const auto& r = paper.result;
  // Exit 0: every check passes; the vertex drifts under 1 mm (the impedance grip holds 25 N).
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("real time"), std::string::npos) << "progress on stderr";
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  EXPECT_EQ(s["command"], "simulate");
  EXPECT_FALSE(s["robot"]["fell"].get<bool>()) << s["robot"].dump();
  std::vector<std::string> failed;
  for (const auto& c : s["checks"])
    if (!c["passed"].get<bool>()) failed.push_back(c["name"].get<std::string>());
  EXPECT_EQ(failed, std::vector<std::string>{});
  EXPECT_TRUE(s["stepping"].is_null()) << "the paper's Figs. 7-10 run does not step";
  for (const char* k : {"displacement_m", "planned_displacement_m"}) ASSERT_EQ(s["object"][k].size(), 2u);
  for (const char* k : {"mean", "min", "max"}) ASSERT_EQ(s["grasp"]["force_N"][k].size(), 2u);
  for (const char* k : {"min_margin_m", "t_min_margin_s", "waist_shift_m"}) EXPECT_TRUE(s["balance"].contains(k));
  for (const char* k : {"max_force_residual_N", "max_moment_residual_Nm"}) EXPECT_TRUE(s["equilibrium"].contains(k));
  for (const char* k : {"sim_s", "wall_s", "realtime_factor"}) EXPECT_TRUE(s["performance"][k].is_number());
  // What a slowdown shows in (issue 13): the integrator's counts, their rates, the wall
  // time per phase of the task, which adds up to the simulation's wall time (the set-up
  // before the first tick and the writing after the last are outside the phases).
  const auto& perf = s["performance"];
  for (const char* k : {"steps", "rhs_evaluations", "jacobian_evaluations", "linear_setups", "steps_per_simulated_s",
                        "rhs_evaluations_per_step"})
    EXPECT_TRUE(perf[k].is_number()) << k;
  EXPECT_GT(perf["jacobian_evaluations"].get<long>(), 0);
  EXPECT_NEAR(perf["steps_per_simulated_s"].get<double>(), perf["steps"].get<double>() / perf["sim_s"].get<double>(), 1e-9);
  EXPECT_NEAR(perf["rhs_evaluations_per_step"].get<double>(), perf["rhs_evaluations"].get<double>() / perf["steps"].get<double>(),
              1e-9);
  double phases_wall = 0;
  for (const char* ph : {"approach", "close", "settle", "sequence", "hold"}) {
    ASSERT_TRUE(perf["wall_s_by_phase"][ph].is_number()) << ph;
    phases_wall += perf["wall_s_by_phase"][ph].get<double>();
  }
  EXPECT_GT(phases_wall, 0.5 * perf["wall_s"].get<double>());
  EXPECT_LE(phases_wall, perf["wall_s"].get<double>());
  // The trace passes the reader with every column the analyses need.
  models::TraceReadOptions opt;
  for (const auto* g : {&models::kObjectPoseColumns, &models::kHandPointColumns, &models::kHandForceColumns,
                        &models::kFloorForceColumns, &models::kRobotComColumns, &models::kFootColumns, &models::kZmpColumns})
    opt.required.insert(opt.required.end(), g->begin(), g->end());
  const auto tr = models::read_trace_file(out / "trace.csv", opt);
  // The whole sequence: approach, grip and settle, the plan's 10 s, then a hold.
  EXPECT_GE(tr.column("t").back(), s["grasp"]["sequence_start_s"].get<double>() + 10.0);
  for (double tilt : tr.column("waist_tilt_deg")) ASSERT_LT(tilt, kFallTilt_deg);
  // The summary's displacement, recomputed here from the trace's pose columns.
  const auto com_xy = [&](std::size_t i) {
    const Eigen::Quaterniond q(tr.column("obj_qw")[i], tr.column("obj_qx")[i], tr.column("obj_qy")[i], tr.column("obj_qz")[i]);
    const Eigen::Vector3d c = Eigen::Vector3d(tr.column("obj_x")[i], tr.column("obj_y")[i], tr.column("obj_z")[i]) +
                              q.normalized() * Eigen::Vector3d(0.0, 0.0, 0.6);
    return Eigen::Vector2d(c.x(), c.y());
  };
  const Eigen::Vector2d moved = com_xy(tr.rows() - 1) - com_xy(0);
  EXPECT_NEAR(moved.x(), s["object"]["displacement_m"][0].get<double>(), 1e-9);
  EXPECT_NEAR(moved.y(), s["object"]["displacement_m"][1].get<double>(), 1e-9);
  // Where the physics took the box, against the kinematic plan (0.0906, -0.0119) m.
  EXPECT_NEAR(moved.x(), 0.0906, kPlanAgreement_m);
  EXPECT_NEAR(moved.y(), -0.0119, kPlanAgreement_m);

  // The paper's figures beside the run's (summary.json "paper").
  const auto& P = s["paper"];
  // Fig. 9: the impedance-controlled right hand settles at f_d = 25 N before the sequence
  // and returns to it after (the issue asks 25 +- 2 N; measured 25.0 and 25.1 N).
  constexpr double kGripSettled_N = 2.0;
  EXPECT_NEAR(P["grip_N"]["settled"][0].get<double>(), 25.0, kGripSettled_N);
  EXPECT_NEAR(P["grip_N"]["after"][0].get<double>(), 25.0, kGripSettled_N);
  // The displacement's attribution sums to the difference from the plan (the issue asks
  // 10 %; the decomposition is an identity, so what is left is the sampling's: measured
  // 1e-16 m). The parts are each under 2 mm on this run.
  const auto v2 = [](const nlohmann::json& a) { return Eigen::Vector2d(a[0].get<double>(), a[1].get<double>()); };
  const auto& a = P["displacement_attribution_m"];
  const Eigen::Vector2d parts = v2(a["rotation"]) + v2(a["start_pose"]) + v2(a["vertex_on_floor"]) + v2(a["outside_steps"]);
  EXPECT_LE((v2(a["difference"]) - parts).norm(), 0.1 * v2(a["difference"]).norm());
  EXPECT_NEAR(v2(a["difference"]).x(), moved.x() - 0.090587, 1e-5);
  // The palms stay on their contact points: measured 4.1 / 3.2 mm of drift on the faces.
  constexpr double kPalmOnItsPoint_m = 0.01;  // the issue's 1 cm
  for (int h = 0; h < 2; ++h) EXPECT_LT(a["hand_slip_on_face_m"][h].get<double>(), kPalmOnItsPoint_m) << h;
  EXPECT_EQ(a["hand_slip_measured_on"], "the palm frames (rh_palm_*, lh_palm_*)");
  // Eqs. 4-5 against the simulated CoP in the quasi-static settle: the derived form within
  // 2 mm (measured 1.4), the printed one farther (9.6); over the sequence, not quasi-static,
  // the derived form nearer as well (measured 8.7 against 10.5 mm rms; the two differ by
  // the hands' vertical forces, which the hands' static share keeps small: sim_robot_test's
  // BalancingPointIsTheSimulatedCentreOfPressure compares them where they differ).
  const auto& e = P["eqs_4_5_against_cop_m"];
  EXPECT_LT(e["quasi_static_derived_max"].get<double>(), 0.002);
  EXPECT_GT(e["quasi_static_printed_max"].get<double>(), e["quasi_static_derived_max"].get<double>());
  EXPECT_GT(e["sequence_printed_rms"].get<double>(), e["sequence_derived_rms"].get<double>());
  // Balance in the loop (the paper's, control.balance): p_s stays within the issue's bound
  // of the soles' centre (measured 2026-12-22: 0.5 mm at the start, 10.2 mm at most, -0.8 mm
  // mean; the waist 30 mm back). Without it (sweep_test) it drifts forward from 31 to 60 mm.
  constexpr double kBalanceBound_m = 0.015;
  EXPECT_TRUE(P["balancing_point_x_m"]["balance_in_loop"].get<bool>());
  EXPECT_LT(std::abs(P["balancing_point_x_m"]["at_start"].get<double>()), kBalanceBound_m);
  EXPECT_LT(P["balancing_point_x_m"]["max_during"].get<double>(), kBalanceBound_m);
  EXPECT_LT(P["waist_shift_x_m"]["simulated"].get<double>(), 0.0) << "the waist moves back";
  // The dynamic balancing point (the robot CoM's acceleration and the rate of its angular
  // momentum added, the hand forces at the same +-50 ms bandwidth) follows the CoP within
  // 2 mm rms in every phase (the issue's figure; measured 2026-12-22 0.38 mm in the closing,
  // 1.08 over the sequence, 1.30 in the settle, 1.38 in the hold, 1.48 in the approach), and
  // closer than the static one.
  constexpr double kDynamicAgreement_m = 0.002;
  const auto& bp = P["balancing_point_against_cop_by_phase_m"]["phases"];
  // Where the robot stands still (the settle: 1.30 against 1.24 mm, measured 2026-12-22)
  // the two are the same point but for the dynamic one's acceleration estimate, whose noise
  // adds ~0.1 mm: closer than the static one, or as close within that.
  constexpr double kAccelerationNoise_m = 0.0002;
  for (const char* ph : {"approach", "close", "settle", "sequence", "hold"}) {
    EXPECT_LT(bp[ph]["dynamic_rms"].get<double>(), kDynamicAgreement_m) << ph;
    EXPECT_LE(bp[ph]["dynamic_rms"].get<double>(), bp[ph]["static_rms"].get<double>() + kAccelerationNoise_m) << ph;
  }
  EXPECT_TRUE(P["stepping"]["simulated"].is_null());
  EXPECT_FALSE(P["stepping"]["why"].get<std::string>().empty());
}

// Issue 14, failure 1: a URDF chain of 9,000 links crashed the recursive link walk
// (a stack overflow). Refused now before anything walks it, exit 2, one line naming the
// file and the limit; nothing written.
std::string urdf_chain(int links) {
  std::string u = "<robot name=\"chain\">\n";
  const std::string inertial =
      "<inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial>";
  for (int i = 0; i < links; ++i) {
    u += "<link name=\"l" + std::to_string(i) + "\">" + inertial + "</link>\n";
    if (i > 0)
      u += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) +
           "\"/><child link=\"l" + std::to_string(i) +
           "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n";
  }
  return u + "</robot>\n";
}

TEST(CliSimulate, AnOversizedRobotDescriptionIsRefusedNotACrash) {
  testing::ScratchDir d;
  d.write("chain.urdf", urdf_chain(9000));
  const auto sc = d.write("s.yaml", "version: 1\nrobot: {model: chain.urdf}\n");
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("chain.urdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has 9000 links (expected at most 1000"), std::string::npos) << r.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "");
  // Just within the limit, a deep chain is walked to the end (and refused for what it
  // lacks, the frames a humanoid needs), not overflowed.
  d.write("chain.urdf", urdf_chain(1000));
  const auto r2 = testing::run_pivotal({"simulate", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r2.exit_code, 2) << r2.err;
  EXPECT_NE(r2.err.find("has no link 'r_sole'"), std::string::npos) << r2.err;
}

// Issue 14, failures 2-3: numbers that size the work (a settle of 1e9 s ran for years, a
// period of 1e-300 s overflowed the planner into a 0 s run with exit 0, 1000 cycles ran
// out of memory): exit 2 at load, one line naming the file, line and key; summary.json alone.
TEST(CliSimulate, WorkSizingNumbersAreBoundedAtLoad) {
  testing::ScratchDir d;
  for (const auto& [yaml, says] : std::vector<std::pair<std::string, std::string>>{
           {"version: 1\nsimulation: {settle_s: 1.0e+9}\n", ":2:24: 'simulation.settle_s': expected at most 60 s"},
           {"version: 1\ncontrol: {period_s: 1.0e-300}\n", ":2:21: 'control.period_s': expected a control period"},
           {"version: 1\ncontrol: {period_s: 1.0e+300}\n", ":2:21: 'control.period_s': expected a control period"},
           {"version: 1\npivot: {cycles: 1000}\n", ":2: 'pivot.cycles': the sequence lasts 10000 s"}}) {
    const auto sc = d.write("s.yaml", yaml);
    const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", (d.path() / "o").string()});
    EXPECT_EQ(r.exit_code, 2) << yaml << r.err;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find(sc.string() + says), std::string::npos) << r.err;
    EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "") << yaml;
  }
}

// Issue 14, failure 2: a longer sequence is for a user who says so (--max-sim-s), and
// then the memory the run would need is checked against the machine's before it starts:
// a day of pivoting at 5 ms needs about 70 GB (measured 3 kB per control tick, taken as 4).
TEST(CliSimulate, ALongerSequenceNeedsMaxSimSAndTheMemoryForIt) {
  testing::ScratchDir d;
  const auto sc = d.write("c70.yaml", "version: 1\npivot: {cycles: 70}\n");  // 700 s
  const auto r = testing::run_pivotal({"plan", sc.string(), "--out", (d.path() / "a").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(sc.string() + ":2: 'pivot.cycles': the sequence lasts 700 s (the cycles times the steps' "
                                     "durations; expected at most 600 s, or --max-sim-s to allow more)"),
            std::string::npos)
      << r.err;
  const auto ok = testing::run_pivotal({"plan", sc.string(), "--max-sim-s", "700", "--out", (d.path() / "b").string()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const auto over = testing::run_pivotal({"simulate", sc.string(), "--max-sim-s", "1e9", "--out", (d.path() / "c").string()});
  EXPECT_EQ(over.exit_code, 2) << over.err;
  EXPECT_NE(over.err.find("--max-sim-s: Value 1e9 not in range"), std::string::npos) << over.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "c", 2, over.err), "");

  // A day: 1000 cycles of 86.4 s.
  const double have_bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  constexpr double kDayNeeds_bytes = 86400.0 / 0.005 * 4096.0;
  if (kDayNeeds_bytes <= 0.5 * have_bytes) GTEST_SKIP() << "this machine has the memory for a day's run";
  const auto day = d.write("day.yaml",
                           "version: 1\npivot:\n  cycles: 1000\n  steps:\n"
                           "    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: 5, duration_s: 28.8}\n"
                           "    - {type: rotate, vertex: near-right, angle_deg: -15, duration_s: 28.8}\n"
                           "    - {type: incline_back, vertex: near-right, angle_deg: -5, duration_s: 28.8}\n");
  const auto rd = testing::run_pivotal({"simulate", day.string(), "--max-sim-s", "86400", "--out", (d.path() / "e").string()});
  EXPECT_EQ(rd.exit_code, 2) << rd.err;
  ASSERT_EQ(rd.err_lines().size(), 1u) << rd.err;
  EXPECT_NE(rd.err.find(day.string() + ":3: 'pivot.cycles': the task's timeline lasts 86406 s, 1.72812e+07 control ticks, about 70.8478 GB"),
            std::string::npos)
      << rd.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "e", 2, rd.err), "");
}

// Issue 14, failure 8 (part): every error stays on one line, whatever it quotes (a YAML
// key "a\nb" printed across two), and an unknown command is named as one.
TEST(Cli, ErrorsStayOnOneLineAndAnUnknownCommandIsNamed) {
  testing::ScratchDir d;
  const auto sc = d.write("s.yaml", "version: 1\n\"a\\nb\": 1\n");
  const auto r = testing::run_pivotal({"plan", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(sc.string() + ":2:1: 'a\\nb': unknown key"), std::string::npos) << r.err;
  // summary.json's "error" is stderr's line, the newline escaped alike.
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  EXPECT_NE(s["error"].get<std::string>().find("'a\\nb': unknown key"), std::string::npos) << s.dump();
  const auto u = testing::run_pivotal({"frobnicate"});
  EXPECT_EQ(u.exit_code, 2) << u.err;
  ASSERT_EQ(u.err_lines().size(), 1u) << u.err;
  EXPECT_NE(u.err.find("pivotal: error: unknown command 'frobnicate' (expected run, plan, simulate, margins, identify, "
                       "validate or inspect"),
            std::string::npos)
      << u.err;
}

// Issue 14, failure 4: impossible scenes. The object inside the robot (x_m 0: it simulated
// with every check passed) is refused at the line that places it, naming the link it
// overlaps; a URDF that urdfdom reads only in part (a NaN mass: urdfdom printed "Error:"
// and dropped the WAIST's 15.3 kg inertial) is refused with urdfdom's reason on our one
// line, and nothing of urdfdom's reaches stderr.
TEST(CliSimulate, ImpossibleScenesAreRefused) {
  testing::ScratchDir d;
  const auto inside = d.write("inside.yaml", "version: 1\nobject:\n  pose: {x_m: 0.0}\n");
  const auto r = testing::run_pivotal({"simulate", inside.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(inside.string() + ":3: 'object.pose': the object at (0, 0) m overlaps the robot's link 'WAIST'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "");
  // In front of the robot, clear of it: accepted (the plan runs; not simulated here).
  EXPECT_NO_THROW(models::check_simulation_inputs(models::parse_scenario("version: 1\nobject:\n  pose: {x_m: 0.45}\n", "ok.yaml")));

  std::string urdf = testing::read_file(testing::source_path("models/robots/hrp2_like.urdf"));
  const auto waist = urdf.find("<link name=\"WAIST\"");
  const auto mass = urdf.find("<mass value=\"", waist);
  ASSERT_NE(mass, std::string::npos);
  urdf.replace(mass, urdf.find('"', mass + 13) - mass, "<mass value=\"nan");
  const int line = 1 + static_cast<int>(std::count(urdf.begin(), urdf.begin() + static_cast<std::ptrdiff_t>(mass), '\n'));
  const auto path = d.write("nanmass.urdf", urdf);
  const auto sc = d.write("nan.yaml", "version: 1\nrobot: {model: nanmass.urdf}\n");
  for (const std::string command : {"simulate", "margins"}) {
    std::vector<std::string> args = {command};
    if (command == "margins") args.insert(args.end(), {testing::source_path("tests/data/paper_reference_trace.csv"), "--scenario"});
    args.insert(args.end(), {sc.string(), "--out", (d.path() / command).string()});
    const auto u = testing::run_pivotal(args);
    EXPECT_EQ(u.exit_code, 2) << u.err;
    ASSERT_EQ(u.err_lines().size(), 1u) << u.err;
    EXPECT_EQ(u.err_lines()[0], "pivotal: error: " + path.string() + ":" + std::to_string(line) +
                                    ": urdfdom: Inertial: mass [nan] is not a float (it would drop that part and go on; "
                                    "expected a description it reads whole)");
  }
}

TEST(CliSimulate, UnknownIntegratorIsBadInputNamingTheLine) {
  testing::ScratchDir d;
  const auto sc = d.write("s.yaml", "version: 1\nsimulation:\n  integrator: euler\n");
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("s.yaml:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected cvode, cpodes, rk-merson, semi-explicit-euler2, rk3 or dopri5"), std::string::npos) << r.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "");
}

}  // namespace
}  // namespace pivotal

namespace pivotal {
namespace {

// The high-gain plant (simulation.plant: high-gain) is a different model of the robot and
// says so: summary.json `plant` names it with every joint's implied torque against its
// limit, its check is there, the integrator that ran is dopri5 (its default), and the
// verdict on the paper task is pinned: the stiffer hands reach their friction cones (README
// "The two plants on the paper task"), so exit 1 with exactly those failures (measured
// 2026-12-22; the box no longer lifted nor its vertex sliding since the IK holds the hands
// to their targets, sim/src/ik.h; the floor's friction at the vertex no longer at its cone
// since the hands follow their static share, control/pivot_task.h).
TEST(CliSimulate, HighGainPlantIsLabelledAndChecksItsTorques) {
  testing::ScratchDir d;
  const auto sc = d.write("hg.yaml", "version: 1\nsimulation: {plant: high-gain}\n");
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto s = summary_of(out);
  EXPECT_EQ(s["plant"]["model"], "high-gain");
  EXPECT_EQ(s["performance"]["integrator"], "dopri5");
  ASSERT_EQ(s["plant"]["implied_torques"].size(), 30u);
  const double ratio = s["plant"]["max_torque_effort_ratio"].get<double>();
  EXPECT_GT(ratio, 0.0);
  EXPECT_LT(ratio, 1.0);
  std::set<std::string> failed;
  bool torque_check = false;
  for (const auto& c : s["checks"]) {
    if (!c["passed"].get<bool>()) failed.insert(c["name"].get<std::string>());
    if (c["name"] == "joint torques within the effort limits (high-gain plant)") {
      torque_check = true;
      EXPECT_DOUBLE_EQ(c["value"].get<double>(), ratio);
    }
  }
  EXPECT_TRUE(torque_check);
  EXPECT_EQ(failed, (std::set<std::string>{"margins: grip friction: right hand", "margins: grip friction: left hand"}));
  EXPECT_FALSE(s["robot"]["fell"].get<bool>());
  // The report's embedded data says so too (pivotal.js, inlined in every report, carries
  // the word itself: the data's key and value are what the page draws its label from).
  EXPECT_NE(testing::read_file(out / "report.html").find("\"model\":\"high-gain\""), std::string::npos);
  // cvode does not integrate prescribed motion: refused at the line that asks for it.
  const auto bad = d.write("bad.yaml", "version: 1\nsimulation:\n  plant: high-gain\n  integrator: cvode\n");
  const auto rb = testing::run_pivotal({"simulate", bad.string(), "--out", (d.path() / "b").string()});
  EXPECT_EQ(rb.exit_code, 2);
  EXPECT_NE(rb.err.find("bad.yaml:4"), std::string::npos) << rb.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "b", 2, rb.err), "");
}

// A numerical failure (SPEC: exit 3) leaves what was computed up to then: here the
// integrator may take only 3 internal steps per control period, which neither can.
TEST(CliSimulate, IntegratorFailureIsExitThreeWithTheOutputsSoFar) {
  for (const char* integrator : {"cvode", "cpodes"}) {
    testing::ScratchDir d;
    const auto sc = d.write("s.yaml", std::string("version: 1\nsimulation:\n  integrator: ") + integrator +
                                          "\n  max_steps_per_period: 3\n");
    const auto out = d.path() / "o";
    const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 3) << integrator << ": " << r.err;
    EXPECT_NE(r.err.find("numerical failure"), std::string::npos) << r.err;
    const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
    EXPECT_FALSE(s["passed"].get<bool>());
    EXPECT_TRUE(s["numerical_failure"]["t_s"].is_number()) << s.dump();
    const auto tr = models::read_trace_file(out / "trace.csv");
    EXPECT_GE(tr.rows(), 1u);
    EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
  }
}

// Issue 11, acceptance 6, and issue 26, acceptance 2: two cycles with D = 50 mm. The robot
// steps by D after each half cycle (the plan's four robot steps: 8 foot steps), stays up,
// lands each sole where it was sent, keeps its hands on their faces, and every check holds.
// Measured 2026-12-22 (the paper's balance on between the steps, with the plan's statics fed
// forward; the hands' static share, control/pivot_task.h): placement within 5.2 mm, hands
// within 5.6 mm, the pivot vertex 0.09 mm; exit 0, narrowly: the floor's friction at the
// vertex (t = 38.3 s) and the left palm (47.6 s) reach their cones for less than the
// checks' 20 ms, at the feet's weight shifts, and the balance's planned feed-forward at
// 0.2, 0.35, 0.7 or 1 s instead of 1.5 s tips a palm or the floor over it (before the
// share: the floor's friction at the vertex at its cone for 45 ms; before that, the palms
// at their cones for 2.2 s, the box off the floor for 0.49 s, its vertex drifting 17 mm).
TEST(CliSimulate, TwoCyclesWalkTheBoxWithTheHandsOnIt) {
  constexpr double kFootPlacement_m = 0.01;   // the check's own limit (simulate_checks.h)
  constexpr double kHandsOnFaces_m = 0.01;    // the issue's figure
  constexpr double kPlanAgreement_m = 0.03;   // as for the paper run
  constexpr double kVertexDrift_m = 0.001;    // the issue's figure (the check's own limit)
  testing::ScratchDir d;
  const auto sc = d.write("two.yaml", "version: 1\nname: two-cycles\npivot: {cycles: 2, stepping: true}\n");
  const auto out = d.path() / "sim";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  EXPECT_FALSE(s["robot"]["fell"].get<bool>());
  std::vector<std::string> failed;
  for (const auto& c : s["checks"]) {
    if (!c["passed"].get<bool>()) failed.push_back(c["name"].get<std::string>());
    if (c["name"] == "object does not slip on the floor") {
      EXPECT_LT(c["value"].get<double>(), kVertexDrift_m);
    }
  }
  EXPECT_EQ(failed, std::vector<std::string>{});
  const auto& st = s["stepping"];
  ASSERT_TRUE(st.is_object()) << s.dump();
  EXPECT_EQ(st["count"].get<int>(), 8);
  int left = 0;
  for (const auto& f : st["steps"]) {
    left += f["foot"] == "left";
    EXPECT_NEAR(std::hypot(f["planned_m"][0].get<double>(), f["planned_m"][1].get<double>()), 0.05, 1e-9);
    EXPECT_EQ(f["min_swing_fz_N"].get<double>(), 0.0) << "the swing sole leaves the floor";
  }
  EXPECT_EQ(left, 4);
  EXPECT_LT(st["max_placement_error_m"].get<double>(), kFootPlacement_m);
  for (int h = 0; h < 2; ++h) EXPECT_LT(st["hand_drift_on_face_m"][h].get<double>(), kHandsOnFaces_m) << h;
  EXPECT_GT(st["min_margin_m"].get<double>(), 0.0);
  for (const char* c : {"robot steps where it was sent", "hands stay on the object while stepping", "robot stays up"}) {
    bool found = false;
    for (const auto& k : s["checks"])
      if (k["name"] == c) {
        found = true;
        EXPECT_TRUE(k["passed"].get<bool>()) << c;
      }
    EXPECT_TRUE(found) << c;
  }
  EXPECT_TRUE(s["phases"].contains("step"));
  const double dx = s["object"]["displacement_m"][0].get<double>() - s["object"]["planned_displacement_m"][0].get<double>();
  EXPECT_LT(std::abs(dx), kPlanAgreement_m);
  // The trace's plan clock stops while the robot steps.
  const auto tr = models::read_trace_file(out / "trace.csv");
  const auto& pt = tr.column("plan_t");
  const auto& ph = tr.column("phase");
  for (std::size_t i = 1; i < tr.rows(); ++i)
    if (ph[i] == 5.0 && ph[i - 1] == 5.0) {
      ASSERT_EQ(pt[i], pt[i - 1]) << i;
    }
}

}  // namespace
}  // namespace pivotal
