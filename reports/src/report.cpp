#include "pivotal/reports/report.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "pivotal/models/io.h"

#define PIVOTAL_ASSET(sym)               \
  extern "C" const char sym[];           \
  extern "C" const char sym##_end[];     \
  static std::string_view sym##_view() { \
    return {sym, static_cast<std::size_t>(sym##_end - sym)}; \
  }
PIVOTAL_ASSET(pivotal_web_template)
PIVOTAL_ASSET(pivotal_web_app)
PIVOTAL_ASSET(pivotal_web_uplot_js)
PIVOTAL_ASSET(pivotal_web_uplot_css)
PIVOTAL_ASSET(pivotal_web_three_js)
#undef PIVOTAL_ASSET

namespace pivotal::reports {

namespace {

void replace_once(std::string& s, std::string_view marker, std::string_view with) {
  const auto at = s.find(marker);
  if (at == std::string::npos) throw std::logic_error("report template lacks " + std::string(marker));
  s.replace(at, marker.size(), with);
}

// Code placed inside <script> must not contain "</script" (it would end the element)
// nor "<!--" (it would change how the HTML parser reads what follows). In JavaScript
// both can only stand inside strings, regular expressions or comments, where
// "<\/script" and "<\!--" mean the same.
std::string script_safe(std::string_view js) {
  std::string out;
  out.reserve(js.size() + 16);
  for (std::size_t i = 0; i < js.size(); ++i) {
    out += js[i];
    if (js[i] != '<') continue;
    const std::string_view rest = js.substr(i + 1);
    std::string head(rest.substr(0, 7));
    for (char& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (head.rfind("/script", 0) == 0 || head.rfind("!--", 0) == 0) out += '\\';
  }
  return out;
}

// JSON inside <script type="application/json">: every '<' (only ever inside a JSON
// string) becomes \u003c, which JSON.parse reads back as '<'.
std::string json_safe(std::string_view json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

}  // namespace

std::string_view version() { return PIVOTAL_VERSION; }

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void append_csv_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "nan";
    return;
  }
  char b[32];
  out.append(b, std::to_chars(b, b + sizeof b, v).ptr);
}

std::vector<std::size_t> plot_rows(std::size_t n, std::size_t max_samples, const std::vector<std::size_t>& keep) {
  std::vector<std::size_t> rows;
  if (n == 0) return rows;
  const std::size_t stride = n > max_samples ? (n + max_samples - 1) / max_samples : 1;
  for (std::size_t i = 0; i < n; i += stride) rows.push_back(i);
  rows.push_back(n - 1);
  for (std::size_t k : keep)
    if (k < n) rows.push_back(k);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

nlohmann::json checks_json(const std::vector<Check>& checks) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : checks) {
    nlohmann::json j = {{"name", c.name},
                        {"value", json_number(c.value)},
                        {"limit", json_number(c.limit)},
                        {"passed", c.passed},
                        {"relation", c.relation == Check::Relation::AtMost ? "<=" : ">="},
                        {"unit", c.unit},
                        {"detail", c.detail}};
    if (std::isfinite(c.t_s)) j["t_s"] = c.t_s;
    if (!c.signal.empty()) j["signal"] = c.signal;
    a.push_back(std::move(j));
  }
  return a;
}

nlohmann::json summary_base(const std::string& command, const std::string& scenario, const nlohmann::json& inputs,
                            const std::vector<Check>& checks, double wall_s) {
  return {{"command", command},   {"version", version()},        {"scenario", scenario},
          {"inputs", inputs},     {"checks", checks_json(checks)}, {"passed", all_passed(checks)},
          {"wall_s", json_number(wall_s)}};
}

namespace {

// Rounds every floating-point number of j to kPageSignificantDigits (in place).
void round_numbers(nlohmann::json& j) {
  if (j.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*g", kPageSignificantDigits, j.get<double>());
    j = std::strtod(b, nullptr);
  } else if (j.is_structured()) {
    for (auto& x : j) round_numbers(x);
  }
}

}  // namespace

std::string render_html(const Page& page) {
  std::string html(pivotal_web_template_view());
  nlohmann::json doc = {{"view", page.view}, {"title", page.title}, {"data", page.data}};
  round_numbers(doc["data"]);
  const std::string data = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string title;
  for (char c : page.title) {
    if (c == '<') title += "&lt;";
    else if (c == '>') title += "&gt;";
    else if (c == '&') title += "&amp;";
    else title += c;
  }
  replace_once(html, "@PIVOTAL_TITLE@", title);
  replace_once(html, "/*@PIVOTAL_UPLOT_CSS@*/", pivotal_web_uplot_css_view());
  replace_once(html, "/*@PIVOTAL_UPLOT_JS@*/", script_safe(pivotal_web_uplot_js_view()));
  // A page without a 3D view goes without three.js (650 KiB).
  replace_once(html, "/*@PIVOTAL_THREE_JS@*/", page.needs_3d ? script_safe(pivotal_web_three_js_view()) : std::string());
  replace_once(html, "/*@PIVOTAL_APP_JS@*/", script_safe(pivotal_web_app_view()));
  replace_once(html, "@PIVOTAL_DATA@", json_safe(data));
  return html;
}

std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& j) { write_file_atomic(path, json_text(j)); }

}  // namespace pivotal::reports
