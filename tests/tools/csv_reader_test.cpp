// CSV reader: both header kinds, line endings, and every malformed input with its exact
// file:line:column.

#include "csv_reader.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <sstream>
#include <string>

#include "input_error.hpp"
#include "input_error_of.hpp"
#include "temp_dir.hpp"

namespace orbitctl {
namespace {

CsvData parse(const std::string& text) {
  std::istringstream in(text);
  return parse_csv(in, "data.csv");
}

// The message parse() throws for `text` (fails the test if it does not throw).
std::string error_of(const std::string& text) {
  return testing::input_error_of([&] { (void)parse(text); }, text);
}

TEST(CsvReader, ReadsCalibratedFile) {
  const CsvData d = parse("t,ax,ay,az\n0,1.5,-2,3e1\n0.0005,4,5,6\n");
  EXPECT_EQ(d.units, CsvUnits::calibrated);
  EXPECT_EQ(d.source, "data.csv");
  ASSERT_EQ(d.rows(), 2u);
  EXPECT_DOUBLE_EQ(d.t_s[1], 0.0005);
  EXPECT_DOUBLE_EQ(d.acc[0][0], 1.5);
  EXPECT_DOUBLE_EQ(d.acc[1][0], -2.0);
  EXPECT_DOUBLE_EQ(d.acc[2][0], 30.0);
  EXPECT_DOUBLE_EQ(d.acc[2][1], 6.0);
}

TEST(CsvReader, ConvertsRawCountsAt2048LsbPerStandardG) {
  const CsvData d = parse("t,ax_raw,ay_raw,az_raw\n0,2048,-2048,0\n1,32767,-32768,+1\n");
  EXPECT_EQ(d.units, CsvUnits::raw_counts);
  ASSERT_EQ(d.rows(), 2u);
  EXPECT_DOUBLE_EQ(d.acc[0][0], 9.80665);
  EXPECT_DOUBLE_EQ(d.acc[1][0], -9.80665);
  EXPECT_DOUBLE_EQ(d.acc[2][0], 0.0);
  EXPECT_DOUBLE_EQ(d.acc[0][1], 32767.0 * 9.80665 / 2048.0);
  EXPECT_DOUBLE_EQ(d.acc[1][1], -16.0 * 9.80665);
  EXPECT_DOUBLE_EQ(d.acc[2][1], 9.80665 / 2048.0);
}

TEST(CsvReader, ToleratesCrlfAndAMissingFinalNewline) {
  const CsvData crlf = parse("t,ax,ay,az\r\n0,1,2,3\r\n1,4,5,6\r\n");
  ASSERT_EQ(crlf.rows(), 2u);
  EXPECT_DOUBLE_EQ(crlf.acc[2][1], 6.0);
  const CsvData no_final = parse("t,ax,ay,az\n0,1,2,3\n1,4,5,6");
  ASSERT_EQ(no_final.rows(), 2u);
  EXPECT_DOUBLE_EQ(no_final.acc[2][1], 6.0);
}

TEST(CsvReader, ToleratesSpacesAroundCellsAndAByteOrderMark) {
  const CsvData d = parse("\xEF\xBB\xBFt, ax , ay,az\n 0 , 1,\t2 ,3\n");
  ASSERT_EQ(d.rows(), 1u);
  EXPECT_DOUBLE_EQ(d.acc[1][0], 2.0);
}

TEST(CsvReader, HeaderOnlyIsAValidEmptyTable) {
  EXPECT_EQ(parse("t,ax,ay,az\n").rows(), 0u);
}

TEST(CsvReader, ReadsAFileWithCrlfFromDisk) {
  const testing::TempDir dir;
  const std::string path = dir.write("crlf.csv", "t,ax_raw,ay_raw,az_raw\r\n0,1,2,3\r\n");
  const CsvData d = read_csv_file(path);
  EXPECT_EQ(d.source, path);
  ASSERT_EQ(d.rows(), 1u);
  EXPECT_DOUBLE_EQ(d.acc[2][0], 3.0 * 9.80665 / 2048.0);
}

TEST(CsvReader, MissingFileNamesTheFileAndTheReason) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "absent.csv").string();
  try {
    (void)read_csv_file(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open the file: No such file or directory");
  }
}

TEST(CsvReader, DirectoryIsRejected) {
  const testing::TempDir dir;
  try {
    (void)read_csv_file(dir.path().string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("it is a directory"), std::string::npos) << e.what();
  }
}

struct BadCsv {
  const char* name;
  std::string text;
  std::string location;  // exact "data.csv:L:C: "
  std::string message;   // a part of the message that must be there
};

// gtest prints a parameter with the test name; the case name says it all.
void PrintTo(const BadCsv& c, std::ostream* os) {
  *os << c.name;
}

class CsvReaderRejects : public ::testing::TestWithParam<BadCsv> {};

TEST_P(CsvReaderRejects, WithFileLineAndColumn) {
  const BadCsv& c = GetParam();
  const std::string msg = error_of(c.text);
  EXPECT_EQ(msg.substr(0, c.location.size()), c.location) << msg;
  EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

const std::string kHead = "t,ax,ay,az\n0,1,2,3\n";  // line 2 good, line 3 is the probe
const std::string kRawHead = "t,ax_raw,ay_raw,az_raw\n0,1,2,3\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, CsvReaderRejects,
    ::testing::Values(
        BadCsv{"empty_file", "", "data.csv:1:1: ", "the file is empty"},
        BadCsv{"blank_header", "\nt,ax,ay,az\n", "data.csv:1:1: ", "first line is blank"},
        BadCsv{"no_header", "0,1,2,3\n", "data.csv:1:1: ", "unknown header column '0'"},
        BadCsv{"semicolon_separator", "t;ax;ay;az\n",
               "data.csv:1:1: ", "with columns separated by ','"},
        BadCsv{"unknown_first", "time,ax,ay,az\n",
               "data.csv:1:1: ", "unknown header column 'time'"},
        BadCsv{"unknown_second", "t,bx,ay,az\n",
               "data.csv:1:2: ", "unknown header column 'bx'; expected 'ax' or 'ax_raw'"},
        BadCsv{"mixed_kinds", "t,ax,ay_raw,az\n",
               "data.csv:1:3: ", "unknown header column 'ay_raw'; expected 'ay'"},
        BadCsv{"wrong_case", "t,ax,ay,AZ\n", "data.csv:1:4: ", "unknown header column 'AZ'"},
        BadCsv{"header_one_column", "t\n", "data.csv:1:2: ", "only 1 column"},
        BadCsv{"header_missing_column", "t,ax,ay\n",
               "data.csv:1:4: ", "the header is missing column 'az'"},
        BadCsv{"raw_header_missing_column", "t,ax_raw,ay_raw\n",
               "data.csv:1:4: ", "the header is missing column 'az_raw'"},
        BadCsv{"header_extra_column", "t,ax,ay,az,temp\n",
               "data.csv:1:5: ", "unexpected extra header column 'temp'"},
        BadCsv{"row_missing_column", kHead + "0.1,1,2\n",
               "data.csv:3:4: ", "missing column 'az': the row has 3 columns, the header has 4"},
        BadCsv{"row_one_column", kHead + "0.1\n",
               "data.csv:3:2: ", "missing column 'ax': the row has 1 column"},
        BadCsv{"row_extra_column", kHead + "0.1,1,2,3,4\n",
               "data.csv:3:5: ", "unexpected extra column: the row has 5 columns"},
        BadCsv{"row_trailing_comma", kHead + "0.1,1,2,3,\n",
               "data.csv:3:5: ", "unexpected extra column"},
        BadCsv{"non_numeric", kHead + "0.1,1,abc,3\n",
               "data.csv:3:3: ", "expected a number in column 'ay', got 'abc'"},
        BadCsv{"trailing_garbage", kHead + "0.1,1.5g,2,3\n",
               "data.csv:3:2: ", "expected a number in column 'ax', got '1.5g'"},
        BadCsv{"decimal_comma", kHead + "0.1,1,2,3\n0.2,\"1,5\",2,3\n",
               "data.csv:4:5: ", "unexpected extra column"},
        BadCsv{"empty_cell", kHead + "0.1,1,,3\n",
               "data.csv:3:3: ", "expected a number in column 'ay', got an empty cell"},
        BadCsv{"nan_cell", kHead + "0.1,nan,2,3\n",
               "data.csv:3:2: ", "expected a finite number in column 'ax', got 'nan'"},
        BadCsv{"inf_cell", kHead + "0.1,1,2,-inf\n",
               "data.csv:3:4: ", "expected a finite number in column 'az', got '-inf'"},
        BadCsv{"overflow_cell", kHead + "0.1,1,1e999,3\n",
               "data.csv:3:3: ", "expected a finite number in column 'ay', got '1e999'"},
        BadCsv{"non_numeric_t", kHead + "abc,1,2,3\n",
               "data.csv:3:1: ", "expected a number in column 't', got 'abc'"},
        BadCsv{"nan_t", kHead + "NaN,1,2,3\n",
               "data.csv:3:1: ", "expected a finite number in column 't', got 'NaN'"},
        BadCsv{"empty_t", kHead + ",1,2,3\n",
               "data.csv:3:1: ", "expected a number in column 't', got an empty cell"},
        BadCsv{"blank_line_inside", kHead + "\n0.2,1,2,3\n", "data.csv:3:1: ", "blank line"},
        BadCsv{"blank_crlf_line_inside", "t,ax,ay,az\r\n0,1,2,3\r\n\r\n0.2,1,2,3\r\n",
               "data.csv:3:1: ", "blank line"},
        BadCsv{"whitespace_line", kHead + "  \t\n0.2,1,2,3\n", "data.csv:3:1: ", "blank line"},
        BadCsv{"two_final_newlines", kHead + "0.1,1,2,3\n\n", "data.csv:4:1: ", "blank line"},
        BadCsv{"raw_fraction", kRawHead + "0.1,12.5,0,0\n",
               "data.csv:3:2: ", "expected an integer count in column 'ax_raw', got '12.5'"},
        BadCsv{"raw_exponent", kRawHead + "0.1,0,1e3,0\n",
               "data.csv:3:3: ", "expected an integer count in column 'ay_raw', got '1e3'"},
        BadCsv{"raw_nan", kRawHead + "0.1,0,0,nan\n",
               "data.csv:3:4: ", "expected an integer count in column 'az_raw', got 'nan'"},
        BadCsv{"raw_above_int16", kRawHead + "0.1,0,32768,0\n", "data.csv:3:3: ",
               "raw count '32768' in column 'ay_raw' is outside the int16 range [-32768, 32767]"},
        BadCsv{"raw_below_int16", kRawHead + "0.1,-32769,0,0\n",
               "data.csv:3:2: ", "outside the int16 range"},
        BadCsv{"raw_beyond_int64", kRawHead + "0.1,0,0,99999999999999999999\n",
               "data.csv:3:4: ", "outside the int16 range"},
        BadCsv{"raw_non_numeric", kRawHead + "0.1,0,x,0\n",
               "data.csv:3:3: ", "expected an integer count in column 'ay_raw', got 'x'"}),
    [](const ::testing::TestParamInfo<BadCsv>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace orbitctl
