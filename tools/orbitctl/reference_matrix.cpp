#include "reference_matrix.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <vector>

#include "csv_reader.hpp"
#include "input_error.hpp"
#include "input_file.hpp"
#include "text_number.hpp"

namespace orbitctl {

namespace {

constexpr std::array<char, 3> kAxisNames{'x', 'y', 'z'};

struct Row {
  std::size_t line = 0;
  std::vector<double> values;
};

std::string row_name(std::size_t axis) {
  return std::string("row '") + kAxisNames[axis] + "'";
}

// The text of a line without its CRLF '\r', its comment and surrounding blanks.
std::string_view content_of(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const auto hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  return trim(line);
}

double parse_cell(std::string_view cell, std::string_view source, std::size_t line,
                  std::size_t column, std::size_t axis) {
  const ParsedDouble p = parse_double(cell);
  if (p.status == NumberStatus::ok) return p.value;
  const std::string where = "in " + row_name(axis) + ", position " + std::to_string(column);
  if (cell.empty()) {
    throw located_error(source, line, column, "expected a number " + where + ", got an empty cell");
  }
  const std::string kind = p.status == NumberStatus::non_finite ? "a finite number" : "a number";
  throw located_error(
      source, line, column,
      "expected " + kind + " (m/s²) " + where + ", got '" + std::string(cell) + "'");
}

Row parse_row(std::string_view text, std::string_view source, std::size_t line, std::size_t axis) {
  Row row{line, {}};
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view cell = trim(text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    row.values.push_back(parse_cell(cell, source, line, row.values.size() + 1, axis));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return row;
}

std::string values(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " value" : " values");
}

void check_shape(const std::vector<Row>& rows, std::string_view source) {
  if (rows.size() < kAxisNames.size()) {
    const std::string found = rows.empty() ? "no data rows"
                                           : "only " + std::to_string(rows.size()) + " data row" +
                                                 (rows.size() == 1 ? "" : "s");
    throw file_error(source, found +
                                 "; a reference matrix has three rows (x, y, z) with one "
                                 "column per position");
  }
  const std::size_t k = rows[0].values.size();
  for (std::size_t axis = 1; axis < rows.size(); ++axis) {
    const std::size_t n = rows[axis].values.size();
    if (n != k) {
      throw located_error(source, rows[axis].line, std::min(n, k) + 1,
                          row_name(axis) + " has " + values(n) + " but " + row_name(0) + " (line " +
                              std::to_string(rows[0].line) + ") has " + std::to_string(k) +
                              "; every row needs one value per position");
    }
  }
  if (k < kMinCalibrationPositions) {
    throw located_error(source, rows[0].line, 1,
                        "the reference has " + std::to_string(k) +
                            " columns (positions); a calibration needs at least " +
                            std::to_string(kMinCalibrationPositions));
  }
}

void check_magnitudes(const Eigen::Matrix3Xd& m, std::string_view source, std::size_t line) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const double magnitude = m.col(j).norm();
    if (std::abs(magnitude - kStandardGravity) > kReferenceMagnitudeTolerance * kStandardGravity) {
      throw located_error(source, line, static_cast<std::size_t>(j) + 1,
                          "the column of position " + std::to_string(j + 1) + " has magnitude " +
                              format_significant(magnitude) +
                              " m/s², not gravity: each column is the gravity vector that "
                              "position reads, in m/s² (magnitude ≈ 9.81)");
    }
  }
}

}  // namespace

ReferenceMatrix parse_reference_matrix(std::istream& in, std::string_view source) {
  std::vector<Row> rows;
  std::string buffer;
  std::size_t line = 0;
  while (std::getline(in, buffer)) {
    ++line;
    std::string_view text(buffer);
    constexpr std::string_view kBom = "\xEF\xBB\xBF";  // spreadsheets like to prepend one
    if (line == 1 && text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());
    text = content_of(text);
    if (text.empty()) continue;
    if (rows.size() == kAxisNames.size()) {
      // A k × 3 file (one line per position) is the likely mistake: say so.
      const bool transposed = rows[0].values.size() == kAxisNames.size();
      throw located_error(
          source, line, 1,
          std::string("a fourth data row; the reference has exactly three rows "
                      "(x, y, z) with one column per position") +
              (transposed ? " (this file looks transposed: one line per position)" : ""));
    }
    rows.push_back(parse_row(text, source, line, rows.size()));
  }
  if (in.bad()) throw file_error(source, "read error after line " + std::to_string(line));
  check_shape(rows, source);

  ReferenceMatrix out{std::string(source), Eigen::Matrix3Xd(3, rows[0].values.size())};
  for (std::size_t axis = 0; axis < kAxisNames.size(); ++axis) {
    for (std::size_t j = 0; j < rows[axis].values.size(); ++j) {
      out.m_s2(static_cast<Eigen::Index>(axis), static_cast<Eigen::Index>(j)) =
          rows[axis].values[j];
    }
  }
  check_magnitudes(out.m_s2, source, rows[0].line);
  return out;
}

ReferenceMatrix read_reference_file(const std::string& path) {
  std::ifstream in = open_input_file(path, "the file");
  return parse_reference_matrix(in, path);
}

}  // namespace orbitctl
