#pragma once
// The result of `orbitctl calibrate` for people (a table) and for programs (one JSON object with
// stable keys, documented in docs/orbitctl.md). NaN becomes "n/a" / null, never 0.

#include <Eigen/Core>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "orbitmon/core/calibration_fit.hpp"

namespace orbitctl {

// What is printed about one fit that ran (accepted or refused).
struct CalibrationReport {
  const orbitmon::core::CalibrationFit& fit;
  const Eigen::Matrix3Xd& reference_m_s2;     // M_r, one column per position
  const std::vector<std::string>& positions;  // capture file of each column, as given
  std::string reason;                         // the fit's reason with file names; empty if accepted
  double g_local_m_s2 = 0.0;
};

[[nodiscard]] nlohmann::ordered_json calibration_to_json(const CalibrationReport& report);

void write_calibration_table(std::ostream& out, const CalibrationReport& report);

[[nodiscard]] const char* model_name(orbitmon::core::CalibrationModelKind model);

}  // namespace orbitctl
