// What people and programs read: summary.json, and the self-contained HTML report.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pivotal/models/check.h"

namespace pivotal::reports {

std::string_view version();

/// {"name", "value", "limit", "passed"} per check, plus "relation", "unit", "detail".
nlohmann::json checks_json(const std::vector<Check>& checks);

/// The keys every command's summary.json has (SPEC.md): command, version, scenario,
/// inputs, checks, passed, wall_s. Command-specific keys are added by the caller.
nlohmann::json summary_base(const std::string& command, const std::string& scenario, const nlohmann::json& inputs,
                            const std::vector<Check>& checks, double wall_s);

struct Page {
  std::string title;
  std::string view;     // which renderer of pivotal.js draws the data ("plan", ...)
  nlohmann::json data;  // embedded as JSON; the summary is data["summary"]
  bool needs_3d = true;  // three.js is inlined only where a view draws with it
};

/// The page's numbers are embedded at this many significant digits (the CSV files and
/// summary.json keep every digit): 1e-6 of a value is below what a plot or a table shows,
/// and the page is half the size of one at 17 digits.
inline constexpr int kPageSignificantDigits = 6;

/// One self-contained HTML file: template, inlined libraries, the data as JSON.
std::string render_html(const Page& page);

/// A number for JSON: non-finite values become null (JSON has no NaN or infinity).
nlohmann::json json_number(double v);

/// Appends v to CSV text: shortest round-trip form; "nan" for a value that does not exist.
void append_csv_number(std::string& out, double v);

/// The reports' time series are thinned to at most this many samples (the CSV files keep
/// them all): a browser plot does not need more, and the page stays small.
inline constexpr std::size_t kMaxPlotSamples = 6000;

/// The sample indices a report plots: every k-th of n so that at most `max_samples`
/// remain, always the last, and every index in `keep` (outliers, the worst instant).
std::vector<std::size_t> plot_rows(std::size_t n, std::size_t max_samples, const std::vector<std::size_t>& keep = {});

/// JSON text with a trailing newline, written atomically.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& j);
/// The text write_json_file writes.
std::string json_text(const nlohmann::json& j);

}  // namespace pivotal::reports
