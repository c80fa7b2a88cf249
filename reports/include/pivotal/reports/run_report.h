// The stages of `pivotal run` and its one verdict: summary.json's "stages" (SPEC.md:
// {"ran", "passed", "files", "why"} per stage) and "passed", true only when every stage
// ran and every check of every stage held.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pivotal/models/check.h"

namespace pivotal::reports {

struct Stage {
  std::string name;
  bool ran = false;
  bool passed = false;
  bool numerical_failure = false;  // the integrator or solver gave up (exit 3)
  std::vector<std::string> files;  // what it wrote into the output directory
  std::string why;                 // when it did not run or failed
};

/// A stage that ran: passed when every one of its checks held, else `why` names the
/// failed checks.
Stage stage_that_ran(std::string name, std::vector<std::string> files, const std::vector<Check>& checks);

/// A stage that did not run, and why.
Stage stage_not_run(std::string name, std::string why);

struct RunVerdict {
  bool passed = false;             // every stage ran and passed
  bool numerical_failure = false;  // some stage failed numerically
  std::vector<const Stage*> failed;  // the stages that did not run or failed, in order
};

RunVerdict run_verdict(const std::vector<Stage>& stages);
/// `failed` points into `stages`: a temporary list would leave it dangling (the sanitizer
/// build found a test reading one).
RunVerdict run_verdict(std::vector<Stage>&& stages) = delete;

/// {"name": {"ran", "passed", "files", "why"}} ("why" only where it did not run or failed;
/// "numerical_failure": true where it gave up numerically).
nlohmann::json stages_json(const std::vector<Stage>& stages);

/// The run's verdict in one sentence, for the first line of its report and of stderr:
/// a fall first ("The robot fell at t = 5.05 s: ..."), else a numerical failure, else the
/// first failed stage and how many checks failed, else that every check held. `summary`
/// is the run's summary.json content ("robot", "stages", "checks", "passed").
std::string run_headline(const nlohmann::json& summary);

}  // namespace pivotal::reports
