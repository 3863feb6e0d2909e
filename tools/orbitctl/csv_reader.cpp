#include "csv_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string>

#include "input_error.hpp"
#include "input_file.hpp"
#include "text_number.hpp"

namespace orbitctl {

namespace {

constexpr std::array<std::string_view, kCsvColumns> kCalibratedHeader{"t", "ax", "ay", "az"};
constexpr std::array<std::string_view, kCsvColumns> kRawHeader{"t", "ax_raw", "ay_raw", "az_raw"};
constexpr std::string_view kExpectedHeaders = "'t,ax,ay,az' or 't,ax_raw,ay_raw,az_raw'";

constexpr std::int64_t kInt16Min = -32768;
constexpr std::int64_t kInt16Max = 32767;

// A cell as it appears in a message: quoted, shortened if very long.
std::string quoted(std::string_view cell) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  if (cell.size() > kMax) {
    out.append(cell.substr(0, kMax)).append("...");
  } else {
    out.append(cell);
  }
  out.append("'");
  return out;
}

std::string columns(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " column" : " columns");
}

// Splits on ',' without allocating: fills `cells` (trimmed) and returns the column count,
// counting columns beyond `cells.size()` without storing them.
std::size_t split_cells(std::string_view line, std::array<std::string_view, kCsvColumns>& cells,
                        std::string_view& first_extra) {
  std::size_t count = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view cell = trim(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (count < cells.size()) {
      cells[count] = cell;
    } else if (count == cells.size()) {
      first_extra = cell;
    }
    ++count;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return count;
}

// std::getline minus the '\r' of a CRLF line ending.
std::string_view without_cr(const std::string& line) {
  std::string_view view(line);
  if (!view.empty() && view.back() == '\r') view.remove_suffix(1);
  return view;
}

CsvUnits parse_header(std::string_view line, std::string_view source) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";  // spreadsheets like to prepend one
  if (line.substr(0, kBom.size()) == kBom) line.remove_prefix(kBom.size());
  if (trim(line).empty()) {
    throw located_error(
        source, 1, 1,
        "the first line is blank; expected a header row " + std::string(kExpectedHeaders));
  }
  std::array<std::string_view, kCsvColumns> names{};
  std::string_view extra;
  const std::size_t count = split_cells(line, names, extra);

  if (names[0] != "t") {
    const bool other_separator =
        count == 1 && names[0].find_first_of(";\t") != std::string_view::npos;
    throw located_error(source, 1, 1,
                        "unknown header column " + quoted(names[0]) + "; expected 't' (header " +
                            std::string(kExpectedHeaders) + ")" +
                            (other_separator ? ", with columns separated by ','" : ""));
  }
  if (count < 2) {
    throw located_error(source, 1, 2,
                        "the header has only 1 column; expected " + std::string(kExpectedHeaders));
  }
  CsvUnits units{};
  if (names[1] == kCalibratedHeader[1]) {
    units = CsvUnits::calibrated;
  } else if (names[1] == kRawHeader[1]) {
    units = CsvUnits::raw_counts;
  } else {
    throw located_error(source, 1, 2,
                        "unknown header column " + quoted(names[1]) +
                            "; expected 'ax' or 'ax_raw' (header " + std::string(kExpectedHeaders) +
                            ")");
  }
  const auto& expected = units == CsvUnits::calibrated ? kCalibratedHeader : kRawHeader;
  const std::string expected_line =
      units == CsvUnits::calibrated ? "'t,ax,ay,az'" : "'t,ax_raw,ay_raw,az_raw'";
  for (std::size_t c = 2; c < kCsvColumns && c < count; ++c) {
    if (names[c] != expected[c]) {
      throw located_error(source, 1, c + 1,
                          "unknown header column " + quoted(names[c]) + "; expected '" +
                              std::string(expected[c]) + "' (header " + expected_line + ")");
    }
  }
  if (count < kCsvColumns) {
    throw located_error(source, 1, count + 1,
                        "the header is missing column '" + std::string(expected[count]) +
                            "'; expected " + expected_line);
  }
  if (count > kCsvColumns) {
    throw located_error(
        source, 1, kCsvColumns + 1,
        "unexpected extra header column " + quoted(extra) + "; expected exactly " + expected_line);
  }
  return units;
}

double parse_time_cell(std::string_view cell, std::string_view source, std::size_t line) {
  const ParsedDouble p = parse_double(cell);
  if (p.status == NumberStatus::ok) return p.value;
  if (cell.empty()) {
    throw located_error(source, line, 1, "expected a number in column 't', got an empty cell");
  }
  if (p.status == NumberStatus::non_finite) {
    throw located_error(source, line, 1,
                        "expected a finite number in column 't', got " + quoted(cell));
  }
  throw located_error(source, line, 1, "expected a number in column 't', got " + quoted(cell));
}

double parse_calibrated_cell(std::string_view cell, std::string_view column_name,
                             std::string_view source, std::size_t line, std::size_t column) {
  const ParsedDouble p = parse_double(cell);
  if (p.status == NumberStatus::ok) return p.value;
  const std::string col = "column '" + std::string(column_name) + "'";
  if (cell.empty()) {
    throw located_error(source, line, column,
                        "expected a number in " + col + ", got an empty cell");
  }
  if (p.status == NumberStatus::non_finite) {
    throw located_error(source, line, column,
                        "expected a finite number in " + col + ", got " + quoted(cell));
  }
  throw located_error(source, line, column,
                      "expected a number in " + col + ", got " + quoted(cell));
}

double parse_raw_cell(std::string_view cell, std::string_view column_name, std::string_view source,
                      std::size_t line, std::size_t column) {
  const std::string col = "column '" + std::string(column_name) + "'";
  const ParsedInteger p = parse_integer(cell);
  if (!p.ok) {
    if (cell.empty()) {
      throw located_error(source, line, column,
                          "expected an integer count in " + col + ", got an empty cell");
    }
    throw located_error(source, line, column,
                        "expected an integer count in " + col + ", got " + quoted(cell));
  }
  if (!p.in_range || p.value < kInt16Min || p.value > kInt16Max) {
    throw located_error(
        source, line, column,
        "raw count " + quoted(cell) + " in " + col + " is outside the int16 range [-32768, 32767]");
  }
  return static_cast<double>(p.value) * (kStandardGravity / kRawCountsPerG);
}

}  // namespace

CsvData parse_csv(std::istream& in, std::string_view source) {
  CsvData data;
  data.source = std::string(source);

  std::string buffer;
  if (!std::getline(in, buffer)) {
    if (in.bad()) throw file_error(source, "read error while reading the header");
    throw located_error(
        source, 1, 1, "the file is empty; expected a header row " + std::string(kExpectedHeaders));
  }
  data.units = parse_header(without_cr(buffer), source);
  const auto& names = data.units == CsvUnits::calibrated ? kCalibratedHeader : kRawHeader;

  std::size_t line = 1;
  std::array<std::string_view, kCsvColumns> cells{};
  while (std::getline(in, buffer)) {
    ++line;
    const std::string_view text = without_cr(buffer);
    if (trim(text).empty()) {
      throw located_error(source, line, 1,
                          "blank line; every line after the header must be a data row (only the "
                          "final line ending of the file is allowed)");
    }
    std::string_view extra;
    const std::size_t count = split_cells(text, cells, extra);
    if (count < kCsvColumns) {
      throw located_error(source, line, count + 1,
                          "missing column '" + std::string(names[count]) + "': the row has " +
                              columns(count) + ", the header has " + columns(kCsvColumns));
    }
    if (count > kCsvColumns) {
      throw located_error(source, line, kCsvColumns + 1,
                          "unexpected extra column: the row has " + columns(count) +
                              ", the header has " + columns(kCsvColumns));
    }
    data.t_s.push_back(parse_time_cell(cells[0], source, line));
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const std::size_t c = axis + 1;
      data.acc[axis].push_back(data.units == CsvUnits::calibrated
                                   ? parse_calibrated_cell(cells[c], names[c], source, line, c + 1)
                                   : parse_raw_cell(cells[c], names[c], source, line, c + 1));
    }
  }
  if (in.bad()) {
    throw file_error(source, "read error after line " + std::to_string(line));
  }
  return data;
}

CsvData read_csv_file(const std::string& path) {
  std::ifstream in = open_input_file(path, "the file");
  return parse_csv(in, path);
}

}  // namespace orbitctl
