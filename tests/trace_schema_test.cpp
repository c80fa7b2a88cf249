// The trace schema and its writer: every column declared once, SPEC's required groups the
// readers' own, and a writer that refuses a row put together in another order than its
// layout (a swapped pair of groups or of named columns, a wrong count, a short row): the
// recorder can no longer swap two columns silently.
#include <gtest/gtest.h>

#include <set>

#include "pivotal/models/trace_schema.h"

namespace pivotal::models {
namespace {

namespace ts = trace_schema;

TEST(TraceSchema, EveryColumnIsDeclaredOnceAndTheRequiredGroupsAreSpecs) {
  std::set<std::string> seen;
  std::vector<std::string> required;
  for (const ColumnGroup* g : ts::groups()) {
    for (const std::string& c : g->columns) EXPECT_TRUE(seen.insert(c).second) << c << " in two groups";
    if (g->required) required.push_back(g->name);
    EXPECT_FALSE(g->unit.empty()) << g->name;
    EXPECT_FALSE(g->meaning.empty()) << g->name;
  }
  // SPEC.md's required columns: t, the object pose, the hands' points and forces, the
  // robot's CoM, the feet.
  EXPECT_EQ(required, (std::vector<std::string>{"time", "robot CoM", "feet", "object pose", "hand points", "hand forces"}));
  EXPECT_EQ(ts::kObjectPose.columns, kObjectPoseColumns);
  EXPECT_EQ(ts::joint_angles({"RLEG_JOINT0", "HEAD_JOINT1"}).columns,
            (std::vector<std::string>{"q_RLEG_JOINT0", "q_HEAD_JOINT1"}));
}

TraceWriter com_then_feet() { return TraceWriter({ts::kTime, ts::kRobotCom, ts::kFeet}); }

TEST(TraceWriter, WritesItsLayoutsColumnsInOrder) {
  TraceWriter w = com_then_feet();
  w.put(ts::kTime, {0.5});
  w.put(ts::kRobotCom, {1, 2, 3});
  w.put(ts::kFeet, {4, 5, 6, 1, 7, 8, 9, 0});
  w.end_row();
  const Trace& t = w.trace();
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "com_x", "com_y", "com_z", "lf_x", "lf_y", "lf_yaw", "lf_contact", "rf_x",
                                               "rf_y", "rf_yaw", "rf_contact"}));
  ASSERT_EQ(t.rows(), 1u);
  EXPECT_EQ(t.column("com_y")[0], 2.0);
  EXPECT_EQ(t.column("rf_x")[0], 7.0);
}

using TraceWriterDeathTest = ::testing::Test;

TEST_F(TraceWriterDeathTest, ASwappedPairOfGroupsIsRefused) {
  TraceWriter w = com_then_feet();
  w.put(ts::kTime, {0.5});
  EXPECT_DEATH(w.put(ts::kFeet, {4, 5, 6, 1, 7, 8, 9, 0}), "group 'feet' put where 'robot CoM' comes next");
}

TEST_F(TraceWriterDeathTest, ASwappedPairOfNamedColumnsIsRefused) {
  const ColumnGroup outputs = ts::with_columns(ts::kControllerOutputs, {"rh_ref_x", "rh_ref_y"});
  TraceWriter w({ts::kTime, outputs});
  w.put(ts::kTime, {0.0});
  EXPECT_DEATH(w.put_named(outputs, {{"rh_ref_y", 1.0}, {"rh_ref_x", 2.0}}),
               "group 'controller outputs' column 0 is 'rh_ref_x', given 'rh_ref_y'");
}

TEST_F(TraceWriterDeathTest, AWrongCountOrAShortRowIsRefused) {
  TraceWriter w = com_then_feet();
  w.put(ts::kTime, {0.5});
  EXPECT_DEATH(w.put(ts::kRobotCom, {1, 2}), "group 'robot CoM' takes 3 values, given 2");
  w.put(ts::kRobotCom, {1, 2, 3});
  EXPECT_DEATH(w.end_row(), "row ended before group 'feet'");
}

}  // namespace
}  // namespace pivotal::models
