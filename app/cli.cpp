// Command-line layer: parses the arguments, runs one command, and turns every user
// error into one line `pivotal: error: ...` and exit 2 (the only place that does).
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "commands.h"
#include "pivotal/models/error.h"
#include "pivotal/models/interrupt.h"
#include "pivotal/models/output_set.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/report.h"

namespace pivotal::app {

namespace {
// A message on one line, whatever it quotes: a control character (a newline in a YAML
// key, say) is written as its C escape (issue 14: a key "a\nb" printed across two lines).
std::string one_line(std::string_view m) {
  std::string out;
  out.reserve(m.size());
  for (const char c : m) {
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          static const char* hex = "0123456789abcdef";
          out += "\\x";
          out += hex[(static_cast<unsigned char>(c) >> 4) & 0xf];
          out += hex[static_cast<unsigned char>(c) & 0xf];
        } else {
          out += c;
        }
    }
  }
  return out;
}

// The files each command may write (SPEC.md); summary.json is every command's.
std::vector<std::string> output_names(const std::string& command) {
  if (command == "run") return {"plan.csv", "trace.csv", "margins.csv", "residuals.csv", "validate.csv", "report.html"};
  if (command == "plan") return {"plan.csv", "report.html"};
  if (command == "simulate") return {"trace.csv", "report.html"};
  if (command == "margins") return {"margins.csv", "report.html"};
  if (command == "identify") return {"residuals.csv", "report.html"};
  if (command == "validate") return {"validate.csv", "report.html"};
  return {};
}

// A command that ended without its results (bad input, an interrupt before anything was
// computed): its set is summary.json alone, saying what was wrong (SPEC.md). Nothing more
// is said if that cannot be written either (the message already names the problem).
void commit_failure(OutputSet* out, const std::string& command, const nlohmann::json& inputs, const std::string& error,
                    int code) {
  if (!out || out->committed()) return;
  try {
    out->discard_files();
    const nlohmann::json s = {{"command", command},
                              {"version", std::string(reports::version())},
                              {"scenario", nullptr},
                              {"inputs", inputs},
                              {"checks", nlohmann::json::array()},
                              {"passed", false},
                              {"wall_s", nullptr},
                              {"exit_code", code},
                              {"error", error},
                              {"interrupted", interrupted()}};
    out->commit(reports::json_text(s));
  } catch (const std::exception&) {
  }
}
}  // namespace

int cli_main(int argc, char** argv) {
  CLI::App app{"Pivotal: verification and analysis of whole-body pivoting manipulation by humanoid robots.\n"
               "Plans, simulates and analyses pivot sequences (Yoshida et al. 2006).",
               "pivotal"};
  app.set_version_flag("--version", std::string(reports::version()));
  app.require_subcommand(1);
  app.fallthrough(false);

  std::string scenario = "paper", out_dir, trace, reference, scenario_opt, mass_prior;
  models::ScenarioLimits limits;
  const auto max_sim = [&](CLI::App* cmd) {
    cmd->add_option("--max-sim-s", limits.max_sequence_s,
                    "allow a sequence (cycles times the steps' durations) of up to this many seconds (default 600, "
                    "at most 86400)")
        ->check(CLI::Range(1.0, models::ScenarioLimits::kLargestMaxSequence_s));
  };
  std::vector<std::string> require;

  auto* run = app.add_subcommand("run", "The main job: plan, simulate, analyse, identify the object from the simulated "
                                        "log, validate against the reference (the paper's figures), report.");
  run->add_option("SCENARIO", scenario, "built-in scenario name (paper) or a scenario YAML file")->capture_default_str();
  run->add_option("--out", out_dir, "output directory (created if missing)")->default_val("pivotal-out");
  max_sim(run);

  auto* plan = app.add_subcommand("plan", "Kinematics only: object pose and hand contact-point trajectories.");
  plan->add_option("SCENARIO", scenario, "built-in scenario name (paper) or a scenario YAML file")->required();
  plan->add_option("--out", out_dir, "output directory (created if missing)")->required();
  max_sim(plan);

  auto* simulate = app.add_subcommand("simulate", "Dynamics of the robot-box-floor system with the controllers in the "
                                                  "loop (impedance grip, eq. 1): trace.csv, summary.json, report.html.");
  simulate->add_option("SCENARIO", scenario, "built-in scenario name or YAML file")->required();
  simulate->add_option("--out", out_dir, "output directory")->required();
  max_sim(simulate);

  auto* margins = app.add_subcommand("margins", "Stability and friction margins of a trace or hardware log.");
  margins->add_option("TRACE", trace, "trace or log CSV")->required();
  margins->add_option("--scenario", scenario_opt, "robot and object description (default: paper)");
  margins->add_option("--out", out_dir, "output directory")->required();

  bool hand_bias = false, no_dynamics = false;
  double quasi_static = 0.0;
  auto* identify = app.add_subcommand("identify", "Object mass and centre of mass from force logs.");
  identify->add_option("LOG", trace, "log CSV (object pose, hand points and forces; fo_* if a force plate was used)")
      ->required();
  identify->add_option("--scenario", scenario_opt, "object geometry (default: paper)");
  identify->add_option("--mass-prior", mass_prior, "prior on the mass, KG:SIGMA (e.g. 3.0:0.2)");
  identify->add_flag("--hand-bias", hand_bias, "also estimate a constant bias per hand force sensor (world frame)");
  std::string precision;
  identify->add_option("--precision", precision,
                       "what a precise value needs: sigma at most MASS_SHARE of the mass, H_M (m) for the horizontal CoM, "
                       "V_M (m) for its height, MASS_SHARE:H_M:V_M (default 0.02:0.006:0.012; 0 turns a limit off); "
                       "coarser values are reported with precise: false");
  identify->add_flag("--no-dynamics", no_dynamics,
                     "the quasi-static balance of eqs. 2-3 without the object's inertia (for logs made without it)");
  identify->add_option("--quasi-static", quasi_static,
                       "use only samples whose object angular acceleration (from the logged pose) is below this, rad/s^2")
      ->check(CLI::Validator(
          [](std::string& v) {
            double x = 0.0;
            const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
            return r.ec == std::errc() && r.ptr == v.data() + v.size() && x > 0.0 && std::isfinite(x)
                       ? std::string()
                       : "expected a positive angular acceleration in rad/s^2, found '" + v + "'";
          },
          "RAD/S2"));
  identify->add_option("--out", out_dir, "output directory")->required();

  auto* validate = app.add_subcommand("validate", "Compare a trace with a reference trace (aligned in time, signal by "
                                                  "signal) or with reference figures, each with its tolerance.");
  validate->add_option("TRACE", trace, "trace or log CSV")->required();
  validate->add_option("--reference", reference,
                       "a reference trace (.csv, default tolerances), a reference file (.yaml: kind trace or figures), "
                       "or paper-figures (the paper's, built in)")
      ->required();
  validate->add_option("--scenario", scenario_opt, "robot and object description (default: paper)");
  validate->add_option("--out", out_dir, "output directory")->required();

  auto* inspect = app.add_subcommand("inspect", "Read and validate a trace or log CSV; print what it holds.");
  inspect->add_option("TRACE", trace, "trace or log CSV")->required();
  inspect->add_option("--require", require,
                      "column groups that must be present: pose, hands, forces, floor, com, feet, zmp")
      ->delimiter(',');

  // A first word that is no option and no command: say so (CLI11 would answer "A
  // subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
    for (std::size_t i = 0; i < commands.size(); ++i) {
      known = known || commands[i]->get_name() == argv[1];
      names += (i == 0 ? "" : i + 1 == commands.size() ? " or " : ", ") + commands[i]->get_name();
    }
    if (!known) {
      std::cerr << "pivotal: error: unknown command '" << one_line(argv[1]) << "' (expected " << names
                << "; see 'pivotal --help')\n";
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kOk;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return kOk;
  } catch (const CLI::CallForVersion&) {
    std::cout << "pivotal " << reports::version() << "\n";
    return kOk;
  } catch (const CLI::ParseError& e) {
    // A bad flag of a command whose --out is given: that directory gets its failure set
    // too (SPEC.md: every exit code writes summary.json where DIR can be written).
    const std::string message = one_line(e.what()) + " (see 'pivotal --help')";
    const std::vector<std::string> names = argc > 1 ? output_names(argv[1]) : std::vector<std::string>{};
    for (int i = 2; i < argc && !names.empty(); ++i) {
      const std::string_view a = argv[i];
      std::string dir;
      if (a == "--out" && i + 1 < argc) dir = argv[i + 1];
      else if (a.rfind("--out=", 0) == 0) dir = std::string(a.substr(6));
      if (dir.empty()) continue;
      OutputSet out(dir, names);
      commit_failure(&out, argv[1], nlohmann::json::object(), message, kBadInput);
      break;
    }
    std::cerr << "pivotal: error: " << message << "\n";
    return kBadInput;
  }

  const std::string command = app.get_subcommands().empty() ? std::string() : app.get_subcommands().front()->get_name();
  std::optional<OutputSet> out;
  if (command != "inspect") out.emplace(out_dir, output_names(command));
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& [k, v] : {std::pair<const char*, const std::string*>{"scenario", command == "run" || command == "plan" || command == "simulate" ? &scenario : &scenario_opt},
                             {"trace", &trace}, {"reference", &reference}})
    if (!v->empty()) inputs[k] = *v;
  install_interrupt_handlers();
  const auto fail = [&](const std::string& message, int code) {
    commit_failure(out ? &*out : nullptr, command, inputs, one_line(message), code);
    std::cerr << "pivotal: error: " << one_line(message) << "\n";
    return code;
  };
  try {
    if (*run) return run_command(scenario, limits, *out);
    if (*plan) return plan_command(scenario, limits, *out);
    if (*inspect) return inspect_command(trace, require);
    if (*simulate) return simulate_command(scenario, limits, *out);
    if (*margins) return margins_command(trace, scenario_opt, *out);
    if (*identify)
      return identify_command(trace, scenario_opt, mass_prior, hand_bias, quasi_static, !no_dynamics, precision, *out);
    if (*validate) return validate_command(trace, reference, scenario_opt, *out);
  } catch (const OutputError& e) {
    // Nothing more can be written: the previous set stays as it was.
    std::cerr << "pivotal: error: cannot write " << one_line((out ? out->shown(e.path()) : e.path()).string()) << ": "
              << one_line(e.why()) << "\n";
    return kOutputError;
  } catch (const Interrupted& e) {
    return fail(e.what(), interrupt_exit_code());
  } catch (const InputError& e) {
    // A read cut short by the signal (a FIFO's blocked read returns) is the interrupt.
    if (interrupted()) return fail(std::string("interrupted by ") + interrupt_signal_name(), interrupt_exit_code());
    return fail(e.what(), kBadInput);
  } catch (const std::exception& e) {
    if (interrupted()) return fail(std::string("interrupted by ") + interrupt_signal_name(), interrupt_exit_code());
    return fail(e.what(), kBadInput);
  }
  return kBadInput;
}

}  // namespace pivotal::app
