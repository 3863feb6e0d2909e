// Reference matrix reader (orbitctl calibrate --reference): the documented layout, and every
// malformed input with its file:line:column.

#include "reference_matrix.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "input_error.hpp"
#include "input_error_of.hpp"
#include "temp_dir.hpp"

namespace orbitctl {
namespace {

ReferenceMatrix parse(const std::string& text) {
  std::istringstream in(text);
  return parse_reference_matrix(in, "M_r.csv");
}

std::string error_of(const std::string& text) {
  return testing::input_error_of([&] { (void)parse(text); }, text);
}

const std::string kPaper =
    "0, -9.81, 0, 0, 9.81, 0\n"
    "9.81, 0, 0, -9.81, 0, 0\n"
    "0, 0, 9.81, 0, 0, -9.81\n";

TEST(ReferenceMatrix, ReadsThePaperLayout) {
  const ReferenceMatrix r = parse(kPaper);
  EXPECT_EQ(r.source, "M_r.csv");
  ASSERT_EQ(r.positions(), 6u);
  EXPECT_DOUBLE_EQ(r.m_s2(0, 1), -9.81);
  EXPECT_DOUBLE_EQ(r.m_s2(1, 0), 9.81);
  EXPECT_DOUBLE_EQ(r.m_s2(1, 3), -9.81);
  EXPECT_DOUBLE_EQ(r.m_s2(2, 5), -9.81);
  EXPECT_DOUBLE_EQ(r.m_s2(2, 4), 0.0);
}

TEST(ReferenceMatrix, IgnoresCommentsBlankLinesCrlfAndABom) {
  const ReferenceMatrix r = parse(
      "\xEF\xBB\xBF# bench 7, g_L measured\r\n"
      "\r\n"
      "0,-9.8105,0,0,9.8105,0   # x\r\n"
      "  9.8105 ,0,0,-9.8105,0,0\r\n"
      "\t# z next\n"
      "0,0,9.8105,0,0,-9.8105");
  ASSERT_EQ(r.positions(), 6u);
  EXPECT_DOUBLE_EQ(r.m_s2(1, 0), 9.8105);
  EXPECT_DOUBLE_EQ(r.m_s2(2, 2), 9.8105);
}

TEST(ReferenceMatrix, ReadsMoreThanSixColumns) {
  const ReferenceMatrix r = parse(
      "0,-9.81,0,0,9.81,0,6.9367,6.9367\n"
      "9.81,0,0,-9.81,0,0,6.9367,-6.9367\n"
      "0,0,9.81,0,0,-9.81,0,0\n");
  EXPECT_EQ(r.positions(), 8u);
  EXPECT_DOUBLE_EQ(r.m_s2(1, 7), -6.9367);
}

TEST(ReferenceMatrix, NamesLineAndColumnOfABadCell) {
  EXPECT_EQ(error_of("0,-9.81,0,0,9.81,0\n9.81,0,abc,-9.81,0,0\n0,0,9.81,0,0,-9.81\n"),
            "M_r.csv:2:3: expected a number (m/s²) in row 'y', position 3, got 'abc'");
  EXPECT_EQ(error_of("0,-9.81,0,0,9.81,0\n9.81,0,0,-9.81,0,0\n0,0,9.81,,0,-9.81\n"),
            "M_r.csv:3:4: expected a number in row 'z', position 4, got an empty cell");
  EXPECT_EQ(error_of("# c\n0,-9.81,0,0,9.81,nan\n"),
            "M_r.csv:2:6: expected a finite number (m/s²) in row 'x', position 6, got 'nan'");
  EXPECT_EQ(error_of("0;-9.81;0;0;9.81;0\n"),
            "M_r.csv:1:1: expected a number (m/s²) in row 'x', position 1, got "
            "'0;-9.81;0;0;9.81;0'");
}

TEST(ReferenceMatrix, RefusesRowsOfDifferentLength) {
  EXPECT_EQ(error_of("0,-9.81,0,0,9.81,0\n9.81,0,0,-9.81,0\n0,0,9.81,0,0,-9.81\n"),
            "M_r.csv:2:6: row 'y' has 5 values but row 'x' (line 1) has 6; every row needs one "
            "value per position");
}

TEST(ReferenceMatrix, RefusesTheWrongNumberOfRows) {
  EXPECT_EQ(error_of(""),
            "M_r.csv: no data rows; a reference matrix has three rows (x, y, z) with one column "
            "per position");
  EXPECT_EQ(error_of("# only a comment\n0,-9.81,0,0,9.81,0\n9.81,0,0,-9.81,0,0\n"),
            "M_r.csv: only 2 data rows; a reference matrix has three rows (x, y, z) with one "
            "column per position");
  EXPECT_EQ(error_of(kPaper + "0,0,0,0,0,0\n"),
            "M_r.csv:4:1: a fourth data row; the reference has exactly three rows (x, y, z) with "
            "one column per position");
  // One line per position: the likely mistake gets a hint.
  EXPECT_EQ(error_of("0,9.81,0\n-9.81,0,0\n0,0,9.81\n0,-9.81,0\n"),
            "M_r.csv:4:1: a fourth data row; the reference has exactly three rows (x, y, z) with "
            "one column per position (this file looks transposed: one line per position)");
}

TEST(ReferenceMatrix, RefusesFewerThanSixPositions) {
  EXPECT_EQ(error_of("0,-9.81,0,0,9.81\n9.81,0,0,-9.81,0\n0,0,9.81,0,0\n"),
            "M_r.csv:1:1: the reference has 5 columns (positions); a calibration needs at least 6");
}

TEST(ReferenceMatrix, RefusesColumnsThatAreNotGravityInMetresPerSecondSquared) {
  // Written in g instead of m/s².
  EXPECT_EQ(error_of("0,-1,0,0,1,0\n1,0,0,-1,0,0\n0,0,1,0,0,-1\n"),
            "M_r.csv:1:1: the column of position 1 has magnitude 1 m/s², not gravity: each column "
            "is the gravity vector that position reads, in m/s² (magnitude ≈ 9.81)");
  EXPECT_EQ(error_of("# x\n0,-9.81,0,0,9.81,0\n9.81,0,0,-9.81,0,0\n0,0,9.81,0,0,-19.62\n"),
            "M_r.csv:2:6: the column of position 6 has magnitude 19.62 m/s², not gravity: each "
            "column is the gravity vector that position reads, in m/s² (magnitude ≈ 9.81)");
}

TEST(ReferenceMatrix, ReadsAFileAndReportsAMissingOne) {
  const testing::TempDir dir;
  const std::string path = dir.write("M_r.csv", kPaper);
  EXPECT_EQ(read_reference_file(path).positions(), 6u);
  const std::string missing = (dir.path() / "nope.csv").string();
  try {
    (void)read_reference_file(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open the file: No such file or directory");
  }
}

}  // namespace
}  // namespace orbitctl
