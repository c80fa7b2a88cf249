// The simulated trace: each sample's ground truth (observation.h), the wrist sensors'
// readings (the logged hand forces are what a robot would log: the readings, noise
// included; the truth beside them when there is noise) and the controller's outputs,
// written through the trace schema's writer (models/trace_schema.h) group by group.
#pragma once

#include <string>
#include <vector>

#include "observation.h"
#include "pivotal/control/controller.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::sim {

struct TraceLayout {
  bool with_box = false;
  bool true_hand_forces = false;         // the wrist sensors are noisy: log the truth too
  std::vector<control::Signal> outputs;  // the controller's (their names; values ignored)
  std::vector<std::string> joints;       // the robot's joints, servo order
  bool torque_effort = false;            // the high-gain plant's implied torques
};

class TraceRecorder {
 public:
  explicit TraceRecorder(const TraceLayout& layout);
  void record(const Observation& truth, const control::Sensors& sensed, const std::vector<control::Signal>& outputs);
  const models::Trace& trace() const { return writer_.trace(); }
  models::Trace take() { return writer_.take(); }

 private:
  TraceLayout layout_;
  models::ColumnGroup outputs_group_, joints_group_;
  models::TraceWriter writer_;
  std::vector<models::TraceWriter::Named> named_;
};

}  // namespace pivotal::sim
