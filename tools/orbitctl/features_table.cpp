#include "features_table.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

namespace orbitctl {

namespace {

using orbitmon::core::Features;

// Fixed-point with `decimals`, or "n/a" for a value that is not available.
std::string num(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// Significant digits, for quantities spanning decades (σ of the frequency).
std::string sig(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string pad(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : std::string(width - text.size(), ' ') + text;
}

// "  label          v1  v2  v3  unit" with right-aligned columns.
template <typename Values>
void row(std::ostream& out, const char* label, const Values& values, const char* unit) {
  char head[32];
  std::snprintf(head, sizeof head, "  %-22s", label);
  out << head;
  for (const auto& v : values) out << pad(v, 11);
  if (unit[0] != '\0') out << "  " << unit;
  out << '\n';
}

const char* yes_no(bool b) {
  return b ? "yes" : "no";
}

}  // namespace

void write_features_table(std::ostream& out, const Features& f, const FrameContext& c) {
  out << "frame " << c.index << "  t = " << num(c.t_start_s, 6) << " s  " << c.samples
      << " samples at " << num(c.sample_rate_hz, 3) << " Hz  "
      << (f.dormant ? "DORMANT" : "running") << " (activity ratio " << num(f.activity_ratio, 2)
      << ")\n";

  out << "  frequency              " << num(f.sine.frequency_hz, 6) << " ± "
      << sig(f.sine.frequency_std_hz, 3) << " Hz (1 sigma)\n";
  out << "  orbit                  " << orbitmon::core::to_string(f.orbit_type) << "  (b/a "
      << num(f.pca.axis_ratio, 4) << ")\n";
  out << "  phi_g                  "
      << (f.phi_g_valid ? num(f.phi_g_deg, 3) + " deg" : std::string("n/a (not determined)"))
      << '\n';

  row(out, "", std::array<std::string, 3>{"PC1", "PC2", "PC3"}, "");
  row(out, "PC amplitude",
      std::array{num(f.pc_amplitude[0], 4), num(f.pc_amplitude[1], 4), num(f.pc_amplitude[2], 4)},
      "m/s²");
  row(out, "PC amplitude sigma",
      std::array{num(f.pc_amplitude_std[0], 4), num(f.pc_amplitude_std[1], 4),
                 num(f.pc_amplitude_std[2], 4)},
      "m/s²");
  row(out, "PDF R", std::array{num(f.pdf[0].amplitude_R, 4), num(f.pdf[1].amplitude_R, 4)}, "m/s²");
  row(out, "PDF sigma", std::array{num(f.pdf[0].sigma, 4), num(f.pdf[1].sigma, 4)}, "m/s²");
  row(out, "PDF identifiable",
      std::array<std::string, 2>{yes_no(f.pdf[0].identifiable), yes_no(f.pdf[1].identifiable)}, "");
  row(out, "spectral peak a", std::array{num(f.spectral[0].a_max, 4), num(f.spectral[1].a_max, 4)},
      "m/s²");
  row(out, "spectral peak f",
      std::array{num(f.spectral[0].f_max_hz, 4), num(f.spectral[1].f_max_hz, 4)}, "Hz");
  row(out, "spectral peak v",
      std::array{num(f.spectral[0].v_max_mm_s, 3), num(f.spectral[1].v_max_mm_s, 3)}, "mm/s");
  row(out, "spectral peak s (p-p)",
      std::array{num(f.spectral[0].s_max_um, 1), num(f.spectral[1].s_max_um, 1)}, "µm");
  out << "  EFD semi-axes          " << num(f.efd.semi_major, 4) << " / "
      << num(f.efd.semi_minor, 4) << " m/s²  (orientation " << num(f.efd.orientation_deg, 2)
      << " deg)\n";

  row(out, "", std::array<std::string, 3>{"x", "y", "z"}, "");
  const auto per_axis = [&](const char* label, auto get, int decimals, const char* unit) {
    row(out, label,
        std::array{num(get(f.axis[0]), decimals), num(get(f.axis[1]), decimals),
                   num(get(f.axis[2]), decimals)},
        unit);
  };
  per_axis(
      "RMS acceleration", [](const auto& a) { return a.rms_acc; }, 4, "m/s²");
  per_axis(
      "ISO velocity (RMS)", [](const auto& a) { return a.iso_velocity_rms_mm_s; }, 3, "mm/s");
  per_axis(
      "peak acceleration", [](const auto& a) { return a.peak_acc; }, 4, "m/s²");
  per_axis(
      "crest factor", [](const auto& a) { return a.crest_factor; }, 3, "");
  per_axis(
      "kurtosis", [](const auto& a) { return a.kurtosis; }, 3, "");
  row(out, "gravity (DC)",
      std::array{num(f.gravity[0], 4), num(f.gravity[1], 4), num(f.gravity[2], 4)}, "m/s²");
  out << '\n';
}

}  // namespace orbitctl
