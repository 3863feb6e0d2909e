#pragma once
// Reads an orbitmon acceleration CSV (docs/orbitctl.md): a header row `t,ax,ay,az` (m/s²) or
// `t,ax_raw,ay_raw,az_raw` (int16 counts at ±16 g), then one sample per row. The whole file is
// checked cell by cell; the first problem throws InputError naming file, line and column.
// Timing (monotonic, regular t) is checked separately, in frame_builder.

#include <array>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace orbitctl {

enum class CsvUnits {
  calibrated,  // t,ax,ay,az in m/s²
  raw_counts,  // t,ax_raw,ay_raw,az_raw in int16 counts
};

// ±16 g full scale of the MPU-9250 accelerometer: 2048 LSB per g.
inline constexpr double kRawCountsPerG = 2048.0;
// Standard gravity (CGPM 1901), the g of "LSB/g": 1 g = 9.80665 m/s².
inline constexpr double kStandardGravity = 9.80665;

inline constexpr std::size_t kCsvColumns = 4;

struct CsvData {
  std::string source;  // the name used in messages (the path as given)
  CsvUnits units = CsvUnits::calibrated;
  std::vector<double> t_s;                   // time of each row, s
  std::array<std::vector<double>, 3> acc{};  // x, y, z in m/s² (raw counts already converted)

  [[nodiscard]] std::size_t rows() const { return t_s.size(); }
  // Data row i (0-based) sits on file line i + 2: line 1 is the header, blank lines are errors.
  [[nodiscard]] static std::size_t line_of_row(std::size_t row) { return row + 2; }
};

// Parses CSV text from `in`; `source` names it in messages.
[[nodiscard]] CsvData parse_csv(std::istream& in, std::string_view source);

// Opens and parses `path`; an unreadable or missing file is an InputError too.
[[nodiscard]] CsvData read_csv_file(const std::string& path);

}  // namespace orbitctl
