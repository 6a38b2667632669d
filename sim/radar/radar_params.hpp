// Radar parameters: the `hugin-a3` preset of radar-model.md and the table of every
// parameter a scene may override (`sensors.radar.<key>`), with its unit in the key.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace radar4d::sim {

struct RadarParams {
  std::string preset = "hugin-a3";
  double carrier_hz = 77e9;
  double range_min_m = 0.5;
  double range_max_m = 42.0;
  double range_bin_m = 0.1;
  double fov_az_deg = 100.0;  // full width, symmetric about boresight (±50°)
  double fov_el_deg = 30.0;   // full height (±15°)
  double az_bin_deg = 1.0;
  double el_bin_deg = 1.3;
  double az_resolution_deg = 1.25;  // beam width: sets the angular measurement noise
  double el_resolution_deg = 2.0;
  double doppler_bin_mps = 0.1;
  double doppler_max_mps = 20.0;  // unambiguous interval ±doppler_max_mps; beyond it wraps
  int max_points = 5000;          // highest SNR kept
  double snr_ref_db = 45.0;       // SNR of σ = 1 m² at 10 m
  double threshold_db = 13.0;     // detection threshold on SNR; P_fa = exp(−10^(T/10))
  double power_offset_db = 0.0;   // power_db = SNR + offset
  double ray_step_deg = 0.25;     // the jittered ray grid, finer than the beam
  int person_rays = 1024;         // extra rays cast over each person's angular box
  double range_noise_floor_m = 0.02;
  double az_noise_floor_deg = 0.1;
  double el_noise_floor_deg = 0.2;
  double doppler_noise_floor_mps = 0.02;
  bool speckle = true;             // Exp(1) fluctuation per cell and frame
  bool false_alarms = true;        // thermal-noise detections, Poisson over all cells
  bool measurement_noise = true;   // Gaussian noise on range, angles and Doppler

  double wavelength_m() const { return 299792458.0 / carrier_hz; }
  double threshold_linear() const { return std::pow(10.0, threshold_db / 10.0); }
  // Exponentially distributed noise power crosses T with probability exp(−T).
  double false_alarm_probability() const { return std::exp(-threshold_linear()); }
  int range_cells() const { return static_cast<int>(std::ceil((range_max_m - range_min_m) / range_bin_m - 1e-9)); }
  int az_cells() const { return static_cast<int>(std::ceil(fov_az_deg / az_bin_deg - 1e-9)); }
  int el_cells() const { return static_cast<int>(std::ceil(fov_el_deg / el_bin_deg - 1e-9)); }
  int doppler_cells() const { return static_cast<int>(std::lround(2.0 * doppler_max_mps / doppler_bin_mps)); }

  // Empty when valid, else the offending scene key and what is wrong with it.
  std::optional<struct RadarParamProblem> validate() const;
};

struct RadarParamProblem {
  std::string key;
  std::string message;
};

// The presets by name; std::nullopt for an unknown one.
std::optional<RadarParams> radar_preset(std::string_view name);
std::vector<std::string> radar_preset_names();

// One overridable parameter: its scene key and the member it sets.
struct RadarParamField {
  std::string_view key;
  std::variant<double RadarParams::*, int RadarParams::*, bool RadarParams::*> member;
};
const std::vector<RadarParamField>& radar_param_fields();

}  // namespace radar4d::sim
