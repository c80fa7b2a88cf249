// analysis::paper_figures against traces with known truth: the plan itself made a trace
// (the simulation doing exactly what was planned), then the same with the box sliding on
// the floor during one step and a hand drifting on its face.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "pivotal/analysis/paper_figures.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"

namespace pivotal::analysis {
namespace {

// Poses and points copied through a quaternion: rounding only.
constexpr double kExact_m = 1e-9;
constexpr double kSequenceStart_s = 1.0;

struct Perturbation {
  int sliding_step = 0;                                // the step during which the box slides
  Eigen::Vector3d slide_W = Eigen::Vector3d::Zero();   // by this much over the step (then held)
  Eigen::Vector3d right_hand_drift_O = Eigen::Vector3d::Zero();  // on its face, over the sequence
};

models::Trace trace_of(const models::Plan& plan, const Perturbation& p) {
  models::Trace t;
  for (const char* c : {"t", "obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz", "rh_x", "rh_y", "rh_z",
                        "lh_x", "lh_y", "lh_z", "lf_x", "lf_y", "rf_x", "rf_y", "waist_x"})
    t.add_column(c);
  const auto row = [&](double t_s, std::size_t k) {
    const double tau = t_s - kSequenceStart_s;
    Eigen::Vector3d slide = Eigen::Vector3d::Zero();
    for (const auto& st : plan.steps)
      if (st.index == p.sliding_step)
        slide = p.slide_W * std::clamp((tau - st.t_start_s) / (st.t_end_s - st.t_start_s), 0.0, 1.0);
    const double drift = std::clamp(tau / plan.duration_s, 0.0, 1.0);
    const Eigen::Matrix3d& R = plan.R_WO[k];
    const Eigen::Quaterniond q(R);
    const Eigen::Vector3d o = plan.p_WO[k] + slide;
    const Eigen::Vector3d rh = plan.p_WRH[k] + slide + R * (drift * p.right_hand_drift_O), lh = plan.p_WLH[k] + slide;
    t.append_row(std::vector<double>{t_s, o.x(), o.y(), o.z(), q.w(), q.x(), q.y(), q.z(), rh.x(), rh.y(), rh.z(), lh.x(), lh.y(),
                                     lh.z(), 0.0, 0.1, 0.0, -0.1, -0.09});
  };
  row(0.0, 0);
  for (std::size_t k = 0; k < plan.t_s.size(); ++k) row(kSequenceStart_s + plan.t_s[k], k);
  row(kSequenceStart_s + plan.duration_s + 1.0, plan.t_s.size() - 1);
  return t;
}

TEST(PaperFigures, ThePlanAsATraceHasNothingToAttribute) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  const PaperFigures f = paper_figures(sc, plan, trace_of(plan, {}), MarginsSummary{}, models::PlanTimeline{kSequenceStart_s, {}});
  ASSERT_TRUE(f.valid) << f.why_not;
  const auto& d = f.displacement;
  EXPECT_NEAR((d.simulated_m - plan.displacement_m).norm(), 0.0, kExact_m);
  for (const Eigen::Vector2d& v : {d.rotation_m, d.start_pose_m, d.vertex_m, d.outside_steps_m, d.unexplained_m})
    EXPECT_NEAR(v.norm(), 0.0, kExact_m);
  ASSERT_EQ(d.steps.size(), plan.steps.size());
  for (const auto& s : d.steps) EXPECT_NEAR(s.rotation_deg, s.planned_rotation_deg, 1e-7) << s.step;
  EXPECT_NEAR(d.hand_slip_on_face_m[0], 0.0, kExact_m);
  EXPECT_FALSE(d.hand_slip_from_palm_frames);
  // Fig. 8's series end where the displacement does.
  EXPECT_NEAR((f.simulated_com_m.back() - f.planned_com_m.back()).norm(), 0.0, kExact_m);
}

TEST(PaperFigures, ABoxSlidingDuringAStepIsAttributedToTheVertexAndAHandsDriftIsMeasured) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  Perturbation p;
  p.sliding_step = 2;                                   // the rotation about near-right
  p.slide_W = Eigen::Vector3d(0.004, -0.003, 0.0);      // 5 mm on the floor
  p.right_hand_drift_O = Eigen::Vector3d(0.002, 0.0, -0.0015);  // 2.5 mm in the face's plane
  const PaperFigures f = paper_figures(sc, plan, trace_of(plan, p), MarginsSummary{}, models::PlanTimeline{kSequenceStart_s, {}});
  ASSERT_TRUE(f.valid) << f.why_not;
  const auto& d = f.displacement;
  const Eigen::Vector2d slide = p.slide_W.head<2>();
  EXPECT_NEAR((d.simulated_m - d.planned_m - slide).norm(), 0.0, kExact_m);
  EXPECT_NEAR((d.vertex_m - slide).norm(), 0.0, kExact_m);
  EXPECT_NEAR((d.steps[1].vertex_m - slide).norm(), 0.0, kExact_m);
  // A translation changes neither the rotations nor c - v: nothing else to attribute.
  for (const Eigen::Vector2d& v : {d.rotation_m, d.start_pose_m, d.outside_steps_m, d.unexplained_m})
    EXPECT_NEAR(v.norm(), 0.0, kExact_m);
  EXPECT_NEAR(d.hand_slip_on_face_m[0], 0.0025, kExact_m);
  EXPECT_NEAR(d.hand_slip_on_face_m[1], 0.0, kExact_m);
}

TEST(PaperFigures, ATraceWithoutAPoseIsNotJudged) {
  models::Trace t;
  t.add_column("t");
  t.append_row(std::vector<double>{0.0});
  const models::Scenario& sc = models::paper_scenario();
  const PaperFigures f = paper_figures(sc, models::plan_pivot(sc), t, MarginsSummary{}, models::PlanTimeline{kSequenceStart_s, {}});
  EXPECT_FALSE(f.valid);
  EXPECT_FALSE(f.why_not.empty());
}

}  // namespace
}  // namespace pivotal::analysis
