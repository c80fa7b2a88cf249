// A verification check as it appears in summary.json: {"name", "value", "limit", "passed"}.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace pivotal {

struct Check {
  enum class Relation { AtMost, AtLeast };  // passed when value <= limit, or value >= limit
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  Relation relation = Relation::AtMost;
  bool passed = false;
  std::string unit;    // e.g. "m"; shown in the report
  std::string detail;  // one sentence for the report: what failed and where
  // The instant the value was found at (the worst sample), NaN when it is not one instant;
  // and the report's series that shows it (reports/web/DATA.md), empty when none does.
  double t_s = std::numeric_limits<double>::quiet_NaN();
  std::string signal;
};

Check make_check(std::string name, double value, Check::Relation relation, double limit, std::string unit,
                 std::string detail = {});

bool all_passed(const std::vector<Check>& checks);

}  // namespace pivotal
