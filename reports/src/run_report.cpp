#include "pivotal/reports/run_report.h"

namespace pivotal::reports {

Stage stage_that_ran(std::string name, std::vector<std::string> files, const std::vector<Check>& checks) {
  Stage s;
  s.name = std::move(name);
  s.ran = true;
  s.passed = all_passed(checks);
  s.files = std::move(files);
  for (const Check& c : checks)
    if (!c.passed) s.why += (s.why.empty() ? "check failed: " : "; ") + c.name;
  return s;
}

Stage stage_not_run(std::string name, std::string why) {
  Stage s;
  s.name = std::move(name);
  s.why = std::move(why);
  return s;
}

RunVerdict run_verdict(const std::vector<Stage>& stages) {
  RunVerdict v;
  v.passed = !stages.empty();
  for (const Stage& s : stages) {
    if (s.ran && s.passed) continue;
    v.passed = false;
    v.numerical_failure = v.numerical_failure || s.numerical_failure;
    v.failed.push_back(&s);
  }
  return v;
}

nlohmann::json stages_json(const std::vector<Stage>& stages) {
  nlohmann::json j = nlohmann::json::object();
  for (const Stage& s : stages) {
    nlohmann::json e = {{"ran", s.ran}, {"passed", s.ran && s.passed}, {"files", s.files}};
    if (!(s.ran && s.passed)) e["why"] = s.why;
    if (s.numerical_failure) e["numerical_failure"] = true;
    j[s.name] = e;
  }
  return j;
}

}  // namespace pivotal::reports
