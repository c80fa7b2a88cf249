#include "pivotal/models/trace.h"

#include "pivotal/models/check_macros.h"

#include <Eigen/Geometry>
#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <fstream>
#include <functional>
#include <unordered_map>

#include "pivotal/models/error.h"
#include "pivotal/models/io.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::models {

int Trace::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& Trace::column(std::string_view name) const {
  const int i = find(name);
  PIVOTAL_DEMAND_MSG(i >= 0, "column not read: list it in TraceReadOptions::required");
  return columns[static_cast<std::size_t>(i)];
}

int Trace::add_column(std::string name) {
  PIVOTAL_DEMAND(find(name) < 0);
  names.push_back(std::move(name));
  columns.emplace_back();
  return static_cast<int>(names.size()) - 1;
}

void Trace::append_row(const double* values, std::size_t count) {
  PIVOTAL_DEMAND(count == columns.size());
  for (std::size_t i = 0; i < count; ++i) columns[i].push_back(values[i]);
}

Trace rows_of(const Trace& tr, std::size_t from, std::size_t to) {
  PIVOTAL_DEMAND(from <= to && to <= tr.rows());
  Trace b;
  b.source = tr.source;
  b.names = tr.names;
  b.first_row = tr.first_row + from;
  b.columns.resize(tr.columns.size());
  for (std::size_t c = 0; c < tr.columns.size(); ++c)
    b.columns[c].assign(tr.columns[c].begin() + static_cast<std::ptrdiff_t>(from), tr.columns[c].begin() + static_cast<std::ptrdiff_t>(to));
  return b;
}

bool has_column_group(const Trace& tr, const std::vector<std::string>& group, const std::string& what) {
  std::size_t present = 0;
  std::string missing;
  for (const auto& c : group) {
    if (tr.has(c)) ++present;
    else if (missing.empty()) missing = c;
  }
  if (present == 0) return false;
  if (present < group.size())
    throw InputError(tr.source, 1, 0,
                     "the " + what + " columns are incomplete: '" + missing + "' is missing (expected all of them or none)");
  return true;
}

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string shown(std::string_view s) {
  constexpr std::size_t kMaxShown = 24;
  std::string out(s.substr(0, kMaxShown));
  if (s.size() > kMaxShown) out += "...";
  return "'" + out + "'";
}

// Streaming parser: header first, then whole lines, one at a time.
class Parser {
 public:
  Parser(std::string source, const TraceReadOptions& opt) : opt_(opt) { trace_.source = std::move(source); }
  /// Streamed: every block_rows rows go to on_block and are dropped.
  Parser(std::string source, const TraceReadOptions& opt, const std::function<void(const Trace&)>& on_block,
         std::size_t block_rows)
      : Parser(std::move(source), opt) {
    PIVOTAL_DEMAND(block_rows > 0);
    on_block_ = &on_block;
    block_rows_ = block_rows;
  }

  void line(std::string_view text) {
    ++line_no_;
    if (!header_done_) return header(text);
    if (trim(text).empty()) {
      ++blank_run_;
      if (blank_line_ == 0) blank_line_ = line_no_;
      return;
    }
    if (blank_run_ > 0) fail(blank_line_, 0, "empty line inside the data (expected a row of numbers)");
    row(text);
  }

  /// `stopped`: the reading was cut short (an interrupt), so no rows is no error.
  Trace finish(bool stopped = false) {
    if (!header_done_ && !stopped) fail(0, 0, "is empty (expected a header row naming the columns)");
    if (rows_ + trace_.rows() == 0 && !stopped) fail(line_no_, 0, "has a header but no data rows");
    if (on_block_) emit();
    return std::move(trace_);
  }
  std::size_t rows() const { return rows_ + trace_.rows(); }
  const std::vector<std::string>& names() const { return trace_.names; }

 private:
  [[noreturn]] void fail(int line, int col, const std::string& what) const {
    throw InputError(trace_.source, line, col, what);
  }

  void header(std::string_view text) {
    if (text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) text.remove_prefix(3);  // BOM
    if (trim(text).empty()) fail(line_no_, 0, "empty header line (expected column names, e.g. t,obj_x,...)");
    std::size_t start = 0;
    // Names seen, for the duplicate check in O(n log n): a 100,000-column header took 10 s
    // with a linear search per name (issue 14).
    std::set<std::string_view> seen;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string_view raw = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
      const std::string_view name = trim(raw);
      const int col = static_cast<int>(start) + 1;
      if (name.empty()) fail(line_no_, col, "empty column name in the header");
      if (!seen.insert(name).second) fail(line_no_, col, "column '" + std::string(name) + "' appears twice in the header");
      trace_.names.emplace_back(name);  // unique: checked above
      trace_.columns.emplace_back();
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    std::vector<std::string> required = opt_.required;
    required.insert(required.begin(), "t");
    for (const auto& r : required)
      if (!trace_.has(r))
        fail(1, 0, "missing required column '" + r + "' (expected it in the header, which has " +
                       std::to_string(trace_.names.size()) + " columns; SPEC.md names them)");
    t_col_ = trace_.find("t");
    const int qw = trace_.find("obj_qw"), qx = trace_.find("obj_qx"), qy = trace_.find("obj_qy"),
              qz = trace_.find("obj_qz");
    if (qw >= 0 && qx >= 0 && qy >= 0 && qz >= 0) quat_ = {qw, qx, qy, qz};
    values_.resize(trace_.names.size());
    starts_.resize(trace_.names.size());
    header_done_ = true;
  }

  void row(std::string_view text) {
    const std::size_t n = values_.size();
    const char* const begin = text.data();
    const char* p = begin;
    const char* const end = begin + text.size();
    for (std::size_t i = 0; i < n; ++i) {
      const char* field_end = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      if (!field_end) field_end = end;
      if (i + 1 < n && field_end == end)
        fail(line_no_, 0, "has " + std::to_string(i + 1) + " fields (expected " + std::to_string(n) +
                              ", as in the header)");
      if (i + 1 == n && field_end != end)
        fail(line_no_, static_cast<int>(field_end - begin) + 1,
             "has more fields than the header's " + std::to_string(n));
      const char* a = p;
      const char* b = field_end;
      while (a < b && is_blank(*a)) ++a;
      while (b > a && (is_blank(b[-1]) || b[-1] == '\r')) --b;
      if (a < b && *a == '+') ++a;
      starts_[i] = static_cast<int>(a - begin) + 1;
      const std::string_view field(a, static_cast<std::size_t>(b - a));
      double v = 0.0;
      const auto r = std::from_chars(a, b, v);
      if (r.ec == std::errc::result_out_of_range && r.ptr == b)
        fail(line_no_, starts_[i], "column '" + trace_.names[i] + "': " + shown(field) +
                                       " is out of range (expected a finite number)");
      if (r.ec != std::errc() || r.ptr != b || a == b)
        fail(line_no_, starts_[i], "column '" + trace_.names[i] + "': expected a number, found " + shown(field));
      if (!std::isfinite(v))
        fail(line_no_, starts_[i], "column '" + trace_.names[i] + "': expected a finite number, found " + shown(field));
      values_[i] = v;
      p = field_end == end ? end : field_end + 1;
    }
    const double t = values_[static_cast<std::size_t>(t_col_)];
    if (have_prev_ && !(t > prev_t_))
      fail(line_no_, starts_[static_cast<std::size_t>(t_col_)],
           "column 't': time " + std::to_string(t) + " s does not increase (previous row: " +
               std::to_string(prev_t_) + " s; expected strictly increasing time)");
    prev_t_ = t;
    have_prev_ = true;
    if (quat_[0] >= 0) {
      double n2 = 0;
      for (int c : quat_) n2 += values_[static_cast<std::size_t>(c)] * values_[static_cast<std::size_t>(c)];
      const double norm = std::sqrt(n2);
      if (!(std::abs(norm - 1.0) <= opt_.quaternion_norm_tolerance))
        fail(line_no_, starts_[static_cast<std::size_t>(quat_[0])],
             "object quaternion (obj_qw, obj_qx, obj_qy, obj_qz) has norm " + std::to_string(norm) +
                 " (expected a unit quaternion, within " + std::to_string(opt_.quaternion_norm_tolerance) + ")");
    }
    for (std::size_t i = 0; i < n; ++i) trace_.columns[i].push_back(values_[i]);
    if (on_block_ && trace_.rows() >= block_rows_) emit();
  }

  void emit() {
    if (trace_.rows() == 0) return;
    (*on_block_)(trace_);
    rows_ += trace_.rows();
    trace_.first_row = rows_;
    for (auto& c : trace_.columns) c.clear();
  }

  const TraceReadOptions& opt_;
  Trace trace_;
  int line_no_ = 0;
  bool header_done_ = false;
  int blank_run_ = 0;
  int blank_line_ = 0;
  int t_col_ = -1;
  std::array<int, 4> quat_{-1, -1, -1, -1};
  std::vector<double> values_;
  std::vector<int> starts_;
  bool have_prev_ = false;
  double prev_t_ = 0.0;
  const std::function<void(const Trace&)>* on_block_ = nullptr;
  std::size_t block_rows_ = 0;
  std::size_t rows_ = 0;  // rows delivered in blocks
};

// Feeds the complete lines of `buf` to the parser; returns the bytes consumed.
std::size_t feed_lines(Parser& parser, std::string_view buf) {
  std::size_t pos = 0;
  while (true) {
    const void* nl = std::memchr(buf.data() + pos, '\n', buf.size() - pos);
    if (!nl) return pos;
    const std::size_t e = static_cast<std::size_t>(static_cast<const char*>(nl) - buf.data());
    parser.line(buf.substr(pos, e - pos));
    pos = e + 1;
  }
}

// Feeds text held in memory, its last line with or without a newline.
void feed_text(Parser& parser, std::string_view text) {
  const std::size_t used = feed_lines(parser, text);
  if (used < text.size()) parser.line(text.substr(used));
}

}  // namespace

Trace parse_trace(std::string_view text, const std::string& source, const TraceReadOptions& options) {
  Parser parser(source, options);
  feed_text(parser, text);
  return parser.finish();
}

namespace {

// Feeds a file to the parser in 4 MiB blocks (a long log never sits in memory as text);
// returns true when options.stop cut the reading short.
bool feed_file(const std::filesystem::path& path, const TraceReadOptions& options, Parser& parser) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path.string(), 0, 0,
                     std::filesystem::exists(path, ec) ? "is not a regular file (expected a CSV trace)"
                                                       : "no such file (expected a CSV trace)");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path.string(), 0, 0, std::string("cannot be opened: ") + std::strerror(errno));
  constexpr std::size_t kBlock = 1 << 22;
  std::string buf;
  std::size_t have = 0;
  bool stopped = false;
  try {
    while (true) {
      if (options.stop && options.stop()) {
        stopped = true;
        break;
      }
      if (buf.size() < have + kBlock) buf.resize(have + kBlock);
      const std::size_t got = std::fread(buf.data() + have, 1, kBlock, f);
      have += got;
      const std::size_t used = feed_lines(parser, std::string_view(buf.data(), have));
      std::memmove(buf.data(), buf.data() + used, have - used);
      have -= used;
      if (got == 0) break;
    }
    if (std::ferror(f)) throw InputError(path.string(), 0, 0, "read failed");
    if (have > 0 && !stopped) parser.line(std::string_view(buf.data(), have));
  } catch (...) {
    std::fclose(f);
    throw;
  }
  std::fclose(f);
  return stopped;
}

}  // namespace

Trace read_trace_file(const std::filesystem::path& path, const TraceReadOptions& options) {
  Parser parser(path.string(), options);
  const bool stopped = feed_file(path, options, parser);
  return parser.finish(stopped);
}

TraceScan scan_trace(std::string_view text, const std::string& source, const TraceReadOptions& options,
                     const std::function<void(const Trace&)>& on_block, std::size_t block_rows) {
  Parser parser(source, options, on_block, block_rows);
  feed_text(parser, text);
  TraceScan scan;
  scan.names = parser.names();
  scan.rows = parser.rows();
  parser.finish();
  return scan;
}

TraceScan scan_trace_file(const std::filesystem::path& path, const TraceReadOptions& options,
                          const std::function<void(const Trace&)>& on_block, std::size_t block_rows) {
  Parser parser(path.string(), options, on_block, block_rows);
  TraceScan scan;
  scan.stopped = feed_file(path, options, parser);
  scan.names = parser.names();
  scan.rows = parser.rows();
  parser.finish(scan.stopped);
  return scan;
}

std::string format_trace(const Trace& trace) {
  std::string out;
  const std::size_t nc = trace.names.size(), nr = trace.rows();
  out.reserve((nr + 1) * nc * 12);
  for (std::size_t c = 0; c < nc; ++c) {
    if (c) out += ',';
    out += trace.names[c];
  }
  out += '\n';
  char buf[32];
  for (std::size_t r = 0; r < nr; ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      if (c) out += ',';
      const auto res = std::to_chars(buf, buf + sizeof buf, trace.columns[c][r]);
      out.append(buf, res.ptr);
    }
    out += '\n';
  }
  return out;
}

void write_trace_file(const std::filesystem::path& path, const Trace& trace) {
  write_file_atomic(path, format_trace(trace));
}

void check_positions(const Trace& trace, const std::vector<std::string>& columns) {
  for (const std::string& name : columns) {
    const int c = trace.find(name);
    if (c < 0) continue;
    const auto& v = trace.columns[static_cast<std::size_t>(c)];
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!(std::abs(v[i]) <= kMaxLoggedPosition_m))
        throw InputError(trace.source, trace.line_of_row(i), c + 1,
                         "column '" + name + "': expected a position within 10000 m of the origin, found " +
                             std::to_string(v[i]) + " m");
  }
}

const std::vector<std::string>& position_columns() {
  // The schema's position columns (trace_schema.h), in this order.
  static const std::vector<std::string> names = [] {
    namespace ts = trace_schema;
    const auto& pose = ts::kObjectPose.columns;
    const auto& feet = ts::kFeet.columns;  // lf_x lf_y lf_yaw lf_contact rf_x rf_y rf_yaw rf_contact
    std::vector<std::string> n(pose.begin(), pose.begin() + 3);
    for (const auto* g : {&ts::kHandPoints, &ts::kRobotCom}) n.insert(n.end(), g->columns.begin(), g->columns.end());
    n.insert(n.end(), {feet[0], feet[1], feet[4], feet[5]});
    for (const auto* g : {&ts::kCop, &ts::kContactPoint}) n.insert(n.end(), g->columns.begin(), g->columns.end());
    return n;
  }();
  return names;
}

ObjectPoseColumns::ObjectPoseColumns(const Trace& trace) {
  for (std::size_t k = 0; k < c_.size(); ++k) c_[k] = &trace.column(kObjectPoseColumns[k]);
}

Eigen::Matrix3d ObjectPoseColumns::R_WO(std::size_t i) const {
  return Eigen::Quaterniond((*c_[3])[i], (*c_[4])[i], (*c_[5])[i], (*c_[6])[i]).normalized().toRotationMatrix();
}

Eigen::Vector3d ObjectPoseColumns::p_WO(std::size_t i) const { return {(*c_[0])[i], (*c_[1])[i], (*c_[2])[i]}; }

}  // namespace pivotal::models
