#include "pivotal/models/error.h"

#include <cmath>

#include "pivotal/models/check.h"

namespace pivotal {

std::string format_input_error(const std::string& file, int line, int column, const std::string& problem) {
  std::string out = file;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  out += ": ";
  out += problem;
  return out;
}

InputError::InputError(std::string file, int line, int column, std::string problem)
    : std::runtime_error(format_input_error(file, line, column, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      problem_(std::move(problem)) {}

Check make_check(std::string name, double value, Check::Relation relation, double limit, std::string unit,
                 std::string detail) {
  Check c;
  c.name = std::move(name);
  c.value = value;
  c.relation = relation;
  c.limit = limit;
  // An infinite value is no verdict (a margin of inf from feet at 1e308 m passed): it fails.
  c.passed = std::isfinite(value) && (relation == Check::Relation::AtMost ? value <= limit : value >= limit);
  c.unit = std::move(unit);
  c.detail = std::move(detail);
  return c;
}

bool all_passed(const std::vector<Check>& checks) {
  for (const auto& c : checks)
    if (!c.passed) return false;
  return true;
}

}  // namespace pivotal

#include <cstdio>
#include <cstdlib>

#include "pivotal/models/check_macros.h"

namespace pivotal::detail {

void demand_failed(const char* condition, const char* file, int line, const char* message) {
  std::fprintf(stderr, "pivotal: internal error: %s:%d: failed PIVOTAL_DEMAND(%s)%s%s\n", file, line, condition,
               message ? ": " : "", message ? message : "");
  std::abort();
}

}  // namespace pivotal::detail
