// The trace schema: every column a trace may carry, declared once, by group — its columns,
// unit, frame, who produces it (a robot's log or a simulator; only a simulator; the
// controller) and whether SPEC's format requires it. The simulator writes its trace
// through a TraceWriter over these groups; the analyses, the estimation and the reports
// read the columns by these names; docs/trace-columns.md is generated from them
// (trace_schema_markdown; a test keeps the file in step).
//
// Two groups are completed at run time: the controller's declared outputs (names, units
// and meanings from the controller, control::Signal) and the joint angles (one column per
// joint of the robot model, q_<joint>).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pivotal/models/trace.h"

namespace pivotal::models {

enum class ColumnSource {
  Log,         // a robot's log or a simulator: what a real robot can measure
  Simulator,   // only a simulator knows it (the true contact point, the true force)
  Controller,  // the controller's declared outputs (its references, its phase)
};

struct ColumnGroup {
  std::string name;                  // "object pose"
  std::vector<std::string> columns;  // in the order the writer takes them
  std::string unit;
  std::string frame;
  ColumnSource source = ColumnSource::Log;
  bool required = false;             // SPEC's format: every trace and log has it
  std::string meaning;
};

// Single columns read by name (their groups below list them too).
inline const std::string kTimeColumn = "t";
inline const std::string kPhaseColumn = "phase";  // the pivot task's phase code (models/phase.h)
inline const std::string kJointColumnPrefix = "q_";
inline const std::string kTorqueEffortColumn = "torque_effort_ratio";

namespace trace_schema {

inline const ColumnGroup kTime{"time", {kTimeColumn}, "s", "-", ColumnSource::Log, true, "strictly increasing"};
inline const ColumnGroup kRobotCom{"robot CoM", kRobotComColumns, "m", "world", ColumnSource::Log, true,
                                   "the robot's centre of mass (its state estimate on a robot)"};
inline const ColumnGroup kFeet{"feet", kFootColumns, "m, rad, 1/0", "world", ColumnSource::Log, true,
                               "each sole's centre and yaw, and whether it touches the floor"};
inline const ColumnGroup kCop{"centre of pressure", kZmpColumns, "m", "world", ColumnSource::Log, false,
                              "the measured centre of pressure of the foot forces (the ZMP)"};
inline const ColumnGroup kSoleForces{"sole normal forces", {"lf_fz", "rf_fz"}, "N", "world", ColumnSource::Log, false,
                                     "the floor's vertical force on each sole"};
inline const ColumnGroup kWaist{"waist", {"waist_x", "waist_y", "waist_z", "waist_tilt_deg"}, "m, deg", "world",
                                ColumnSource::Log, false, "the base (waist) link's origin and its tilt from vertical"};
inline const ColumnGroup kBaseOrientation{"base orientation", {"waist_qw", "waist_qx", "waist_qy", "waist_qz"},
                                          "unit quaternion", "world", ColumnSource::Log, false,
                                          "the base link's orientation (the report's replay poses the robot by it)"};
inline const ColumnGroup kAngularMomentum{"angular momentum", kAngularMomentumColumns, "kg m^2/s", "world, about the CoM",
                                          ColumnSource::Simulator, false,
                                          "the robot's angular momentum (the dynamic balancing point's last term)"};
inline const ColumnGroup kObjectPose{"object pose", kObjectPoseColumns, "m, unit quaternion", "world", ColumnSource::Log,
                                     true, "the object frame (origin at the bottom face's centre) in the world"};
inline const ColumnGroup kHandPoints{"hand points", kHandPointColumns, "m", "world", ColumnSource::Log, true,
                                     "each hand's contact point on the object"};
inline const ColumnGroup kHandForces{"hand forces", kHandForceColumns, "N", "world", ColumnSource::Log, true,
                                     "the force each hand exerts ON the object, as its wrist sensor reads it"};
inline const ColumnGroup kFloorForce{"floor force", kFloorForceColumns, "N", "world", ColumnSource::Log, false,
                                     "the floor's force on the object (a force plate)"};
inline const ColumnGroup kContactPoint{"object contact point", {"vtx_x", "vtx_y", "vtx_z"}, "m", "world",
                                       ColumnSource::Simulator, false,
                                       "the object's point of contact with the floor (force-weighted; airborne, its lowest corner)"};
inline const ColumnGroup kHandCouples{"hand couples", {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"}, "N m", "world",
                                      ColumnSource::Log, false,
                                      "the couple each palm exerts besides its force, about its contact point"};
inline const ColumnGroup kPalmFrames{"palm frames", {"rh_palm_x", "rh_palm_y", "rh_palm_z", "lh_palm_x", "lh_palm_y", "lh_palm_z"},
                                     "m", "world", ColumnSource::Log, false,
                                     "the hand links' origins: where a hand is, whatever its pads press"};
inline const ColumnGroup kTrueHandForces{"true hand forces",
                                         {"rh_true_fx", "rh_true_fy", "rh_true_fz", "lh_true_fx", "lh_true_fy", "lh_true_fz"},
                                         "N", "world", ColumnSource::Simulator, false,
                                         "the hands' forces without the wrist sensors' noise (written when the scenario adds noise)"};
inline const ColumnGroup kControllerOutputs{"controller outputs", {}, "per column", "per column", ColumnSource::Controller,
                                            false, "what the controller declares it publishes (control::Signal)"};
inline const ColumnGroup kJointAngles{"joint angles", {}, "rad", "joint", ColumnSource::Simulator, false,
                                      "one column q_<joint> per joint of the robot model, servo order"};
inline const ColumnGroup kTorqueEffort{"torque effort ratio", {kTorqueEffortColumn}, "1", "-", ColumnSource::Simulator,
                                       false,
                                       "the high-gain plant's largest |tau| / effort limit over the joints"};

/// Every group, in the order a simulated trace writes them.
const std::vector<const ColumnGroup*>& groups();

/// A run-time group (kControllerOutputs, kJointAngles) with its columns.
ColumnGroup with_columns(const ColumnGroup& group, std::vector<std::string> columns);

/// The joint-angle group of these joints (q_<joint>, in this order).
ColumnGroup joint_angles(const std::vector<std::string>& joints);

/// A column read by name, looked up in the schema: the schema's own name, asserting that it
/// declares it (joint angles go by kJointColumnPrefix): a reader cannot ask for a column
/// the schema does not have.
const std::string& column(std::string_view name);

}  // namespace trace_schema

std::string_view to_string(ColumnSource source);

/// One column's description for the generated table (a controller's output).
struct ColumnDoc {
  std::string name, unit, frame, meaning;
};

/// The schema as a Markdown table (docs/trace-columns.md): every group with its columns,
/// unit, frame, source and whether required; `controller` lists the controller outputs'
/// columns (the pivot task's), `joints` the joint angles' (the built-in robot's).
std::string trace_schema_markdown(const std::vector<ColumnDoc>& controller, const std::vector<std::string>& joints);

/// Writes a trace group by group, in a fixed layout: a row is the layout's groups put in
/// order, each with exactly its columns' values. A group out of order, a wrong count, a
/// name that is not the layout's (named values) or a row ended before its last group is a
/// programmer error (PIVOTAL_DEMAND names the group expected and the one given): one
/// reordered put cannot swap two columns silently.
class TraceWriter {
 public:
  explicit TraceWriter(std::vector<ColumnGroup> layout, std::string source = {});
  /// The next group of the row: `count` values in its columns' order.
  void put(const ColumnGroup& group, const double* values, std::size_t count);
  void put(const ColumnGroup& group, std::initializer_list<double> values) { put(group, values.begin(), values.size()); }
  void put(const ColumnGroup& group, const std::vector<double>& values) { put(group, values.data(), values.size()); }
  /// The next group of the row from named values: each name must be its column's.
  struct Named {
    std::string_view name;
    double value;
  };
  void put_named(const ColumnGroup& group, const std::vector<Named>& values);
  /// Ends the row (every group put) and appends it to the trace.
  void end_row();
  const std::vector<ColumnGroup>& layout() const { return layout_; }
  const Trace& trace() const { return trace_; }
  /// The trace written so far (the writer is left empty).
  Trace take();

 private:
  const ColumnGroup& expect(const ColumnGroup& group, std::size_t count);
  std::vector<ColumnGroup> layout_;
  Trace trace_;
  std::vector<double> row_;
  std::size_t next_ = 0;  // the layout's next group in this row
};

}  // namespace pivotal::models
