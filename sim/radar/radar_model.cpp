#include "sim/radar/radar_model.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/random.hpp"
#include "core/rotation.hpp"

namespace radar4d::sim {
namespace {

constexpr int kBeamsPerChunk = 32;  // fixed work split: the result never depends on threads

struct PointWithKey {
  std::uint64_t cell_key;  // beam · range_cells + range_cell: output order
  std::uint64_t sequence;  // tie-break: targets before false alarms
  RadarPoint point;
};

RadarPoint form_point(double range_m, double az_rad, double el_rad, double doppler_mps, double snr_db,
                      const RadarParams& params, std::uint16_t label, std::uint16_t instance) {
  RadarPoint p;
  const double c = std::cos(el_rad);
  p.x_m = static_cast<float>(range_m * c * std::cos(az_rad));
  p.y_m = static_cast<float>(range_m * c * std::sin(az_rad));
  p.z_m = static_cast<float>(range_m * std::sin(el_rad));
  p.range_m = static_cast<float>(range_m);
  p.azimuth_rad = static_cast<float>(az_rad);
  p.elevation_rad = static_cast<float>(el_rad);
  p.doppler_mps = static_cast<float>(doppler_mps);
  p.power_db = static_cast<float>(snr_db + params.power_offset_db);
  // RCS from the link budget, as the Hugin's driver publishes none: σ = SNR − SNR_ref + 40·log10(R/10 m).
  p.rcs_dbsm = static_cast<float>(snr_db - params.snr_ref_db + 40.0 * std::log10(range_m / 10.0));
  p.label = label;
  p.instance = instance;
  return p;
}

}  // namespace

RadarModel::RadarModel(const RadarParams& params)
    : params_(params),
      range_cells_(params.range_cells()),
      az_cells_(params.az_cells()),
      el_cells_(params.el_cells()),
      doppler_cells_(params.doppler_cells()),
      half_az_rad_(deg_to_rad(params.fov_az_deg / 2)),
      half_el_rad_(deg_to_rad(params.fov_el_deg / 2)),
      az_bin_rad_(deg_to_rad(params.az_bin_deg)),
      el_bin_rad_(deg_to_rad(params.el_bin_deg)),
      snr_ref_linear_(std::pow(10.0, params.snr_ref_db / 10.0)),
      threshold_relative_(params.threshold_linear() / snr_ref_linear_) {}

double RadarModel::backscatter_m2(const Material& m, double range_m, double solid_angle_sr, double cos_incidence) {
  const double cos_t = std::clamp(cos_incidence, 0.0, 1.0);
  const double cos_2t = std::abs(2.0 * cos_t * cos_t - 1.0);
  const double lobe = (1.0 - m.specular_fraction) * cos_t + m.specular_fraction * std::pow(cos_2t, m.specular_exponent);
  return 4.0 * m.reflectivity * range_m * range_m * solid_angle_sr * lobe;
}

int RadarModel::doppler_cell(double doppler_mps) const {
  return std::clamp(static_cast<int>(std::floor((doppler_mps + params_.doppler_max_mps) / params_.doppler_bin_mps)), 0,
                    doppler_cells_ - 1);
}

std::uint64_t RadarModel::cell_key(std::uint64_t beam, std::uint64_t range_cell) const {
  return beam * static_cast<std::uint64_t>(range_cells_) + range_cell;
}

RadarModel::Measurement RadarModel::measure(Measurement truth, double snr_linear, const CounterRng& rng,
                                            std::uint64_t key, std::uint64_t first_draw) const {
  Measurement m = truth;
  if (params_.measurement_noise) {
    const double scale = 1.0 / std::sqrt(2.0 * snr_linear);
    m.range_m += rng.normal(key, first_draw) * std::max(params_.range_noise_floor_m, params_.range_bin_m * scale);
    m.azimuth_rad += rng.normal(key, first_draw + 1) *
                     deg_to_rad(std::max(params_.az_noise_floor_deg, params_.az_resolution_deg * scale));
    m.elevation_rad += rng.normal(key, first_draw + 2) *
                       deg_to_rad(std::max(params_.el_noise_floor_deg, params_.el_resolution_deg * scale));
    m.doppler_mps += rng.normal(key, first_draw + 3) * std::max(params_.doppler_noise_floor_mps, params_.doppler_bin_mps * scale);
  }
  m.range_m = std::clamp(m.range_m, params_.range_min_m, params_.range_max_m);
  m.azimuth_rad = std::clamp(m.azimuth_rad, -half_az_rad_, half_az_rad_);
  m.elevation_rad = std::clamp(m.elevation_rad, -half_el_rad_, half_el_rad_);
  m.doppler_mps = wrap_doppler(m.doppler_mps);
  return m;
}

double RadarModel::wrap_doppler(double doppler_mps) const {
  const double span = 2.0 * params_.doppler_max_mps;
  double wrapped = doppler_mps - span * std::floor((doppler_mps + params_.doppler_max_mps) / span);
  if (wrapped >= params_.doppler_max_mps) wrapped -= span;  // rounding at the upper edge
  return wrapped;
}

std::optional<Echo> RadarModel::echo(const Eigen::Vector3f& direction, float azimuth_rad, float elevation_rad,
                                     float solid_angle_sr, double range_m, double cos_incidence,
                                     const Material& material, double radial_velocity_mps, std::uint16_t label,
                                     std::uint16_t instance, double attenuation_db) const {
  if (!(range_m >= params_.range_min_m && range_m < params_.range_max_m)) return std::nullopt;
  const double sigma = backscatter_m2(material, range_m, solid_angle_sr, cos_incidence);
  const double r_ratio = 10.0 / range_m;
  double power = sigma * r_ratio * r_ratio * r_ratio * r_ratio;
  if (attenuation_db != 0.0) power *= std::pow(10.0, -attenuation_db / 10.0);
  if (!(power > 0.0)) return std::nullopt;
  Echo e;
  const int az_cell = std::clamp(static_cast<int>(std::floor((azimuth_rad + half_az_rad_) / az_bin_rad_)), 0, az_cells_ - 1);
  const int el_cell = std::clamp(static_cast<int>(std::floor((elevation_rad + half_el_rad_) / el_bin_rad_)), 0, el_cells_ - 1);
  e.beam = static_cast<std::uint32_t>(el_cell * az_cells_ + az_cell);
  e.range_cell = static_cast<std::uint32_t>(
      std::clamp(static_cast<int>(std::floor((range_m - params_.range_min_m) / params_.range_bin_m)), 0, range_cells_ - 1));
  e.range_m = static_cast<float>(range_m);
  e.direction = direction;
  e.doppler_mps = static_cast<float>(wrap_doppler(radial_velocity_mps));
  e.power = static_cast<float>(power);
  e.label = label;
  e.instance = instance;
  return e;
}

RadarPoint RadarModel::make_point(double range_m, double azimuth_rad, double elevation_rad, double doppler_mps,
                                  double snr_db, std::uint16_t label, std::uint16_t instance) const {
  return form_point(range_m, azimuth_rad, elevation_rad, doppler_mps, snr_db, params_, label, instance);
}

std::vector<RadarPoint> RadarModel::detect(const std::vector<Echo>& echoes, std::uint64_t seed, std::uint64_t frame,
                                           DetectionStats* stats_out, const std::vector<KeyedPoint>& extra) const {
  const CounterRng speckle(seed, frame, RandomStream::kSpeckle);
  const CounterRng noise(seed, frame, RandomStream::kMeasurementNoise);
  const int beams = az_cells_ * el_cells_;

  // Counting sort by beam; stable, so each beam keeps ray order.
  std::vector<std::uint32_t> begin(static_cast<size_t>(beams) + 1, 0);
  for (const Echo& e : echoes) ++begin[e.beam + 1];
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<std::uint32_t> order(echoes.size());
  {
    std::vector<std::uint32_t> cursor(begin.begin(), begin.end() - 1);
    for (std::uint32_t i = 0; i < echoes.size(); ++i) order[cursor[echoes[i].beam]++] = i;
  }

  const int chunks = (beams + kBeamsPerChunk - 1) / kBeamsPerChunk;
  std::vector<std::vector<PointWithKey>> chunk_points(static_cast<size_t>(chunks));
  std::vector<DetectionStats> chunk_stats(static_cast<size_t>(chunks));

  tbb::parallel_for(tbb::blocked_range<int>(0, chunks, 1), [&](const tbb::blocked_range<int>& range) {
    struct Cell {
      std::uint32_t range_cell, first, last;  // echoes [first, last) of the beam's sorted list
      double power;                           // after speckle
    };
    std::vector<std::uint32_t> beam_echoes;
    std::vector<Cell> cells;
    std::vector<std::pair<int, double>> doppler_bins;
    std::vector<std::pair<std::uint32_t, double>> owners;
    for (int chunk = range.begin(); chunk != range.end(); ++chunk) {
      auto& out = chunk_points[static_cast<size_t>(chunk)];
      auto& st = chunk_stats[static_cast<size_t>(chunk)];
      const int beam_end = std::min(beams, (chunk + 1) * kBeamsPerChunk);
      for (int beam = chunk * kBeamsPerChunk; beam < beam_end; ++beam) {
        const std::uint32_t b0 = begin[static_cast<size_t>(beam)];
        const std::uint32_t b1 = begin[static_cast<size_t>(beam) + 1];
        if (b0 == b1) continue;
        beam_echoes.assign(order.begin() + b0, order.begin() + b1);
        std::stable_sort(beam_echoes.begin(), beam_echoes.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return echoes[a].range_cell < echoes[b].range_cell; });
        st.echoes += beam_echoes.size();

        cells.clear();
        for (std::uint32_t i = 0; i < beam_echoes.size();) {
          const std::uint32_t rc = echoes[beam_echoes[i]].range_cell;
          Cell cell{rc, i, i, 0.0};
          while (cell.last < beam_echoes.size() && echoes[beam_echoes[cell.last]].range_cell == rc) {
            cell.power += echoes[beam_echoes[cell.last]].power;
            ++cell.last;
          }
          const std::uint64_t key = cell_key(beam, rc);
          if (params_.speckle) cell.power *= speckle.exponential(key);
          cells.push_back(cell);
          i = cell.last;
        }
        st.cells += cells.size();

        for (size_t k = 0; k < cells.size(); ++k) {
          const Cell& cell = cells[k];
          if (!(cell.power >= threshold_relative_)) continue;
          ++st.detected_cells;
          // A peak of the beam's range profile: above the nearer neighbour, not below the farther.
          const double left = (k > 0 && cells[k - 1].range_cell + 1 == cell.range_cell) ? cells[k - 1].power : 0.0;
          const double right = (k + 1 < cells.size() && cells[k + 1].range_cell == cell.range_cell + 1) ? cells[k + 1].power : 0.0;
          if (!(cell.power > left && cell.power >= right)) continue;

          // Power-weighted centroid of the cell's echoes; dominant Doppler bin; dominant owner.
          double weight = 0.0, range_sum = 0.0;
          Eigen::Vector3d direction_sum = Eigen::Vector3d::Zero();
          doppler_bins.clear();
          owners.clear();
          for (std::uint32_t i = cell.first; i < cell.last; ++i) {
            const Echo& e = echoes[beam_echoes[i]];
            weight += e.power;
            range_sum += e.power * e.range_m;
            direction_sum += e.power * e.direction.cast<double>();
            const int bin = doppler_cell(e.doppler_mps);
            doppler_bins.emplace_back(bin, e.power);
            const std::uint32_t owner = (static_cast<std::uint32_t>(e.label) << 16) | e.instance;
            auto found = std::find_if(owners.begin(), owners.end(), [&](const auto& o) { return o.first == owner; });
            if (found == owners.end()) owners.emplace_back(owner, e.power);
            else found->second += e.power;
          }
          std::sort(doppler_bins.begin(), doppler_bins.end());
          int best_bin = doppler_bins.front().first;
          double best_power = -1.0;
          for (size_t i = 0; i < doppler_bins.size();) {
            size_t j = i;
            double sum = 0.0;
            while (j < doppler_bins.size() && doppler_bins[j].first == doppler_bins[i].first) sum += doppler_bins[j++].second;
            if (sum > best_power) {
              best_power = sum;
              best_bin = doppler_bins[i].first;
            }
            i = j;
          }
          double doppler_weight = 0.0, doppler_sum = 0.0;
          for (std::uint32_t i = cell.first; i < cell.last; ++i) {
            const Echo& e = echoes[beam_echoes[i]];
            const int bin = doppler_cell(e.doppler_mps);
            if (bin != best_bin) continue;
            doppler_weight += e.power;
            doppler_sum += e.power * e.doppler_mps;
          }
          std::uint32_t owner = owners.front().first;
          double owner_power = owners.front().second;
          for (const auto& o : owners) {
            if (o.second > owner_power) {
              owner = o.first;
              owner_power = o.second;
            }
          }

          const double snr_linear = cell.power * snr_ref_linear_;
          const double snr_db = 10.0 * std::log10(snr_linear);
          double range_m = range_sum / weight;
          const Eigen::Vector3d d = direction_sum.normalized();
          double az = std::atan2(d.y(), d.x());
          double el = std::asin(std::clamp(d.z(), -1.0, 1.0));
          double doppler = doppler_sum / doppler_weight;
          const std::uint64_t key = cell_key(beam, cell.range_cell);
          const Measurement measured = measure({range_m, az, el, doppler}, snr_linear, noise, key, 0);
          range_m = measured.range_m;
          az = measured.azimuth_rad;
          el = measured.elevation_rad;
          doppler = measured.doppler_mps;
          out.push_back({key, 0,
                         form_point(range_m, az, el, doppler, snr_db, params_, static_cast<std::uint16_t>(owner >> 16),
                                    static_cast<std::uint16_t>(owner & 0xFFFF))});
          ++st.peaks;
        }
      }
    }
  });

  DetectionStats stats;
  std::vector<PointWithKey> points;
  for (size_t c = 0; c < chunk_points.size(); ++c) {
    points.insert(points.end(), chunk_points[c].begin(), chunk_points[c].end());
    stats.echoes += chunk_stats[c].echoes;
    stats.cells += chunk_stats[c].cells;
    stats.detected_cells += chunk_stats[c].detected_cells;
    stats.peaks += chunk_stats[c].peaks;
  }

  if (params_.false_alarms) {
    // Thermal noise crosses the threshold in each range–azimuth–elevation–Doppler cell with
    // P_fa = exp(−T); the count over the whole grid is Poisson. Given a crossing, the noise
    // power is T + Exp(1) (the exponential distribution is memoryless).
    const CounterRng count_rng(seed, frame, RandomStream::kFalseAlarmCount);
    const CounterRng alarm(seed, frame, RandomStream::kFalseAlarm);
    const double cells3 = static_cast<double>(range_cells_) * az_cells_ * el_cells_;
    const double mean = params_.false_alarm_probability() * cells3 * doppler_cells_;
    const std::uint64_t count = count_rng.poisson(mean, 0);
    const double threshold = params_.threshold_linear();
    for (std::uint64_t k = 0; k < count; ++k) {
      const auto rc = static_cast<std::uint64_t>(std::min<double>(range_cells_ - 1, std::floor(alarm.uniform(k, 0) * range_cells_)));
      const auto ac = static_cast<std::uint64_t>(std::min<double>(az_cells_ - 1, std::floor(alarm.uniform(k, 1) * az_cells_)));
      const auto ec = static_cast<std::uint64_t>(std::min<double>(el_cells_ - 1, std::floor(alarm.uniform(k, 2) * el_cells_)));
      const double range_m = std::min(params_.range_max_m, params_.range_min_m + (rc + alarm.uniform(k, 3)) * params_.range_bin_m);
      const double az = std::min(half_az_rad_, -half_az_rad_ + (ac + alarm.uniform(k, 4)) * az_bin_rad_);
      const double el = std::min(half_el_rad_, -half_el_rad_ + (ec + alarm.uniform(k, 5)) * el_bin_rad_);
      const double doppler = -params_.doppler_max_mps + alarm.uniform(k, 6) * 2.0 * params_.doppler_max_mps;
      const double snr_db = 10.0 * std::log10(threshold + alarm.exponential(k, 7));
      const std::uint64_t key = cell_key(ec * static_cast<std::uint64_t>(az_cells_) + ac, rc);
      points.push_back({key, 1 + k, form_point(range_m, az, el, wrap_doppler(doppler), snr_db, params_, 0, 0)});
    }
    stats.false_alarms = count;
  }

  // Particle clutter: after targets and false alarms in a shared cell.
  for (size_t k = 0; k < extra.size(); ++k) {
    points.push_back({extra[k].cell_key, (std::uint64_t{1} << 40) + k, extra[k].point});
  }
  stats.clutter = extra.size();

  if (points.size() > static_cast<size_t>(params_.max_points)) {
    // Keep the highest SNR; ties broken by cell and sequence so the cut is deterministic.
    std::nth_element(points.begin(), points.begin() + params_.max_points, points.end(),
                     [](const PointWithKey& a, const PointWithKey& b) {
                       if (a.point.power_db != b.point.power_db) return a.point.power_db > b.point.power_db;
                       if (a.cell_key != b.cell_key) return a.cell_key < b.cell_key;
                       return a.sequence < b.sequence;
                     });
    stats.dropped = points.size() - static_cast<size_t>(params_.max_points);
    points.resize(static_cast<size_t>(params_.max_points));
  }
  std::sort(points.begin(), points.end(), [](const PointWithKey& a, const PointWithKey& b) {
    if (a.cell_key != b.cell_key) return a.cell_key < b.cell_key;
    return a.sequence < b.sequence;
  });

  std::vector<RadarPoint> result;
  result.reserve(points.size());
  for (const auto& p : points) result.push_back(p.point);
  if (stats_out) *stats_out = stats;
  return result;
}

}  // namespace radar4d::sim
