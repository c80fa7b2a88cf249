#include "pivotal/reports/run_report.h"

#include <cstdio>

namespace pivotal::reports {

std::string run_headline(const nlohmann::json& s) {
  char b[512];
  if (s.contains("robot") && s["robot"].value("fell", false)) {
    std::snprintf(b, sizeof b, "The robot fell at t = %.2f s: %s.", s["robot"].value("fell_t_s", 0.0),
                  s["robot"].value("fell_reason", std::string("no reason recorded")).c_str());
    return b;
  }
  std::size_t failed = 0;
  for (const auto& c : s["checks"]) failed += c.value("passed", false) ? 0 : 1;
  for (const auto& [name, st] : s["stages"].items()) {
    if (st.value("numerical_failure", false)) return "The " + name + " stage failed numerically: " + st.value("why", std::string()) + ".";
  }
  for (const auto& [name, st] : s["stages"].items())
    if (!st.value("ran", false)) return "The " + name + " stage did not run: " + st.value("why", std::string()) + ".";
  if (s.value("passed", false)) {
    std::snprintf(b, sizeof b, "Every stage ran and all %zu checks held.", s["checks"].size());
    return b;
  }
  std::snprintf(b, sizeof b, "%zu of %zu checks failed", failed, s["checks"].size());
  std::string out = b;
  std::string first;
  for (const auto& c : s["checks"])
    if (!c.value("passed", false)) {
      first = c.value("name", std::string());
      break;
    }
  return out + (first.empty() ? "." : ", first: " + first + ".");
}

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
