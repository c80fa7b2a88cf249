#include "commands.h"

#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "pivotal/models/error.h"
#include "pivotal/models/interrupt.h"
#include "pivotal/models/io.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"
#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/plan_checks.h"
#include "pivotal/analysis/preflight.h"
#include "pivotal/analysis/simulate_checks.h"
#include "pivotal/estimation/identify.h"
#include "pivotal/estimation/truth_checks.h"
#include "pivotal/reports/identify_report.h"
#include "pivotal/reports/margins_report.h"
#include "pivotal/reports/plan_report.h"
#include "pivotal/reports/report.h"
#include "pivotal/reports/run_report.h"
#include "pivotal/reports/simulate_report.h"
#include "pivotal/reports/validate_report.h"
#include "pivotal/analysis/validate.h"
#include "pivotal/models/reference.h"
#include "pivotal/sim/simulation.h"

namespace pivotal::app {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::size_t count_passed(const std::vector<Check>& checks) {
  return static_cast<std::size_t>(std::count_if(checks.begin(), checks.end(), [](const Check& c) { return c.passed; }));
}

// Commits the command's set with its summary.json, which says the exit code and whether a
// signal cut the work short (SPEC.md).
void commit(OutputSet& out, nlohmann::json& summary, int code) {
  summary["exit_code"] = code;
  summary["interrupted"] = interrupted();
  out.commit(reports::json_text(summary));
}

// The exit code of work that ran to its end: a signal that came in meanwhile still ends
// the command with 130/143 (what was computed is written, marked interrupted).
int exit_code(bool passed) { return interrupted() ? interrupt_exit_code() : passed ? kOk : kCheckFailed; }

void report_failed_checks(const std::string& command, const std::vector<Check>& checks) {
  for (const auto& c : checks)
    if (!c.passed)
      std::cerr << "pivotal " << command << ": check failed: " << c.name << ": " << c.value << " " << c.unit << " (limit "
                << (c.relation == Check::Relation::AtMost ? "<= " : ">= ") << c.limit << " " << c.unit << "; "
                << c.detail << ")\n";
}

// The preflight's verdict for summary.json (analysis/preflight.h): feasible, the refusal's
// sentence, the grip chosen and why, the grip loop's figures, its checks.
nlohmann::json preflight_json(const analysis::Preflight& p) {
  return {{"feasible", p.feasible},
          {"headline", p.headline.empty() ? nlohmann::json() : nlohmann::json(p.headline)},
          {"grip", {{"force_N", p.grip_N}, {"source", p.grip_source}, {"why", p.grip_why},
                    {"required_squeeze_N", p.required_squeeze_N}, {"t_required_s", p.t_required_s},
                    {"vertex_samples", p.vertex_samples}}},
          {"grip_mode", {{"both_hands", p.both_hands}, {"source", p.mode_source}, {"why", p.mode_why},
                         {"floor_use_one_hand", p.floor_use_one_hand}, {"floor_use_both_hands", p.floor_use_both_hands},
                         {"t_floor_use_s", p.t_floor_use_s}, {"t_floor_use_both_hands_s", p.t_floor_use_both_hands_s},
                         {"floor_landing_use", p.floor_landing_use}}},
          {"grip_loop", {{"palm_stiffness_N_per_m", p.palm_stiffness_N_per_m},
                         {"stiffness_limit_N_per_m", p.grip_loop_stiffness_limit_N_per_m},
                         {"spectral_radius", p.grip_loop_radius}}},
          {"warnings", p.warnings},
          {"checks", reports::checks_json(p.checks)}};
}

std::vector<Check> prefixed(const std::string& stage, std::vector<Check> checks) {
  for (Check& c : checks) c.name = stage + ": " + c.name;
  return checks;
}

// The scenario a run simulates: with the preflight's grip where the scenario sets none,
// what was chosen and any warning said on stderr.
models::Scenario scenario_to_simulate(const std::string& who, const models::Scenario& sc, const analysis::Preflight& pre) {
  if (pre.grip_source == "derived") std::cerr << who << ": grip " << pre.grip_N << " N (" << pre.grip_why << ")\n";
  if (pre.mode_source == "derived" && pre.both_hands) std::cerr << who << ": " << pre.mode_why << "\n";
  for (const std::string& w : pre.warnings) std::cerr << "pivotal: warning: " << w << "\n";
  return analysis::with_preflight_grip(sc, pre);
}

// Plans and writes summary.json, plan.csv and report.html into `out`.
int plan_into(const std::string& command, const std::string& scenario_arg, const models::ScenarioLimits& limits,
              OutputSet& out) {
  const auto t0 = Clock::now();
  const models::Scenario sc = models::load_scenario(scenario_arg, limits);
  const models::Plan plan = models::plan_pivot(sc);
  std::vector<Check> plan_checks = analysis::plan_checks(plan);
  // The preflight (analysis/preflight.h): whether the task can be done, its checks beside
  // the plan's.
  const analysis::Preflight pre = analysis::preflight(sc, plan);
  for (Check& c : prefixed("preflight", pre.checks)) plan_checks.push_back(std::move(c));
  nlohmann::json summary = reports::plan_summary(sc, plan, plan_checks, command, 0.0);
  summary["preflight"] = preflight_json(pre);
  models::write_trace_file(out.file("plan.csv"), models::plan_trace(plan));
  summary["wall_s"] = seconds_since(t0);
  const auto page = reports::plan_page(sc, plan, summary);
  write_file_atomic(out.file("report.html"), reports::render_html(page));
  const bool ok = all_passed(plan_checks);
  const int code = exit_code(ok);
  commit(out, summary, code);
  const std::size_t passed = count_passed(plan_checks);
  char line[256];
  std::snprintf(line, sizeof line, "pivotal %s: %s: CoM displacement (%.4f, %.4f) m, final yaw %.2f deg, %zu/%zu checks passed",
                command.c_str(), sc.name.c_str(), plan.displacement_m.x(), plan.displacement_m.y(),
                summary["object"]["final_yaw_deg"].get<double>(), passed, plan_checks.size());
  std::cerr << line << "; wrote " << (out.dir() / "summary.json").string() << ", plan.csv, report.html\n";
  if (!pre.feasible) std::cerr << "pivotal " << command << ": the task cannot be done: " << pre.headline << "\n";
  report_failed_checks(command, plan_checks);
  return code;
}

// Simulates the pivot task with progress on stderr (`who` prefixes the lines), writes
// trace.csv into `out` whatever happened (a numerical failure keeps what was computed),
// and analyses the trace.
struct SimulatedRun {
  sim::SimulationResult result;
  analysis::MarginsSummary margins;
  analysis::SimulateFigures figures;
};

SimulatedRun simulate_into(const std::string& who, const models::Scenario& sc, const models::Plan& plan, OutputSet& out) {
  sim::SimulationOptions opt;
  opt.task = sim::SimulationTask::Pivot;
  opt.plan = &plan;  // planned once: the run's plan stage and the simulation track the same
  opt.stop = [] { return interrupted(); };
  opt.progress = [&who](double sim_s, double wall_s) {
    char line[160];
    std::snprintf(line, sizeof line, "t = %.2f s simulated in %.1f s (%.2fx real time)\n", sim_s, wall_s,
                  wall_s > 0 ? sim_s / wall_s : 0.0);
    std::cerr << who << ": " << line;
  };
  SimulatedRun run;
  for (const models::IgnoredInput& in : models::simulation_ignored_inputs(sc))
    std::cerr << "pivotal: warning: " << format_input_error(in.file, in.line, 0, "'" + in.key + "' = " + in.value) << " is ignored: "
              << in.why << " (listed in summary.json ignored_inputs)\n";
  run.result = sim::simulate(sc, opt);
  for (const std::string& w : run.result.warnings) std::cerr << "pivotal: warning: " << w << "\n";
  // Messages about the trace (a check's first sample, identify's) name the file written.
  run.result.trace.source = (out.dir() / "trace.csv").string();
  if (run.result.stopped)
    std::cerr << who << ": interrupted by " << interrupt_signal_name() << " at t = " << run.result.sim_s
              << " s simulated; writing what was computed\n";
  models::write_trace_file(out.file("trace.csv"), run.result.trace);
  if (run.result.trace.rows() > 0) run.margins = analysis::compute_margins(run.result.trace, sc);
  run.figures = analysis::simulate_figures(sc, plan, run.result.trace, run.result, run.margins);
  return run;
}


// Validates a trace against a reference (analysis/validate.h): the reference trace is
// read here when the reference is one.
analysis::ValidateSummary validate_trace(const models::Trace& trace, const models::Scenario& sc, const models::Reference& ref) {
  if (ref.kind == models::Reference::Kind::Trace) {
    const models::Trace reference = models::read_trace_file(ref.trace_path);
    return analysis::validate_against_trace(trace, reference, sc, ref);
  }
  return analysis::validate_against_figures(trace, sc, ref);
}

std::string describe_validation(const analysis::ValidateSummary& v) {
  std::ostringstream s;
  s << count_passed(v.checks) << "/" << v.checks.size() << " checks passed against " << v.reference_source;
  if (v.kind == models::Reference::Kind::Trace) {
    s << " (" << v.signals.size() << " signals compared";
    if (!v.align_signal.empty()) s << "; shift " << v.shift_s << " s by " << v.align_signal << ", correlation " << v.correlation;
    s << ")";
  } else {
    s << " (" << v.figures.size() << " figures)";
  }
  return s.str();
}

}  // namespace

int plan_command(const std::string& scenario, const models::ScenarioLimits& limits, OutputSet& out) {
  return plan_into("plan", scenario, limits, out);
}

namespace {

// Appends a stage's checks to the run's, their names prefixed with the stage.
void append_prefixed(std::vector<Check>& to, const std::string& stage, const std::vector<Check>& checks) {
  for (Check c : checks) {
    if (c.name.rfind(stage + ": ", 0) != 0) c.name = stage + ": " + c.name;  // identify's own are prefixed
    to.push_back(std::move(c));
  }
}

}  // namespace

int run_command(const std::string& scenario_arg, const models::ScenarioLimits& limits, OutputSet& out) {
  const auto t0 = Clock::now();
  const models::Scenario sc = models::load_scenario(scenario_arg, limits);
  models::check_simulation_inputs(sc);
  // The reference is read before anything runs: a bad one is bad input (exit 2).
  const models::Reference ref = models::load_reference(sc.validation_reference);
  const nlohmann::json inputs = {{"scenario", sc.source}, {"reference", ref.source}};
  std::vector<Check> checks;
  std::vector<reports::Stage> stages;
  nlohmann::json parts = nlohmann::json::object();
  nlohmann::json summary;
  // The one verdict: every stage ran and every check of every stage held (SPEC.md).
  const auto finish = [&] {
    const reports::RunVerdict v = reports::run_verdict(stages);
    nlohmann::json s = reports::summary_base("run", sc.name, inputs, checks, seconds_since(t0));
    for (const auto& [k, val] : summary.items()) s[k] = val;
    s["stages"] = reports::stages_json(stages);
    s["passed"] = v.passed && all_passed(checks);
    s["headline"] = reports::run_headline(s);
    reports::Page page;
    page.title = "Pivotal run — " + sc.name;
    page.view = "run";
    page.data["summary"] = s;
    page.data["pages"] = parts;
    write_file_atomic(out.file("report.html"), reports::render_html(page));
    const int code = interrupted()          ? interrupt_exit_code()
                     : v.numerical_failure ? kNumericalFailure
                     : s["passed"].get<bool>() ? kOk
                                               : kCheckFailed;
    commit(out, s, code);
    const std::size_t passed = count_passed(checks);
    std::cerr << "pivotal run: " << sc.name << ": " << s["headline"].get<std::string>() << "\n";
    std::cerr << "pivotal run: " << sc.name << ": " << (s["passed"].get<bool>() ? "passed" : "FAILED") << ", " << passed
              << "/" << checks.size() << " checks passed; wrote " << (out.dir() / "summary.json").string()
              << ", report.html and the stages' files\n";
    for (const reports::Stage* f : v.failed)
      std::cerr << "pivotal run: stage " << f->name << (f->ran ? " failed: " : " did not run: ") << f->why << "\n";
    report_failed_checks("run", checks);
    return code;
  };

  // 1. Plan, and the preflight (analysis/preflight.h): its checks are the plan stage's.
  const models::Plan plan = models::plan_pivot(sc);
  std::vector<Check> plan_checks = analysis::plan_checks(plan);
  const bool plan_ok = all_passed(plan_checks);
  const analysis::Preflight pre = analysis::preflight(sc, plan);
  for (Check& c : prefixed("preflight", pre.checks)) plan_checks.push_back(std::move(c));
  models::write_trace_file(out.file("plan.csv"), models::plan_trace(plan));
  nlohmann::json plan_s = reports::plan_summary(sc, plan, plan_checks, "plan", 0.0);
  plan_s["preflight"] = preflight_json(pre);
  parts["plan"] = reports::plan_page(sc, plan, plan_s).data;
  summary["plan"] = plan_s;
  summary["preflight"] = plan_s["preflight"];
  append_prefixed(checks, "plan", plan_checks);
  stages.push_back(reports::stage_that_ran("plan", {"plan.csv"}, plan_checks));
  std::cerr << "pivotal run: plan: CoM displacement (" << plan.displacement_m.x() << ", " << plan.displacement_m.y() << ") m\n";
  if (!stages.back().passed) {
    stages.push_back(reports::stage_not_run("simulate", plan_ok ? "the task cannot be done: " + pre.headline
                                                                : "the plan failed a check: the sequence cannot be carried out"));
    stages.push_back(reports::stage_not_run("identify", "nothing simulated to identify from"));
    stages.push_back(reports::stage_not_run("validate", "nothing simulated to validate"));
    return finish();
  }

  // 2. Simulate, and the margins of its trace (with the preflight's grip where the
  // scenario sets none).
  const models::Scenario sc_run = scenario_to_simulate("pivotal run", sc, pre);
  const SimulatedRun sim = simulate_into("pivotal run: simulate", sc_run, plan, out);
  const sim::SimulationResult& r = sim.result;
  const analysis::MarginsSummary& m = sim.margins;
  const analysis::SimulateFigures& f = sim.figures;
  write_file_atomic(out.file("margins.csv"), reports::margins_csv(m));
  nlohmann::json sim_s = reports::simulate_summary(sc_run, r, m, f, inputs, r.wall_s);
  parts["simulate"] = reports::simulate_page(sc_run, plan, r, m, f, sim_s).data;
  summary["simulate"] = sim_s;
  // The simulate keys of SPEC.md at the top level too: `run` is `simulate` and more.
  for (const char* k : {"object", "robot", "grasp", "balance", "equilibrium", "performance", "ignored_inputs", "paper"})
    summary[k] = sim_s[k];
  append_prefixed(checks, "simulate", f.checks);
  stages.push_back(reports::stage_that_ran("simulate", {"trace.csv", "margins.csv"}, f.checks));
  char line[256];
  std::snprintf(line, sizeof line, "pivotal run: simulate: object moved (%.4f, %.4f) m, planned (%.4f, %.4f); robot %s\n",
                f.displacement_m.x(), f.displacement_m.y(), f.planned_displacement_m.x(), f.planned_displacement_m.y(),
                r.fell ? "FELL" : "stayed up");
  std::cerr << line;
  if (r.failed) {
    std::ostringstream why;
    why << "numerical failure at t = " << r.failure_t_s << " s: " << r.failure;
    std::cerr << "pivotal run: simulate: " << why.str() << "\n";
    stages.back().passed = false;
    stages.back().numerical_failure = true;
    stages.back().why = why.str();
    stages.push_back(reports::stage_not_run("identify", "the simulation failed numerically: no complete log to identify from"));
    stages.push_back(reports::stage_not_run("validate", "the simulation failed numerically: no complete trace to validate"));
    return finish();
  }
  if (r.stopped) {
    const std::string why = "interrupted by " + interrupt_signal_name() + " at t = " + std::to_string(r.sim_s) + " s";
    stages.back().passed = false;
    stages.back().why = why;
    stages.push_back(reports::stage_not_run("identify", why + ": no complete log to identify from"));
    stages.push_back(reports::stage_not_run("validate", why + ": no complete trace to validate"));
    return finish();
  }

  // 3. Identify the object from the simulated log, against what was simulated.
  try {
    // Default options, as a user would run it: the dynamics are in the model.
    const estimation::IdentifyOptions id_opt;
    const estimation::IdentifySummary id = estimation::identify_object(r.trace, sc, id_opt);
    nlohmann::json id_s = reports::identify_summary(sc, id, id_opt, {{"log", (out.dir() / "trace.csv").string()}}, 0.0);
    write_file_atomic(out.file("residuals.csv"), reports::identify_residuals_csv(id));
    parts["identify"] = reports::identify_page(sc, id, id_s).data;
    summary["identify"] = id_s;
    std::vector<Check> id_checks = id.checks;
    // Against what was simulated (estimation::identify_against_truth).
    for (Check& c : estimation::identify_against_truth(id, sc.object)) id_checks.push_back(std::move(c));
    append_prefixed(checks, "identify", id_checks);
    stages.push_back(reports::stage_that_ran("identify", {"residuals.csv"}, id_checks));
  } catch (const InputError& e) {
    // The simulated log cannot be identified from (e.g. too few samples off the face):
    // the stage could not run, a failed run (exit 1), not bad input of the user's.
    stages.push_back(reports::stage_not_run("identify", std::string("the simulated log cannot be identified from: ") + e.what()));
  } catch (const estimation::NumericalError& e) {
    reports::Stage s = reports::stage_not_run("identify", std::string("numerical failure: ") + e.what());
    s.ran = true;
    s.numerical_failure = true;
    stages.push_back(s);
  }

  // 4. Validate the simulated trace against the reference (the paper's figures unless the
  // scenario names another).
  {
    const analysis::ValidateSummary v = validate_trace(r.trace, sc, ref);
    nlohmann::json v_s = reports::validate_summary(sc, ref, v, {{"trace", (out.dir() / "trace.csv").string()}, {"reference", ref.source}}, 0.0);
    write_file_atomic(out.file("validate.csv"), reports::validate_csv(v));
    parts["validate"] = reports::validate_page(sc, v, v_s).data;
    summary["validate"] = v_s;
    append_prefixed(checks, "validate", v.checks);
    stages.push_back(reports::stage_that_ran("validate", {"validate.csv"}, v.checks));
    std::cerr << "pivotal run: validate: " << describe_validation(v) << "\n";
  }
  return finish();
}

int simulate_command(const std::string& scenario_arg, const models::ScenarioLimits& limits, OutputSet& out) {
  const auto t0 = Clock::now();
  const models::Scenario sc = models::load_scenario(scenario_arg, limits);
  models::check_simulation_inputs(sc);
  const models::Plan plan = models::plan_pivot(sc);
  const std::vector<Check> plan_checks = analysis::plan_checks(plan);
  const analysis::Preflight pre = analysis::preflight(sc, plan);
  if (!all_passed(plan_checks) || !pre.feasible) {
    // Nothing simulated: the summary holds the plan's checks and the preflight's, which say why.
    std::vector<Check> checks = plan_checks;
    for (Check& c : prefixed("preflight", pre.checks)) checks.push_back(std::move(c));
    nlohmann::json summary = reports::summary_base("simulate", sc.name, {{"scenario", sc.source}}, checks, seconds_since(t0));
    summary["simulated"] = false;
    summary["preflight"] = preflight_json(pre);
    const std::string why = !all_passed(plan_checks) ? "the sequence cannot be carried out (see the failed plan checks)"
                                                     : "the task cannot be done: " + pre.headline;
    summary["headline"] = why;
    commit(out, summary, exit_code(false));
    report_failed_checks("simulate", checks);
    std::cerr << "pivotal simulate: " << why << "; nothing simulated; wrote " << (out.dir() / "summary.json").string() << "\n";
    return exit_code(false);
  }
  // The grip the preflight chose where the scenario sets none.
  const models::Scenario sc_run = scenario_to_simulate("pivotal simulate", sc, pre);
  const SimulatedRun sim = simulate_into("pivotal simulate", sc_run, plan, out);
  const sim::SimulationResult& r = sim.result;
  const analysis::MarginsSummary& m = sim.margins;
  const analysis::SimulateFigures& f = sim.figures;
  nlohmann::json summary = reports::simulate_summary(sc_run, r, m, f, {{"scenario", sc.source}}, 0.0);
  summary["preflight"] = preflight_json(pre);
  summary["wall_s"] = seconds_since(t0);
  write_file_atomic(out.file("report.html"), reports::render_html(reports::simulate_page(sc_run, plan, r, m, f, summary)));
  const int code = interrupted() ? interrupt_exit_code() : r.failed ? kNumericalFailure : exit_code(all_passed(f.checks));
  commit(out, summary, code);
  const std::size_t passed = count_passed(f.checks);
  char line[320];
  std::snprintf(line, sizeof line,
                "pivotal simulate: %s: %.2f s simulated (%.2fx real time); object moved (%.4f, %.4f) m, planned (%.4f, %.4f); "
                "robot %s; %zu/%zu checks passed",
                sc.name.c_str(), r.sim_s, r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0, f.displacement_m.x(), f.displacement_m.y(),
                f.planned_displacement_m.x(), f.planned_displacement_m.y(), r.fell ? "FELL" : "stayed up", passed, f.checks.size());
  std::cerr << line << "; wrote " << (out.dir() / "summary.json").string() << ", trace.csv, report.html\n";
  if (r.failed)
    std::cerr << "pivotal simulate: numerical failure at t = " << r.failure_t_s << " s: " << r.failure
              << " (the trace holds everything up to then)\n";
  else
    report_failed_checks("simulate", f.checks);
  return code;
}

int margins_command(const std::string& trace_path, const std::string& scenario_arg, OutputSet& out) {
  const auto t0 = Clock::now();
  const models::Scenario sc = models::load_scenario(scenario_arg.empty() ? "paper" : scenario_arg);
  models::TraceReadOptions opt;
  opt.required = analysis::margins_required_columns();
  opt.stop = [] { return interrupted(); };
  // The log streamed (issue 14): block by block into the margins, margins.csv written as
  // the samples come, the report from a bounded thinning; memory is flat in the log's length.
  std::optional<analysis::MarginsStream> stream;
  std::optional<reports::MarginsThinning> thinning;
  StreamedFile csv(out.file("margins.csv"));
  const models::TraceScan scan = models::scan_trace_file(trace_path, opt, [&](const models::Trace& block) {
    if (!stream) {
      thinning.emplace(block.names);
      stream.emplace(sc, analysis::MarginsOptions{}, block.names, block.source,
                     [&](const analysis::MarginsSample& x, const double* raw) {
                       reports::append_margins_csv_row(csv.buffer(), x, stream->has_pose(), stream->has_zmp());
                       thinning->add(x, raw);
                     });
      csv.buffer() = reports::margins_csv_header(stream->has_zmp());
    }
    stream->add(block);
    csv.flush_if_full();
  });
  if (!stream) throw Interrupted("while reading the trace, before its first rows");  // no rows: read stopped
  analysis::MarginsSummary m = stream->finish();
  csv.close();
  models::Trace thinned;
  thinning->finish(m.series, thinned);
  thinned.source = trace_path;
  nlohmann::json summary = reports::margins_summary(sc, m, {{"trace", trace_path}, {"scenario", sc.source}}, 0.0);
  if (scan.stopped) summary["rows_read"] = scan.rows;
  summary["wall_s"] = seconds_since(t0);
  write_file_atomic(out.file("report.html"), reports::render_html(reports::margins_page(sc, m, summary, &thinned)));
  const int code = exit_code(all_passed(m.checks));
  commit(out, summary, code);
  const std::size_t passed = count_passed(m.checks);
  char line[256];
  std::snprintf(line, sizeof line, "pivotal margins: %zu samples, minimum margin %.4f m at t = %.3f s, %zu outside, %zu/%zu checks passed",
                m.samples, m.margin.value, m.margin.t_s, m.samples_outside, passed, m.checks.size());
  std::cerr << line << "; wrote " << (out.dir() / "summary.json").string() << ", margins.csv, report.html\n";
  if (scan.stopped)
    std::cerr << "pivotal margins: interrupted by " << interrupt_signal_name() << " after " << scan.rows
              << " rows: the figures are those of the rows read\n";
  report_failed_checks("margins", m.checks);
  return code;
}

namespace {

// "KG:SIGMA", both positive and finite.
estimation::MassPrior parse_mass_prior(const std::string& text) {
  const auto colon = text.find(':');
  const auto bad = [&] {
    return InputError("--mass-prior", 0, 0, "expected KG:SIGMA with a positive mass and a positive sigma, found '" + text + "'");
  };
  if (colon == std::string::npos) throw bad();
  estimation::MassPrior p;
  const auto number = [&](std::string_view s, double& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v) || !(v > 0.0)) throw bad();
  };
  number(std::string_view(text).substr(0, colon), p.mass_kg);
  number(std::string_view(text).substr(colon + 1), p.sigma_kg);
  return p;
}

// "MASS_SHARE:H_M:V_M", each finite and 0 (off) or positive: the reporting limits.
void parse_precision(const std::string& text, estimation::IdentifyOptions& opt) {
  const auto bad = [&] {
    return InputError("--precision", 0, 0,
                      "expected MASS_SHARE:H_M:V_M, three numbers 0 (off) or positive, found '" + text + "'");
  };
  double v[3] = {};
  std::size_t from = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t to = k < 2 ? text.find(':', from) : text.size();
    if (to == std::string::npos) throw bad();
    const std::string_view s = std::string_view(text).substr(from, to - from);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v[k]);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v[k]) || v[k] < 0.0) throw bad();
    from = to + 1;
  }
  opt.max_sigma_mass_share = v[0];
  opt.max_sigma_com_horizontal_m = v[1];
  opt.max_sigma_com_vertical_m = v[2];
}

}  // namespace

int identify_command(const std::string& log_path, const std::string& scenario_arg, const std::string& mass_prior,
                     bool hand_bias, double max_angular_acceleration_radps2, bool dynamics, const std::string& precision,
                     OutputSet& out) {
  const auto t0 = Clock::now();
  estimation::IdentifyOptions opt;
  opt.max_angular_acceleration_radps2 = max_angular_acceleration_radps2;
  opt.dynamics = dynamics;
  if (!mass_prior.empty()) opt.mass_prior = parse_mass_prior(mass_prior);
  opt.estimate_hand_bias = hand_bias;
  if (!precision.empty()) parse_precision(precision, opt);
  if (const std::string why = opt.validate(); !why.empty())
    throw InputError("identify options (--mass-prior, --quasi-static, --precision)", 0, 0, why);
  const models::Scenario sc = models::load_scenario(scenario_arg.empty() ? "paper" : scenario_arg);
  models::TraceReadOptions ropt;
  ropt.required = estimation::identify_required_columns();
  ropt.stop = [] { return interrupted(); };
  estimation::IdentifySummary r;
  try {
    // Streamed (issue 14): the log read twice in blocks, memory flat in its length.
    r = estimation::identify_log_file(log_path, sc, opt, ropt);
  } catch (const estimation::NumericalError& e) {
    nlohmann::json s = reports::summary_base("identify", sc.name, {{"log", log_path}, {"scenario", sc.source}}, {},
                                             seconds_since(t0));
    s["passed"] = false;
    s["numerical_failure"] = e.what();
    commit(out, s, kNumericalFailure);
    std::cerr << "pivotal identify: numerical failure: " << e.what() << "\n";
    return kNumericalFailure;
  }
  nlohmann::json summary = reports::identify_summary(sc, r, opt, {{"log", log_path}, {"scenario", sc.source}}, 0.0);
  write_file_atomic(out.file("residuals.csv"), reports::identify_residuals_csv(r));
  summary["wall_s"] = seconds_since(t0);
  write_file_atomic(out.file("report.html"), reports::render_html(reports::identify_page(sc, r, summary)));
  const int code = exit_code(all_passed(r.checks));
  commit(out, summary, code);
  std::ostringstream line;
  line << "pivotal identify: " << r.samples_used << " of " << r.samples_total << " samples used";
  if (r.fit_stride > 1)  // a long log: the counts are of the rows fitted
    line << " (" << r.samples_used << " of " << r.t_s.size() << " rows fitted: one in " << r.fit_stride << ")";
  line << ", mass ";
  if (r.robust.mass.value)
    line << *r.robust.mass.value << " +- " << r.robust.mass.std << " kg" << (r.robust.mass.precise ? "" : " (coarse)");
  else line << "not identifiable";
  line << ", CoM ";
  for (std::size_t k = 0; k < 3; ++k)
    line << (k ? ", " : "(")
         << (r.robust.com.value[k] ? std::to_string(*r.robust.com.value[k]) + (r.robust.com.component_precise[k] ? "" : " (coarse)")
                                   : std::string("null"));
  line << ") m";
  std::cerr << line.str() << "; wrote " << (out.dir() / "summary.json").string() << ", residuals.csv, report.html\n";
  if (!r.couples.warning.empty()) std::cerr << "pivotal identify: warning: " << r.couples.warning << "\n";
  report_failed_checks("identify", r.checks);
  return code;
}

int validate_command(const std::string& trace_path, const std::string& reference_arg, const std::string& scenario_arg,
                     OutputSet& out) {
  const auto t0 = Clock::now();
  const models::Scenario sc = models::load_scenario(scenario_arg.empty() ? "paper" : scenario_arg);
  const models::Reference ref = models::load_reference(reference_arg);
  const models::Trace trace = models::read_trace_file(trace_path);
  throw_if_interrupted("while reading the trace");
  const analysis::ValidateSummary v = validate_trace(trace, sc, ref);
  nlohmann::json summary = reports::validate_summary(
      sc, ref, v, {{"trace", trace_path}, {"reference", reference_arg}, {"scenario", sc.source}}, 0.0);
  write_file_atomic(out.file("validate.csv"), reports::validate_csv(v));
  summary["wall_s"] = seconds_since(t0);
  write_file_atomic(out.file("report.html"), reports::render_html(reports::validate_page(sc, v, summary)));
  const int code = exit_code(all_passed(v.checks));
  commit(out, summary, code);
  std::cerr << "pivotal validate: " << describe_validation(v) << "; wrote " << (out.dir() / "summary.json").string()
            << ", validate.csv, report.html\n";
  if (!v.only_in_trace.empty() || !v.only_in_reference.empty())
    std::cerr << "pivotal validate: " << v.only_in_trace.size() << " signal(s) only in the trace, " << v.only_in_reference.size()
              << " only in the reference (listed in summary.json comparison)\n";
  report_failed_checks("validate", v.checks);
  return code;
}

int inspect_command(const std::string& trace_path, const std::vector<std::string>& require) {
  static const std::map<std::string, const std::vector<std::string>*> groups = {
      {"pose", &models::kObjectPoseColumns}, {"hands", &models::kHandPointColumns},
      {"forces", &models::kHandForceColumns}, {"floor", &models::kFloorForceColumns},
      {"com", &models::kRobotComColumns},    {"feet", &models::kFootColumns},
      {"zmp", &models::kZmpColumns}};
  models::TraceReadOptions opt;
  for (const auto& g : require) {
    const auto it = groups.find(g);
    if (it == groups.end())
      throw InputError("--require", 0, 0, "unknown column group '" + g +
                                              "' (expected pose, hands, forces, floor, com, feet or zmp)");
    opt.required.insert(opt.required.end(), it->second->begin(), it->second->end());
  }
  // Streamed: every value checked, memory flat in the log's length.
  opt.stop = [] { return interrupted(); };
  double t_first = 0.0, t_last = 0.0;
  const models::TraceScan scan = models::scan_trace_file(trace_path, opt, [&](const models::Trace& block) {
    const auto& t = block.column("t");
    if (block.first_row == 0) t_first = t.front();
    t_last = t.back();
  });
  throw_if_interrupted("while reading the trace");
  const double span = t_last - t_first;
  std::cout << trace_path << ": " << scan.rows << " rows, " << scan.names.size() << " columns, t from " << t_first
            << " to " << t_last << " s";
  if (scan.rows > 1) std::cout << " (mean rate " << (static_cast<double>(scan.rows) - 1) / span << " Hz)";
  std::cout << "\n";
  return kOk;
}

}  // namespace pivotal::app
