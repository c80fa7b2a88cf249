#include "trace_recorder.h"

namespace pivotal::sim {

namespace ts = models::trace_schema;

namespace {

std::vector<std::string> names_of(const std::vector<control::Signal>& outputs) {
  std::vector<std::string> n;
  for (const control::Signal& s : outputs) n.emplace_back(s.name);
  return n;
}

std::vector<models::ColumnGroup> groups_of(const TraceLayout& l, const models::ColumnGroup& outputs,
                                           const models::ColumnGroup& joints) {
  std::vector<models::ColumnGroup> g = {ts::kTime,  ts::kRobotCom,        ts::kFeet,           ts::kCop,
                                        ts::kSoleForces, ts::kWaist, ts::kBaseOrientation, ts::kAngularMomentum};
  if (l.with_box)
    for (const auto* b : {&ts::kObjectPose, &ts::kHandPoints, &ts::kHandForces, &ts::kFloorForce, &ts::kContactPoint,
                          &ts::kHandCouples, &ts::kPalmFrames})
      g.push_back(*b);
  if (l.with_box && l.true_hand_forces) g.push_back(ts::kTrueHandForces);
  g.push_back(outputs);
  g.push_back(joints);
  if (l.torque_effort) g.push_back(ts::kTorqueEffort);
  return g;
}

}  // namespace

TraceRecorder::TraceRecorder(const TraceLayout& layout)
    : layout_(layout),
      outputs_group_(ts::with_columns(ts::kControllerOutputs, names_of(layout.outputs))),
      joints_group_(ts::joint_angles(layout.joints)),
      writer_(groups_of(layout, outputs_group_, joints_group_)) {}

void TraceRecorder::record(const Observation& o, const control::Sensors& sensed, const std::vector<control::Signal>& outputs) {
  models::TraceWriter& w = writer_;
  w.put(ts::kTime, {o.t_s});
  w.put(ts::kRobotCom, {o.p_WCom.x(), o.p_WCom.y(), o.p_WCom.z()});
  const SoleTruth &l = o.soles[0], &r = o.soles[1];
  w.put(ts::kFeet, {l.p_W.x(), l.p_W.y(), l.yaw_rad, l.in_contact ? 1.0 : 0.0, r.p_W.x(), r.p_W.y(), r.yaw_rad,
                    r.in_contact ? 1.0 : 0.0});
  w.put(ts::kCop, {o.p_WCop.x(), o.p_WCop.y()});
  w.put(ts::kSoleForces, {l.f_W_N.z(), r.f_W_N.z()});
  const Eigen::Vector3d& b = o.X_WB.translation();
  w.put(ts::kWaist, {b.x(), b.y(), b.z(), o.base_tilt_deg});
  w.put(ts::kBaseOrientation, {o.q_WB.w(), o.q_WB.x(), o.q_WB.y(), o.q_WB.z()});
  w.put(ts::kAngularMomentum, {o.L_WCom.x(), o.L_WCom.y(), o.L_WCom.z()});
  if (layout_.with_box) {
    w.put(ts::kObjectPose, {o.p_WO.x(), o.p_WO.y(), o.p_WO.z(), o.q_WO.w(), o.q_WO.x(), o.q_WO.y(), o.q_WO.z()});
    const auto &ph = o.p_WH, &tau = o.tau_H_W_Nm, &palm = o.p_WPalm;
    w.put(ts::kHandPoints, {ph[0].x(), ph[0].y(), ph[0].z(), ph[1].x(), ph[1].y(), ph[1].z()});
    // What the wrist sensors read (a robot's log holds its readings).
    const auto& f = sensed.f_H_W_N;
    w.put(ts::kHandForces, {f[0].x(), f[0].y(), f[0].z(), f[1].x(), f[1].y(), f[1].z()});
    w.put(ts::kFloorForce, {o.f_floor_W_N.x(), o.f_floor_W_N.y(), o.f_floor_W_N.z()});
    w.put(ts::kContactPoint, {o.p_WContact.x(), o.p_WContact.y(), o.p_WContact.z()});
    w.put(ts::kHandCouples, {tau[0].x(), tau[0].y(), tau[0].z(), tau[1].x(), tau[1].y(), tau[1].z()});
    w.put(ts::kPalmFrames, {palm[0].x(), palm[0].y(), palm[0].z(), palm[1].x(), palm[1].y(), palm[1].z()});
    if (layout_.true_hand_forces) {
      const auto& t = o.f_H_W_N;
      w.put(ts::kTrueHandForces, {t[0].x(), t[0].y(), t[0].z(), t[1].x(), t[1].y(), t[1].z()});
    }
  }
  named_.clear();
  for (const control::Signal& s : outputs) named_.push_back({s.name, s.value});
  w.put_named(outputs_group_, named_);
  w.put(joints_group_, o.q_rad);
  if (layout_.torque_effort) w.put(ts::kTorqueEffort, {o.torque_effort_ratio});
  w.end_row();
}

}  // namespace pivotal::sim
