#include "features_json.hpp"

#include <cmath>
#include <string>

namespace orbitctl {

namespace {

using json = nlohmann::ordered_json;
using orbitmon::core::Features;

json number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

// An array with one element per item of `items`, each mapped by `get`.
template <typename Range, typename Get>
json array_of(const Range& items, Get get) {
  json out = json::array();
  for (const auto& item : items) out.push_back(get(item));
  return out;
}

json vector3(const Eigen::Vector3d& v) {
  return json::array({number(v[0]), number(v[1]), number(v[2])});
}

}  // namespace

json features_to_json(const Features& f, const FrameContext& context) {
  json j;
  j["frame"] = context.index;
  j["t_start_s"] = number(context.t_start_s);
  j["samples"] = context.samples;
  j["sample_rate_hz"] = number(context.sample_rate_hz);

  j["dormant"] = f.dormant;
  j["activity_ratio"] = number(f.activity_ratio);
  j["orbit_type"] = std::string(orbitmon::core::to_string(f.orbit_type));

  j["frequency_valid"] = f.sine.valid;
  j["frequency_hz"] = number(f.sine.frequency_hz);
  j["frequency_std_hz"] = number(f.sine.frequency_std_hz);
  j["sine_offset"] = array_of(f.sine.axis, [](const auto& a) { return number(a.offset); });
  j["sine_amplitude"] = array_of(f.sine.axis, [](const auto& a) { return number(a.amplitude); });
  j["sine_amplitude_std"] =
      array_of(f.sine.axis, [](const auto& a) { return number(a.amplitude_std); });
  j["sine_phase_rad"] = array_of(f.sine.axis, [](const auto& a) { return number(a.phase_rad); });
  j["sine_residual_std"] =
      array_of(f.sine.axis, [](const auto& a) { return number(a.residual_std); });
  j["trimmed_periods"] = number(f.trimmed_periods);
  j["trimmed_samples"] = f.trimmed_samples;

  j["pca_valid"] = f.pca.valid;
  j["axis_ratio"] = number(f.pca.axis_ratio);
  j["pca_singular_values"] = vector3(f.pca.singular_values);
  j["pc_std"] = vector3(f.pca.component_std);
  j["pc_amplitude"] = array_of(f.pc_amplitude, [](double v) { return number(v); });
  j["pc_amplitude_std"] = array_of(f.pc_amplitude_std, [](double v) { return number(v); });

  j["phi_g_valid"] = f.phi_g_valid;
  j["phi_g_deg"] = f.phi_g_valid ? number(f.phi_g_deg) : json(nullptr);

  j["spectral_a_max"] = array_of(f.spectral, [](const auto& s) { return number(s.a_max); });
  j["spectral_f_max_hz"] = array_of(f.spectral, [](const auto& s) { return number(s.f_max_hz); });
  j["spectral_v_max_mm_s"] =
      array_of(f.spectral, [](const auto& s) { return number(s.v_max_mm_s); });
  j["spectral_s_max_um"] = array_of(f.spectral, [](const auto& s) { return number(s.s_max_um); });

  j["pdf_valid"] = array_of(f.pdf, [](const auto& p) { return json(p.valid); });
  j["pdf_identifiable"] = array_of(f.pdf, [](const auto& p) { return json(p.identifiable); });
  j["pdf_R"] = array_of(f.pdf, [](const auto& p) { return number(p.amplitude_R); });
  j["pdf_sigma"] = array_of(f.pdf, [](const auto& p) { return number(p.sigma); });
  j["pdf_mu"] = array_of(f.pdf, [](const auto& p) { return number(p.mu); });
  j["pdf_l1_residual"] = array_of(f.pdf, [](const auto& p) { return number(p.l1_residual); });

  j["efd_valid"] = f.efd.valid;
  j["efd_semi_axes"] = json::array({number(f.efd.semi_major), number(f.efd.semi_minor)});
  j["efd_orientation_deg"] = number(f.efd.orientation_deg);

  j["gravity"] = vector3(f.gravity);
  j["std_acc"] = array_of(f.axis, [](const auto& a) { return number(a.std_dev); });
  j["rms_acc"] = array_of(f.axis, [](const auto& a) { return number(a.rms_acc); });
  j["peak_acc"] = array_of(f.axis, [](const auto& a) { return number(a.peak_acc); });
  j["crest_factor"] = array_of(f.axis, [](const auto& a) { return number(a.crest_factor); });
  j["kurtosis"] = array_of(f.axis, [](const auto& a) { return number(a.kurtosis); });
  j["iso_velocity_rms_mm_s"] =
      array_of(f.axis, [](const auto& a) { return number(a.iso_velocity_rms_mm_s); });
  return j;
}

}  // namespace orbitctl
