// The reports alone (find_package(pivotal COMPONENTS reports)), as a user who reports on a
// hardware log: no simulator linked or loaded. A standing log (no hand force, the CoM over
// the soles' middle) has its balancing point at the CoM, whose margin to the soles' hull is
// half a sole's length; its margins page is one self-contained HTML file.
#include <cmath>
#include <cstdio>
#include <string>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/margins_report.h"

int main() {
  const auto& sc = pivotal::models::paper_scenario();
  pivotal::models::Trace log;
  log.source = "standing.csv";
  for (const char* c : {"t", "rh_x", "rh_y", "rh_z", "lh_x", "lh_y", "lh_z", "rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy",
                        "lh_fz", "com_x", "com_y", "com_z", "lf_x", "lf_y", "lf_yaw", "lf_contact", "rf_x", "rf_y",
                        "rf_yaw", "rf_contact"})
    log.add_column(c);
  const double w = sc.robot.stance_width_m / 2;
  for (int k = 0; k < 50; ++k)
    log.append_row(std::array<double, 24>{0.01 * k, 0.4, -0.2, 0.6, 0.4, 0.2, 0.6, 0, 0, 0, 0, 0, 0, 0.0, 0.0, 0.8, 0.0, w,
                                          0.0, 1.0, 0.0, -w, 0.0, 1.0});
  const pivotal::analysis::MarginsSummary m = pivotal::analysis::compute_margins(log, sc);
  const nlohmann::json summary = pivotal::reports::margins_summary(sc, m, {{"trace", log.source}}, 0.0);
  const std::string html = pivotal::reports::render_html(pivotal::reports::margins_page(sc, m, summary));
  constexpr double kRoundOff_m = 1e-12;
  const double expected = sc.robot.sole_m.x() / 2;
  const bool ok = std::abs(m.margin.value - expected) < kRoundOff_m && html.find("uPlot") != std::string::npos &&
                  html.find("</html>") != std::string::npos;
  std::printf("reports consumer: least margin %.6f m (expected %.6f), page %zu bytes, %s\n", m.margin.value, expected,
              html.size(), ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
