// The trace/log CSV: exact round trip, free column order, extra columns kept, and every
// bad-input case of SPEC.md reported with its line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pivotal/models/error.h"
#include "pivotal/models/trace.h"
#include "support.h"

namespace pivotal::models {
namespace {

const std::string kPoseHeader = "t,obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy,obj_qz\n";

TEST(Trace, RoundTripIsExact) {
  // Shortest round-trip formatting must give back every bit, including awkward values.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  Trace tr;
  tr.add_column("t");
  tr.add_column("x");
  tr.add_column("tiny");
  for (int i = 0; i < 1000; ++i) {
    const double row[3] = {i * 0.005 + 1e-9 * i, u(rng), u(rng) * 1e-300};
    tr.append_row(row);
  }
  testing::ScratchDir dir;
  write_trace_file(dir.path() / "t.csv", tr);
  const Trace back = read_trace_file(dir.path() / "t.csv");
  ASSERT_EQ(back.names, tr.names);
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t r = 0; r < tr.rows(); ++r) ASSERT_EQ(back.columns[c][r], tr.columns[c][r]) << c << "," << r;
}

TEST(Trace, OrderIsFreeExtraColumnsKeptSpacesAndCrlfAccepted) {
  const Trace tr = parse_trace("obj_qw, my_extra ,t,obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz\r\n"
                               "1, 42, 0.0, 1,2,3, 0,0,0\r\n"
                               "1, 43, 0.1, +1,2,3, 0,0,0\r\n",
                               "x.csv", {kObjectPoseColumns});
  ASSERT_EQ(tr.rows(), 2u);
  EXPECT_EQ(tr.column("my_extra")[1], 43.0);
  EXPECT_EQ(tr.column("t")[1], 0.1);
  EXPECT_EQ(tr.column("obj_x")[1], 1.0);
}

// A header of 100,000 columns is read (its duplicate check was quadratic: 10 s), and a
// duplicate at its very end is still named with its column.
TEST(Trace, AWideHeaderIsReadAndItsLastDuplicateNamed) {
  constexpr int kColumns = 100000;
  std::string header = "t";
  for (int c = 1; c < kColumns; ++c) header += ",c" + std::to_string(c);
  std::string row = "0";
  for (int c = 1; c < kColumns; ++c) row += ",1";
  const Trace tr = parse_trace(header + "\n" + row + "\n", "wide.csv");
  EXPECT_EQ(tr.names.size(), static_cast<std::size_t>(kColumns));
  EXPECT_EQ(tr.names.back(), "c99999");
  try {
    parse_trace(header + ",c5\n" + row + ",1\n", "wide.csv");
    FAIL() << "a duplicate accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), static_cast<int>(header.size()) + 2);
    EXPECT_NE(std::string(e.what()).find("column 'c5' appears twice in the header"), std::string::npos) << e.what();
  }
}

TEST(Trace, TrailingBlankLinesAreFine) {
  const Trace tr = parse_trace("t,a\n0,1\n1,2\n\n\n", "x.csv");
  EXPECT_EQ(tr.rows(), 2u);
}

TEST(Trace, LongFileIsStreamedAcrossBlocks) {
  // Larger than the reader's 4 MiB block, so lines straddle block boundaries.
  std::string text = "t,v\n";
  for (int i = 0; i < 400000; ++i) text += std::to_string(i) + ",0.123456789012\n";
  testing::ScratchDir dir;
  const auto p = dir.write("long.csv", text);
  const Trace tr = read_trace_file(p);
  ASSERT_EQ(tr.rows(), 400000u);
  EXPECT_EQ(tr.column("t").back(), 399999.0);
  EXPECT_EQ(tr.column("v")[123456], 0.123456789012);
}

struct BadCase {
  const char* label;
  std::string text;
  int line;
  int column;  // 0: not checked
  const char* says;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class BadTrace : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadTrace, NamesLineAndColumn) {
  const BadCase& c = GetParam();
  testing::ScratchDir dir;
  const auto path = dir.write("bad.csv", c.text);
  try {
    read_trace_file(path, {kObjectPoseColumns});
    FAIL() << "accepted: " << c.label;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), c.line) << e.what();
    if (c.column) {
      EXPECT_EQ(e.column(), c.column) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    SpecCases, BadTrace,
    ::testing::Values(
        BadCase{"missing required column", "t,obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy\n0,0,0,0,1,0,0\n", 1, 0,
                "missing required column 'obj_qz'"},
        BadCase{"missing time column", "obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy,obj_qz\n0,0,0,1,0,0,0\n", 1, 0,
                "missing required column 't'"},
        BadCase{"not a number", kPoseHeader + "0,0,0,0,1,0,0,0\n0.1,0,abc,0,1,0,0,0\n", 3, 7,
                "column 'obj_y': expected a number, found 'abc'"},
        BadCase{"empty field", kPoseHeader + "0,0,,0,1,0,0,0\n", 2, 5, "column 'obj_y': expected a number"},
        BadCase{"NaN", kPoseHeader + "0,0,0,nan,1,0,0,0\n", 2, 7, "column 'obj_z': expected a finite number"},
        BadCase{"Inf", kPoseHeader + "0,inf,0,0,1,0,0,0\n", 2, 3, "column 'obj_x': expected a finite number"},
        BadCase{"overflow", kPoseHeader + "0,1e999,0,0,1,0,0,0\n", 2, 3, "out of range"},
        BadCase{"time going backwards", kPoseHeader + "0,0,0,0,1,0,0,0\n0.2,0,0,0,1,0,0,0\n0.1,0,0,0,1,0,0,0\n", 4,
                1, "does not increase"},
        BadCase{"time standing still", kPoseHeader + "0,0,0,0,1,0,0,0\n0,0,0,0,1,0,0,0\n", 3, 1, "strictly increasing"},
        BadCase{"non-unit quaternion", kPoseHeader + "0,0,0,0,1,0,0,0\n0.1,0,0,0,0.9,0,0,0\n", 3, 0,
                "expected a unit quaternion"},
        BadCase{"too few fields", kPoseHeader + "0,0,0,0,1,0,0\n", 2, 0, "has 7 fields (expected 8"},
        BadCase{"too many fields", kPoseHeader + "0,0,0,0,1,0,0,0,9\n", 2, 16, "more fields than the header's 8"},
        BadCase{"empty line inside", kPoseHeader + "0,0,0,0,1,0,0,0\n\n0.1,0,0,0,1,0,0,0\n", 3, 0, "empty line"},
        BadCase{"duplicate column", "t,obj_x,obj_x\n", 1, 9, "appears twice"},
        BadCase{"empty file", "", 0, 0, "is empty"},
        BadCase{"header only", kPoseHeader, 1, 0, "no data rows"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return testing::test_name(i.param.label); });

TEST(Trace, QuaternionToleranceIsTheStatedOne) {
  // Just inside and just outside kQuaternionNormTolerance.
  const double inside = 1.0 + 0.9 * kQuaternionNormTolerance, outside = 1.0 + 1.1 * kQuaternionNormTolerance;
  EXPECT_NO_THROW(parse_trace(kPoseHeader + "0,0,0,0," + std::to_string(inside) + ",0,0,0\n", "q.csv"));
  EXPECT_THROW(parse_trace(kPoseHeader + "0,0,0,0," + std::to_string(outside) + ",0,0,0\n", "q.csv"), InputError);
}

TEST(Trace, MissingFile) {
  try {
    read_trace_file("/nonexistent/log.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

}  // namespace
}  // namespace pivotal::models
