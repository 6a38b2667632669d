#include "sim/radar/particle_radar.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/random.hpp"
#include "core/rotation.hpp"

namespace radar4d::sim {

double two_way_attenuation_db(const std::vector<ParticleVolume>& volumes, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, double t_max_m) {
  double one_way_db = 0.0;
  for (const ParticleVolume& v : volumes) {
    const double alpha = particle_medium(v.type).radar_attenuation_db_per_km * v.density;
    if (!(alpha > 0.0)) continue;
    one_way_db += alpha * 1e-3 * path_inside_box(origin, direction, v.box_min_m, v.box_max_m, 0.0, t_max_m).length_m();
  }
  return 2.0 * one_way_db;
}

double volume_reflectivity_per_m(const ParticleVolume& volume, double wavelength_m) {
  const double z_m6_per_m3 =
      volume.density * std::pow(10.0, particle_medium(volume.type).reflectivity_dbz / 10.0) * 1e-18;
  const double pi5 = std::pow(std::numbers::pi, 5);
  return pi5 * kWaterDielectricFactor * z_m6_per_m3 / std::pow(wavelength_m, 4);
}

std::vector<BeamCentre> beam_centres(const RadarParams& params) {
  const double half_az = deg_to_rad(params.fov_az_deg / 2), half_el = deg_to_rad(params.fov_el_deg / 2);
  const double az_bin = deg_to_rad(params.az_bin_deg), el_bin = deg_to_rad(params.el_bin_deg);
  const int az_cells = params.az_cells(), el_cells = params.el_cells();
  std::vector<BeamCentre> beams;
  beams.reserve(static_cast<size_t>(az_cells) * el_cells);
  for (int e = 0; e < el_cells; ++e) {
    const double el = -half_el + (e + 0.5) * el_bin;
    if (el > half_el) continue;
    for (int a = 0; a < az_cells; ++a) {
      const double az = -half_az + (a + 0.5) * az_bin;
      if (az > half_az) continue;
      BeamCentre b;
      b.beam = static_cast<std::uint32_t>(e * az_cells + a);
      b.azimuth_rad = az;
      b.elevation_rad = el;
      b.direction = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      beams.push_back(b);
    }
  }
  return beams;
}

std::vector<KeyedPoint> volume_clutter(const RadarModel& model, const std::vector<ParticleVolume>& volumes,
                                       const Eigen::Isometry3d& world_from_radar,
                                       const Eigen::Vector3d& sensor_velocity_mps, const std::vector<BeamCentre>& beams,
                                       const std::vector<double>& clear_range_m, std::uint64_t seed,
                                       std::uint64_t frame, VolumeClutterStats* stats_out) {
  const RadarParams& p = model.params();
  struct Medium {
    double eta, alpha_db_per_m, spread;
    Eigen::Vector3d velocity;
  };
  std::vector<Medium> media;
  media.reserve(volumes.size());
  for (const ParticleVolume& v : volumes) {
    const ParticleMedium m = particle_medium(v.type);
    media.push_back({volume_reflectivity_per_m(v, p.wavelength_m()), m.radar_attenuation_db_per_km * v.density * 1e-3,
                     m.doppler_spread_mps, particle_velocity_mps(v)});
  }
  const CounterRng rng(seed, frame, RandomStream::kParticleClutter);
  const double threshold = p.threshold_linear();
  const double snr_ref = std::pow(10.0, p.snr_ref_db / 10.0);
  const double d_az = deg_to_rad(p.az_bin_deg), d_el = deg_to_rad(p.el_bin_deg);
  const int range_cells = p.range_cells();
  const Eigen::Vector3d origin = world_from_radar.translation();
  constexpr size_t kBeamsPerChunk = 64;  // fixed split: the result never depends on threads
  const size_t chunks = (beams.size() + kBeamsPerChunk - 1) / kBeamsPerChunk;
  std::vector<std::vector<KeyedPoint>> chunk_points(chunks);
  std::vector<size_t> chunk_cells(chunks, 0);

  tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& chunk_range) {
    std::vector<PathInterval> paths(volumes.size());
    for (size_t chunk = chunk_range.begin(); chunk != chunk_range.end(); ++chunk) {
      std::vector<KeyedPoint>& out = chunk_points[chunk];
      size_t& cells = chunk_cells[chunk];
      for (size_t k = chunk * kBeamsPerChunk; k < std::min(beams.size(), (chunk + 1) * kBeamsPerChunk); ++k) {
        const BeamCentre& beam = beams[k];
        const Eigen::Vector3d d = world_from_radar.linear() * beam.direction;
        const double t_clear = std::min(p.range_max_m, k < clear_range_m.size() ? clear_range_m[k] : p.range_max_m);
        // Range cells whose centre may lie inside a volume before the first surface.
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (size_t i = 0; i < volumes.size(); ++i) {
          paths[i] = path_inside_box(origin, d, volumes[i].box_min_m, volumes[i].box_max_m, 0.0, p.range_max_m);
          if (paths[i].length_m() > 0.0 && media[i].eta > 0.0) {
            lo = std::min(lo, paths[i].t_enter_m);
            hi = std::max(hi, std::min(paths[i].t_exit_m, t_clear));
          }
        }
        if (!(hi > lo)) continue;
        const int rc0 = std::max(0, static_cast<int>(std::ceil((lo - p.range_min_m) / p.range_bin_m - 0.5)));
        const int rc1 =
            std::min(range_cells - 1, static_cast<int>(std::floor((hi - p.range_min_m) / p.range_bin_m - 0.5)));
        for (int rc = rc0; rc <= rc1; ++rc) {
          const double r = p.range_min_m + (rc + 0.5) * p.range_bin_m;
          if (!(r < t_clear && r < p.range_max_m && r >= p.range_min_m)) continue;
          double eta = 0.0, one_way_db = 0.0, dominant_eta = -1.0;
          size_t dominant = 0;
          for (size_t i = 0; i < volumes.size(); ++i) {
            const PathInterval& path = paths[i];
            if (path.length_m() <= 0.0) continue;
            one_way_db += media[i].alpha_db_per_m * std::clamp(r - path.t_enter_m, 0.0, path.length_m());
            if (r >= path.t_enter_m && r <= path.t_exit_m) {
              eta += media[i].eta;
              if (media[i].eta > dominant_eta) {
                dominant_eta = media[i].eta;
                dominant = i;
              }
            }
          }
          if (!(eta > 0.0)) continue;
          ++cells;
          const double volume_m3 = r * r * std::cos(beam.elevation_rad) * d_az * d_el * p.range_bin_m;
          const double ratio = 10.0 / r;
          const double c = snr_ref * eta * volume_m3 * ratio * ratio * ratio * ratio *
                           std::exp(-0.2 * std::numbers::ln10 * one_way_db);
          const std::uint64_t key = model.cell_key(beam.beam, static_cast<std::uint64_t>(rc));
          if (!(rng.uniform(key, 0) < std::exp(-threshold / (1.0 + c)))) continue;
          // Noise plus clutter is exponential with mean 1 + C; above T it
          // is T + (1 + C)·Exp(1).
          const double snr_linear = threshold + (1.0 + c) * rng.exponential(key, 1);
          const Medium& m = media[dominant];
          double doppler = (m.velocity - sensor_velocity_mps).dot(d) + m.spread * rng.normal(key, 1);
          const RadarModel::Measurement measured =
              model.measure({r, beam.azimuth_rad, beam.elevation_rad, doppler}, snr_linear, rng, key, 2);
          out.push_back(
              {key, model.make_point(measured.range_m, measured.azimuth_rad, measured.elevation_rad, measured.doppler_mps,
                                     10.0 * std::log10(snr_linear),
                                     static_cast<std::uint16_t>(PointLabel::kClutter), 0)});
        }
      }
    }
  });

  std::vector<KeyedPoint> out;
  VolumeClutterStats stats;
  for (size_t c = 0; c < chunks; ++c) {
    out.insert(out.end(), chunk_points[c].begin(), chunk_points[c].end());
    stats.cells += chunk_cells[c];
  }
  stats.points = out.size();
  if (stats_out) *stats_out = stats;
  return out;
}

}  // namespace radar4d::sim
