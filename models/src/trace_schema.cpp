#include "pivotal/models/trace_schema.h"

#include <sstream>

#include "pivotal/models/check_macros.h"

namespace pivotal::models {

namespace trace_schema {

const std::vector<const ColumnGroup*>& groups() {
  static const std::vector<const ColumnGroup*> all = {
      &kTime,        &kRobotCom,     &kFeet,        &kCop,           &kSoleForces,     &kWaist,
      &kBaseOrientation, &kAngularMomentum, &kObjectPose, &kHandPoints, &kHandForces,  &kFloorForce,
      &kContactPoint, &kHandCouples, &kPalmFrames,  &kTrueHandForces, &kControllerOutputs, &kJointAngles,
      &kTorqueEffort};
  return all;
}

ColumnGroup with_columns(const ColumnGroup& group, std::vector<std::string> columns) {
  ColumnGroup g = group;
  g.columns = std::move(columns);
  return g;
}

const std::string& column(std::string_view name) {
  for (const ColumnGroup* g : groups())
    for (const std::string& c : g->columns)
      if (c == name) return c;
  static const std::string none;
  PIVOTAL_DEMAND_MSG(false, "trace_schema::column: a column the trace schema does not declare");
  return none;
}

ColumnGroup joint_angles(const std::vector<std::string>& joints) {
  std::vector<std::string> c;
  c.reserve(joints.size());
  for (const std::string& j : joints) c.push_back(kJointColumnPrefix + j);
  return with_columns(kJointAngles, std::move(c));
}

}  // namespace trace_schema

std::string_view to_string(ColumnSource source) {
  switch (source) {
    case ColumnSource::Log: return "robot log or simulator";
    case ColumnSource::Simulator: return "simulator only";
    case ColumnSource::Controller: return "controller";
  }
  return "?";
}

std::string trace_schema_markdown(const std::vector<ColumnDoc>& controller, const std::vector<std::string>& joints) {
  std::ostringstream s;
  s << "# Trace and log columns\n\n"
       "Generated from the trace schema (`models/include/pivotal/models/trace_schema.h`) and the pivot\n"
       "task's declared outputs (`control/src/pivot_task.cpp`); `ctest -R TraceSchema.TheDocsTable`\n"
       "fails when this file is out of step, and `PIVOTAL_WRITE_DOCS=1` on that test rewrites it.\n\n"
       "One CSV format for simulated traces and for logs from a real robot: one header row, comma-separated,\n"
       "`.` decimal; column names fixed, order free, extra columns kept and ignored. Units are SI; frames\n"
       "follow REP 103 (world x forward, y left, z up, floor at z = 0). A log needs the required groups;\n"
       "an optional group is used when all its columns are present (some but not all of them is an\n"
       "error naming the first missing one). A robot cannot log the groups marked \"simulator only\".\n\n"
       "| group | columns | unit | frame | source | required | meaning |\n"
       "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ColumnGroup* g : trace_schema::groups()) {
    std::string cols;
    for (const std::string& c : g->columns) cols += (cols.empty() ? "`" : ", `") + c + "`";
    if (g == &trace_schema::kJointAngles) {
      cols = "`q_<joint>`: ";
      for (std::size_t k = 0; k < joints.size(); ++k) cols += (k ? ", `" : "`") + kJointColumnPrefix + joints[k] + "`";
    }
    if (g == &trace_schema::kControllerOutputs) {
      s << "| " << g->name << " | the rows below | | | " << to_string(g->source) << " | no | " << g->meaning << " |\n";
      for (const ColumnDoc& d : controller)
        s << "| | `" << d.name << "` | " << d.unit << " | " << d.frame << " | " << to_string(g->source) << " | no | "
          << d.meaning << " |\n";
      continue;
    }
    s << "| " << g->name << " | " << cols << " | " << g->unit << " | " << g->frame << " | " << to_string(g->source)
      << " | " << (g->required ? "yes" : "no") << " | " << g->meaning << " |\n";
  }
  return s.str();
}

TraceWriter::TraceWriter(std::vector<ColumnGroup> layout, std::string source) : layout_(std::move(layout)) {
  trace_.source = std::move(source);
  std::size_t n = 0;
  for (const ColumnGroup& g : layout_)
    for (const std::string& c : g.columns) trace_.add_column(c), ++n;
  row_.reserve(n);
}

const ColumnGroup& TraceWriter::expect(const ColumnGroup& group, std::size_t count) {
  if (next_ >= layout_.size() || layout_[next_].name != group.name) {
    const std::string why = "trace writer: group '" + group.name + "' put where " +
                            (next_ < layout_.size() ? "'" + layout_[next_].name + "' comes next" : std::string("the row is complete"));
    PIVOTAL_DEMAND_MSG(false, why.c_str());
  }
  const ColumnGroup& g = layout_[next_];
  if (count != g.columns.size()) {
    const std::string why = "trace writer: group '" + g.name + "' takes " + std::to_string(g.columns.size()) +
                            " values, given " + std::to_string(count);
    PIVOTAL_DEMAND_MSG(false, why.c_str());
  }
  ++next_;
  return g;
}

void TraceWriter::put(const ColumnGroup& group, const double* values, std::size_t count) {
  expect(group, count);
  row_.insert(row_.end(), values, values + count);
}

void TraceWriter::put_named(const ColumnGroup& group, const std::vector<Named>& values) {
  const ColumnGroup& g = expect(group, values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (values[k].name != g.columns[k]) {
      const std::string why = "trace writer: group '" + g.name + "' column " + std::to_string(k) + " is '" + g.columns[k] +
                              "', given '" + std::string(values[k].name) + "'";
      PIVOTAL_DEMAND_MSG(false, why.c_str());
    }
    row_.push_back(values[k].value);
  }
}

void TraceWriter::end_row() {
  if (next_ != layout_.size()) {
    const std::string why = "trace writer: row ended before group '" + layout_[next_].name + "'";
    PIVOTAL_DEMAND_MSG(false, why.c_str());
  }
  trace_.append_row(row_);
  row_.clear();
  next_ = 0;
}

Trace TraceWriter::take() {
  Trace t = std::move(trace_);
  trace_ = Trace{};
  row_.clear();
  next_ = 0;
  return t;
}

}  // namespace pivotal::models
