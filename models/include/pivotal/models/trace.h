// The trace / log CSV of SPEC.md: one format for simulated traces and for logs from a
// real robot. Stored column-major, every column a double; extra columns are kept.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace pivotal::models {

// Column groups. A consumer asks for the groups it needs; order in the file is free.
inline const std::vector<std::string> kObjectPoseColumns = {"obj_x",  "obj_y",  "obj_z", "obj_qw",
                                                            "obj_qx", "obj_qy", "obj_qz"};
inline const std::vector<std::string> kHandPointColumns = {"rh_x", "rh_y", "rh_z", "lh_x", "lh_y", "lh_z"};
inline const std::vector<std::string> kHandForceColumns = {"rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz"};
inline const std::vector<std::string> kFloorForceColumns = {"fo_fx", "fo_fy", "fo_fz"};
inline const std::vector<std::string> kRobotComColumns = {"com_x", "com_y", "com_z"};
inline const std::vector<std::string> kFootColumns = {"lf_x", "lf_y", "lf_yaw", "lf_contact",
                                                      "rf_x", "rf_y", "rf_yaw", "rf_contact"};
inline const std::vector<std::string> kZmpColumns = {"zmp_x", "zmp_y"};
// The robot's angular momentum about its CoM, world (kg m^2/s): optional, a simulator's.
inline const std::vector<std::string> kAngularMomentumColumns = {"com_Lx", "com_Ly", "com_Lz"};

// A logged quaternion is a unit quaternion if | |q| - 1 | is within this: logs print
// 4 or more significant digits (error below 1e-4) and consumers renormalise; anything
// further off is not a rotation, and usually means the wrong columns.
inline constexpr double kQuaternionNormTolerance = 1e-3;

struct Trace {
  std::string source;              // file name, for messages
  std::vector<std::string> names;  // header, in file order
  std::vector<std::vector<double>> columns;
  // The index in the file of this trace's first row: 0 for a whole trace, the block's
  // first row for a block of a streamed one (scan_trace_file).
  std::size_t first_row = 0;

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  /// Index of a column, or -1.
  int find(std::string_view name) const;
  bool has(std::string_view name) const { return find(name) >= 0; }
  /// The column; asserting that it exists (ask for it as required when reading).
  const std::vector<double>& column(std::string_view name) const;
  /// The file line a row was read from (header is line 1; rows are contiguous).
  int line_of_row(std::size_t row) const { return static_cast<int>(first_row + row) + 2; }

  /// Building a trace: add columns, then append rows of that many values.
  int add_column(std::string name);
  void append_row(const double* values, std::size_t count);
  template <class Row>
  void append_row(const Row& values) {
    append_row(std::data(values), std::size(values));
  }
};

struct TraceReadOptions {
  std::vector<std::string> required;  // columns the consumer needs; "t" always is
  double quaternion_norm_tolerance = kQuaternionNormTolerance;
  // Asked between blocks of the file (every 4 MiB): true stops the reading there, keeping
  // the rows read so far (an interrupt: the command writes what was computed).
  std::function<bool()> stop = nullptr;
};

/// True when every column of an optional group is present, false when none is; an
/// InputError (line 1, naming the first missing column) when only some are.
bool has_column_group(const Trace& trace, const std::vector<std::string>& group, const std::string& what);

// The farthest a logged position may be from the world origin: a lab, a warehouse or a
// motion-capture frame is within a few hundred metres; beyond 10 km a value is a wrong
// unit or a sentinel (feet at 1e308 m gave an infinite margin that passed).
inline constexpr double kMaxLoggedPosition_m = 1e4;
/// Throws InputError naming the line and column of the first value of these columns (those
/// present) beyond kMaxLoggedPosition_m in magnitude.
void check_positions(const Trace& trace, const std::vector<std::string>& columns);
/// Every position column of the SPEC's groups (hands, object, CoM, feet, ZMP).
const std::vector<std::string>& position_columns();

/// The object pose columns (kObjectPoseColumns) of a trace, resolved once. The trace must
/// have them and outlive this.
class ObjectPoseColumns {
 public:
  explicit ObjectPoseColumns(const Trace& trace);
  Eigen::Matrix3d R_WO(std::size_t row) const;  // from the renormalised quaternion
  Eigen::Vector3d p_WO(std::size_t row) const;

 private:
  std::array<const std::vector<double>*, 7> c_{};
};

/// Reads a trace file, streaming it in blocks. Throws InputError with line and column.
Trace read_trace_file(const std::filesystem::path& path, const TraceReadOptions& options = {});
/// What scan_trace_file read.
struct TraceScan {
  std::vector<std::string> names;  // the header
  std::size_t rows = 0;            // data rows read
  bool stopped = false;            // TraceReadOptions::stop cut the reading short
};
// Rows per block of a streamed trace: 4096 rows of an 87-column trace are 2.8 MB.
inline constexpr std::size_t kTraceBlockRows = 4096;
/// Reads a trace file block by block, with memory flat in the file's length: `on_block`
/// gets each block of at most block_rows rows in file order (Trace::first_row its first
/// row's index), every value checked as read_trace_file checks it. Throws InputError with
/// line and column (after the blocks before the error were delivered).
TraceScan scan_trace_file(const std::filesystem::path& path, const TraceReadOptions& options,
                          const std::function<void(const Trace&)>& on_block, std::size_t block_rows = kTraceBlockRows);
/// The same over text held in memory (the fuzzer compares it with parse_trace).
TraceScan scan_trace(std::string_view text, const std::string& source, const TraceReadOptions& options,
                     const std::function<void(const Trace&)>& on_block, std::size_t block_rows = kTraceBlockRows);
/// Parses trace text held in memory (tests, benchmarks).
Trace parse_trace(std::string_view text, const std::string& source, const TraceReadOptions& options = {});

/// Rows [from, to) of a trace as a block of it (first_row set: messages name the file's lines).
Trace rows_of(const Trace& trace, std::size_t from, std::size_t to);

/// CSV text of a trace: shortest round-trip representation of every value.
std::string format_trace(const Trace& trace);
/// Writes a trace atomically (write, then rename).
void write_trace_file(const std::filesystem::path& path, const Trace& trace);

}  // namespace pivotal::models
