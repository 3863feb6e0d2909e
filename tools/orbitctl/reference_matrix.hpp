#pragma once
// Reads the reference matrix M_r of a calibration (paper eq. 5) from a text file: what each
// position should read, in m/s², one column per position (docs/orbitctl.md, `calibrate`).
//
//   # M_r for a 6-face bench, rows x, y, z; columns = positions in file order
//   0,    -9.81, 0,    0,     9.81, 0
//   9.81,  0,    0,   -9.81,  0,    0
//   0,     0,    9.81, 0,     0,   -9.81
//
// Exactly three data rows (x, y, z), each with the same number k ≥ 6 of comma-separated
// numbers. `#` starts a comment; blank lines are ignored. Every problem throws InputError
// naming file, line and column (the column is the 1-based field, i.e. the position).

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>

namespace orbitctl {

// The paper's six positions; a calibration with fewer cannot determine its nine parameters
// with any redundancy.
inline constexpr std::size_t kMinCalibrationPositions = 6;

// Each column is gravity as seen in one position, so its magnitude must be close to g: a file
// written in g or mg instead of m/s² is refused rather than fitted.
inline constexpr double kReferenceMagnitudeTolerance = 0.10;

struct ReferenceMatrix {
  std::string source;  // the name used in messages
  Eigen::Matrix3Xd m_s2;

  [[nodiscard]] std::size_t positions() const { return static_cast<std::size_t>(m_s2.cols()); }
};

[[nodiscard]] ReferenceMatrix parse_reference_matrix(std::istream& in, std::string_view source);

// Opens and parses `path`; an unreadable or missing file is an InputError too.
[[nodiscard]] ReferenceMatrix read_reference_file(const std::string& path);

}  // namespace orbitctl
