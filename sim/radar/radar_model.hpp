// The simplified 4D radar (radar-model.md, steps 3–7 and 9): the backscatter of each ray's
// patch, range–azimuth–elevation cells with a Doppler histogram, speckle, threshold
// detection, range peaks and their centroids, thermal false alarms, measurement noise and the
// max_points cut. Pure functions of their inputs and the counter-based streams.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/radar_point.hpp"
#include "core/random.hpp"
#include "sim/radar/radar_params.hpp"
#include "sim/scene/materials.hpp"

namespace radar4d::sim {

// One ray's return, before cells are formed.
struct Echo {
  std::uint32_t beam = 0;        // angular cell: el_cell · az_cells + az_cell
  std::uint32_t range_cell = 0;
  float range_m = 0;
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  // unit, radar frame
  float doppler_mps = 0;         // wrapped into the unambiguous interval
  float power = 0;               // SNR contribution relative to snr_ref: σ/1 m² · (10 m / R)⁴; 0 = none
  std::uint16_t label = 0;
  std::uint16_t instance = 0;
};

struct DetectionStats {
  size_t echoes = 0;          // rays that returned power inside the range window
  size_t cells = 0;           // occupied range–azimuth–elevation cells
  size_t detected_cells = 0;  // cells above the threshold
  size_t peaks = 0;           // points from targets
  size_t false_alarms = 0;
  size_t clutter = 0;         // particle clutter points handed to detect()
  size_t dropped = 0;         // points cut by max_points
};

// A finished point with the key of its range–azimuth–elevation cell (output order), for
// points formed outside detect() (particle clutter) that join the max_points cut.
struct KeyedPoint {
  std::uint64_t cell_key = 0;
  RadarPoint point;
};

class RadarModel {
 public:
  explicit RadarModel(const RadarParams& params);

  // Backscatter σ (m²) of the patch a ray of solid angle dΩ hits at range R and incidence θ:
  // σ = 4·ρ·R²·dΩ·cosθ·[(1−k_s) + k_s·|cos 2θ|ⁿ / cosθ]   (diffuse plus specular lobe).
  static double backscatter_m2(const Material& material, double range_m, double solid_angle_sr, double cos_incidence);

  // The echo of one ray (radar-frame direction and angles, world-frame relative velocity
  // projected on the ray: radial_velocity_mps = (v_target − v_sensor)·r̂). attenuation_db is
  // the two-way loss along the ray's path (particle volumes, step 6), taken off the power.
  std::optional<Echo> echo(const Eigen::Vector3f& direction, float azimuth_rad, float elevation_rad, float solid_angle_sr,
                           double range_m, double cos_incidence, const Material& material, double radial_velocity_mps,
                           std::uint16_t label, std::uint16_t instance, double attenuation_db = 0.0) const;

  // Steps 5, 7 and 9: cells, detection, points. `echoes` is consumed in the given order (ray
  // order), which, with the counter-based streams of (seed, frame), fixes the result.
  // `extra` (particle clutter) joins the points before the max_points cut.
  std::vector<RadarPoint> detect(const std::vector<Echo>& echoes, std::uint64_t seed, std::uint64_t frame,
                                 DetectionStats* stats = nullptr, const std::vector<KeyedPoint>& extra = {}) const;

  // A point at (R, az, el) with its power from the SNR and its RCS from the link budget
  // (step 9), as detect() forms them.
  RadarPoint make_point(double range_m, double azimuth_rad, double elevation_rad, double doppler_mps, double snr_db,
                        std::uint16_t label, std::uint16_t instance) const;
  // Index of a range–azimuth–elevation cell: keys speckle and noise draws, and orders output.
  std::uint64_t cell_key(std::uint64_t beam, std::uint64_t range_cell) const;

  // Folds a radial velocity into [−doppler_max, doppler_max).
  double wrap_doppler(double doppler_mps) const;

  // What the radar reports for a point whose true values are `truth`: step 7's measurement
  // noise σ = max(floor, resolution / √(2·SNR)) on range, azimuth, elevation and Doppler (when
  // enabled; normal draws first_draw … first_draw + 3 of `key` in `rng`), range and angles
  // clamped to the sensor's window, Doppler wrapped. Shared by targets and particle clutter.
  struct Measurement {
    double range_m = 0.0;
    double azimuth_rad = 0.0;
    double elevation_rad = 0.0;
    double doppler_mps = 0.0;
  };
  Measurement measure(Measurement truth, double snr_linear, const CounterRng& rng, std::uint64_t key,
                      std::uint64_t first_draw) const;
  const RadarParams& params() const { return params_; }
  int beams() const { return az_cells_ * el_cells_; }

 private:
  int doppler_cell(double doppler_mps) const;

  RadarParams params_;
  int range_cells_, az_cells_, el_cells_, doppler_cells_;
  double half_az_rad_, half_el_rad_, az_bin_rad_, el_bin_rad_;
  double snr_ref_linear_, threshold_relative_;
};

}  // namespace radar4d::sim
