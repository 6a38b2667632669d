#include "sim/radar/radar_params.hpp"

namespace radar4d::sim {

std::optional<RadarParams> radar_preset(std::string_view name) {
  // The paper's Sensrad Hugin A3-Sample in its short-range profile; values the Hugin does not
  // publish come from the Arbe Phoenix it is built on (radar-model.md).
  if (name == "hugin-a3") return RadarParams{};
  return std::nullopt;
}

std::vector<std::string> radar_preset_names() { return {"hugin-a3"}; }

const std::vector<RadarParamField>& radar_param_fields() {
  using P = RadarParams;
  static const std::vector<RadarParamField> fields = {
      {"carrier_hz", &P::carrier_hz},
      {"range_min_m", &P::range_min_m},
      {"range_max_m", &P::range_max_m},
      {"range_bin_m", &P::range_bin_m},
      {"fov_az_deg", &P::fov_az_deg},
      {"fov_el_deg", &P::fov_el_deg},
      {"az_bin_deg", &P::az_bin_deg},
      {"el_bin_deg", &P::el_bin_deg},
      {"az_resolution_deg", &P::az_resolution_deg},
      {"el_resolution_deg", &P::el_resolution_deg},
      {"doppler_bin_mps", &P::doppler_bin_mps},
      {"doppler_max_mps", &P::doppler_max_mps},
      {"max_points", &P::max_points},
      {"snr_ref_db", &P::snr_ref_db},
      {"threshold_db", &P::threshold_db},
      {"power_offset_db", &P::power_offset_db},
      {"ray_step_deg", &P::ray_step_deg},
      {"person_rays", &P::person_rays},
      {"range_noise_floor_m", &P::range_noise_floor_m},
      {"az_noise_floor_deg", &P::az_noise_floor_deg},
      {"el_noise_floor_deg", &P::el_noise_floor_deg},
      {"doppler_noise_floor_mps", &P::doppler_noise_floor_mps},
      {"speckle", &P::speckle},
      {"false_alarms", &P::false_alarms},
      {"measurement_noise", &P::measurement_noise},
  };
  return fields;
}

std::optional<RadarParamProblem> RadarParams::validate() const {
  if (!(carrier_hz > 0)) return RadarParamProblem{"carrier_hz", "must be positive"};
  if (!(range_min_m > 0)) return RadarParamProblem{"range_min_m", "must be positive"};
  if (!(range_max_m > range_min_m)) return RadarParamProblem{"range_max_m", "must exceed range_min_m"};
  if (!(range_bin_m > 0) || range_bin_m > range_max_m - range_min_m)
    return RadarParamProblem{"range_bin_m", "must be positive and no larger than the range span"};
  if ((range_max_m - range_min_m) / range_bin_m > 1e6) return RadarParamProblem{"range_bin_m", "gives more than 1e6 range cells"};
  if (range_max_m > 10000) return RadarParamProblem{"range_max_m", "must not exceed 10000 m"};
  if (!(fov_az_deg > 0 && fov_az_deg < 180)) return RadarParamProblem{"fov_az_deg", "must lie in (0, 180)"};
  if (!(fov_el_deg > 0 && fov_el_deg < 180)) return RadarParamProblem{"fov_el_deg", "must lie in (0, 180)"};
  if (!(az_bin_deg > 0 && az_bin_deg <= fov_az_deg)) return RadarParamProblem{"az_bin_deg", "must lie in (0, fov_az_deg]"};
  if (!(el_bin_deg > 0 && el_bin_deg <= fov_el_deg)) return RadarParamProblem{"el_bin_deg", "must lie in (0, fov_el_deg]"};
  if (!(az_resolution_deg > 0)) return RadarParamProblem{"az_resolution_deg", "must be positive"};
  if (!(el_resolution_deg > 0)) return RadarParamProblem{"el_resolution_deg", "must be positive"};
  if (!(doppler_bin_mps > 0)) return RadarParamProblem{"doppler_bin_mps", "must be positive"};
  if (!(doppler_max_mps >= doppler_bin_mps)) return RadarParamProblem{"doppler_max_mps", "must be at least doppler_bin_mps"};
  if (doppler_cells() > 100000) return RadarParamProblem{"doppler_bin_mps", "gives more than 100000 Doppler bins over ±doppler_max_mps"};
  if (max_points < 1) return RadarParamProblem{"max_points", "must be at least 1"};
  if (!(threshold_db > 0)) return RadarParamProblem{"threshold_db", "must be positive"};
  if (!(ray_step_deg >= 0.01 && ray_step_deg <= az_bin_deg && ray_step_deg <= el_bin_deg))
    return RadarParamProblem{"ray_step_deg", "must lie in [0.01, min(az_bin_deg, el_bin_deg)]"};
  if ((fov_az_deg / ray_step_deg) * (fov_el_deg / ray_step_deg) > 4.0e6)
    return RadarParamProblem{"ray_step_deg", "gives more than 4 million rays per frame"};
  if (person_rays < 0 || person_rays > 200000) return RadarParamProblem{"person_rays", "must lie in [0, 200000]"};
  if (range_noise_floor_m < 0 || az_noise_floor_deg < 0 || el_noise_floor_deg < 0 ||
      doppler_noise_floor_mps < 0)
    return RadarParamProblem{"range_noise_floor_m", "the noise floors must not be negative"};
  if (static_cast<double>(range_cells()) * az_cells() * el_cells() > 4.0e9)
    return RadarParamProblem{"range_bin_m", "the range-azimuth-elevation grid has more than 4e9 cells"};
  return std::nullopt;
}

}  // namespace radar4d::sim
