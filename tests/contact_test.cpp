// The object contact-mode classifier on poses from the planner (single vertex during
// every pivot step, face at the start and the end) and on hand-made poses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "pivotal/analysis/contact.h"
#include "pivotal/models/planner.h"

namespace pivotal::analysis {
namespace {

using models::Vertex;

TEST(Contact, PaperPlanIsFaceThenVertexThenFace) {
  // Planner poses are exact: classify them at the planner's own on-floor tolerance,
  // so that even the first sample of an incline (lift ~6 nm) counts as lifted.
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  const ContactOptions exact{models::kOnFloorTolerance_m};
  const auto mode_at = [&](std::size_t i) { return classify_contact(sc.object, plan.R_WO[i], plan.p_WO[i], exact); };
  EXPECT_EQ(mode_at(0).mode, ContactMode::Face);
  EXPECT_EQ(mode_at(plan.t_s.size() - 1).mode, ContactMode::Face);
  for (const auto& st : plan.steps) {
    for (std::size_t i = st.first_sample + 1; i < st.last_sample; ++i) {
      const ContactState s = mode_at(i);
      ASSERT_EQ(s.mode, ContactMode::Vertex) << st.label() << " sample " << i;
      ASSERT_EQ(s.vertex, static_cast<int>(st.step.vertex)) << st.label();
    }
    // An incline ends on its vertex alone; an incline back ends on the face.
    const ContactMode at_end = mode_at(st.last_sample).mode;
    EXPECT_EQ(at_end, st.step.type == models::StepType::InclineBack ? ContactMode::Face : ContactMode::Vertex)
        << st.label();
  }
}

TEST(Contact, EdgeWhenTippedAboutAnEdge) {
  models::BoxObject box = models::paper_scenario().object;
  // Tip 5 degrees about the near edge (the y axis through x = -d/2): lifts the far side.
  const Eigen::Vector3d p_WE(-box.size_m[0] / 2, 0, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-5 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d p = p_WE + R * (-p_WE);
  const ContactState s = classify_contact(box, R, p);
  ASSERT_EQ(s.mode, ContactMode::Edge);
  EXPECT_EQ(s.edge[0], static_cast<int>(Vertex::NearRight));
  EXPECT_EQ(s.edge[1], static_cast<int>(Vertex::NearLeft));
}

TEST(Contact, AirborneAndPenetrating) {
  const models::BoxObject box = models::paper_scenario().object;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const ContactOptions o;
  EXPECT_EQ(classify_contact(box, I, {0, 0, 1.5 * o.airborne_clearance_m}).mode, ContactMode::Airborne);
  EXPECT_EQ(classify_contact(box, I, {0, 0, -1.5 * o.penetration_limit_m}).mode, ContactMode::Penetrating);
  // A compliant floor's sink, or a floor plane a few mm off: still a face, since contact
  // is decided by the vertices' heights relative to the lowest.
  EXPECT_EQ(classify_contact(box, I, {0, 0, -0.005}).mode, ContactMode::Face);
  EXPECT_EQ(classify_contact(box, I, {0, 0, 0.005}).mode, ContactMode::Face);
}

TEST(Contact, SunkIntoACompliantFloorTheLowestVertexStillCounts) {
  // The paper box tipped 5 deg about its near edge's right vertex direction and sunk 3 mm
  // (a heavy box on the default floor): one vertex within tolerance, the others lifted.
  const models::BoxObject box = models::paper_scenario().object;
  const Eigen::Vector3d v_O = models::vertex_position_O(box, models::Vertex::NearRight);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(3, -1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d p = Eigen::Vector3d(0, 0, -0.003) + v_O - R * v_O;  // the vertex 3 mm below z = 0
  const ContactState s = classify_contact(box, R, p);
  EXPECT_EQ(s.mode, ContactMode::Vertex);
  EXPECT_EQ(s.vertex, static_cast<int>(models::Vertex::NearRight));
  EXPECT_GT(s.lift_m, ContactOptions{}.touch_tolerance_m);
}

TEST(Contact, MinimumDwellMarksFlickerAsTransition) {
  // A face contact with a 2-sample vertex blip (noise) in the middle: the blip and the
  // half dwell around it are not stable; the runs away from it are.
  const models::BoxObject box = models::paper_scenario().object;
  const Eigen::Vector3d v_O = models::vertex_position_O(box, models::Vertex::NearRight);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(3, -1, 0).normalized()).toRotationMatrix();
  std::vector<double> t;
  std::vector<Eigen::Matrix3d> Rs;
  std::vector<Eigen::Vector3d> ps;
  for (int i = 0; i < 100; ++i) {
    t.push_back(0.005 * i);
    const bool blip = i == 50 || i == 51;
    Rs.push_back(blip ? R : Eigen::Matrix3d::Identity());
    ps.push_back(blip ? Eigen::Vector3d(v_O - R * v_O) : Eigen::Vector3d::Zero());
  }
  const ContactSeries s = classify_contact_series(box, t, Rs, ps);
  EXPECT_EQ(s.state[50].mode, ContactMode::Vertex);
  EXPECT_FALSE(s.stable[50]);
  EXPECT_FALSE(s.stable[51]);
  EXPECT_FALSE(s.stable[47]);  // within 25 ms (half the 50 ms dwell) of the change
  EXPECT_TRUE(s.stable[40]);
  EXPECT_TRUE(s.stable[60]);
}

}  // namespace
}  // namespace pivotal::analysis
