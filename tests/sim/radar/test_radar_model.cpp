// The radar model's statistics, on synthetic echoes: speckle is Exp(1), false alarms follow
// the threshold's P_fa, measurement noise has the spec's floors, Doppler wraps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rotation.hpp"
#include "sim/radar/radar_model.hpp"

namespace radar4d::sim {
namespace {

Echo single_echo(const RadarModel& model, double range_m, double power_relative) {
  const Material metal{"metal", 1.0, 0.0, 1.0, {}, 0.0, 0.1};
  auto e = model.echo(Eigen::Vector3f::UnitX(), 0.0f, 0.0f, 1e-4f, range_m, 1.0, metal, 0.0, 0, 0);
  EXPECT_TRUE(e.has_value());
  e->power = static_cast<float>(power_relative);
  return *e;
}

TEST(RadarModel, BackscatterIsDiffusePlusSpecular) {
  const Material m{"m", 0.2, 0.3, 20, {}, 0, 0.9};
  // Normal incidence: 4ρR²dΩ·[(1 − k_s) + k_s].
  EXPECT_NEAR(RadarModel::backscatter_m2(m, 10, 1e-4, 1.0), 4 * 0.2 * 100 * 1e-4, 1e-12);
  // 60°: cos θ = 0.5, |cos 2θ| = 0.5.
  EXPECT_NEAR(RadarModel::backscatter_m2(m, 10, 1e-4, 0.5), 4 * 0.2 * 100 * 1e-4 * (0.7 * 0.5 + 0.3 * std::pow(0.5, 20)), 1e-12);
  EXPECT_EQ(RadarModel::backscatter_m2(m, 10, 1e-4, 0.0), 4 * 0.2 * 100 * 1e-4 * 0.3);  // grazing: |cos 2θ| = 1
}

TEST(RadarModel, WrapsDopplerIntoTheUnambiguousInterval) {
  const RadarModel model(RadarParams{});
  EXPECT_DOUBLE_EQ(model.wrap_doppler(-2.0), -2.0);
  EXPECT_NEAR(model.wrap_doppler(-25.0), 15.0, 1e-12);
  EXPECT_NEAR(model.wrap_doppler(25.0), -15.0, 1e-12);
  EXPECT_NEAR(model.wrap_doppler(20.0), -20.0, 1e-12);
  EXPECT_NEAR(model.wrap_doppler(-20.0), -20.0, 1e-12);
  EXPECT_NEAR(model.wrap_doppler(61.0), -19.0, 1e-12);
}

TEST(RadarModel, SpeckleIsExponentialWithMeanOne) {
  RadarParams params;
  params.false_alarms = false;
  params.measurement_noise = false;
  const RadarModel model(params);
  const double relative = 1000.0 * params.threshold_linear() / std::pow(10.0, params.snr_ref_db / 10);
  const std::vector<Echo> echoes = {single_echo(model, 10.05, relative)};
  const int frames = 4000;
  double sum = 0, sum_sq = 0;
  int below_median = 0;
  for (int f = 0; f < frames; ++f) {
    const auto points = model.detect(echoes, 3, static_cast<std::uint64_t>(f));
    if (points.empty()) continue;  // faded below the threshold (probability 0.1 %)
    const double ratio = std::pow(10.0, (points[0].power_db - params.snr_ref_db) / 10.0) / relative;
    sum += ratio;
    sum_sq += ratio * ratio;
    if (ratio < std::numbers::ln2) ++below_median;
  }
  const double mean = sum / frames;
  EXPECT_NEAR(mean, 1.0, 0.06);
  EXPECT_NEAR(sum_sq / frames - mean * mean, 1.0, 0.15);  // Exp(1) has variance 1
  EXPECT_NEAR(below_median / static_cast<double>(frames), 0.5, 0.03);
}

TEST(RadarModel, FalseAlarmsFollowTheThresholdsProbability) {
  RadarParams params;
  params.threshold_db = 12.0;  // P_fa = exp(−15.85) ≈ 1.3e-7: a few alarms per frame
  const RadarModel model(params);
  const double cells = static_cast<double>(params.range_cells()) * params.az_cells() * params.el_cells() * params.doppler_cells();
  const double expected = std::exp(-params.threshold_linear()) * cells;
  const int frames = 1000;
  double total = 0;
  for (int f = 0; f < frames; ++f) {
    const auto points = model.detect({}, 5, static_cast<std::uint64_t>(f));
    for (const auto& p : points) {
      EXPECT_GE(p.power_db, params.threshold_db);
      EXPECT_EQ(p.label, 0);
    }
    total += static_cast<double>(points.size());
  }
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(total / frames, expected, 5 * std::sqrt(expected / frames));
}

TEST(RadarModel, MeasurementNoiseHasTheSpecFloors) {
  RadarParams params;
  params.false_alarms = false;
  params.speckle = false;
  const RadarModel model(params);
  // A strong echo: SNR 60 dB, so every σ sits on its floor.
  const double relative = std::pow(10.0, (60.0 - params.snr_ref_db) / 10.0);
  const std::vector<Echo> echoes = {single_echo(model, 10.05, relative)};
  const int frames = 3000;
  double r = 0, r2 = 0, az2 = 0, el2 = 0, d2 = 0;
  for (int f = 0; f < frames; ++f) {
    const auto points = model.detect(echoes, 9, static_cast<std::uint64_t>(f));
    ASSERT_EQ(points.size(), 1u);
    const double dr = points[0].range_m - 10.05;
    r += dr;
    r2 += dr * dr;
    az2 += points[0].azimuth_rad * points[0].azimuth_rad;
    el2 += points[0].elevation_rad * points[0].elevation_rad;
    d2 += points[0].doppler_mps * points[0].doppler_mps;
  }
  EXPECT_NEAR(r / frames, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(r2 / frames), 0.02, 0.002);
  EXPECT_NEAR(std::sqrt(az2 / frames), deg_to_rad(0.1), deg_to_rad(0.01));
  EXPECT_NEAR(std::sqrt(el2 / frames), deg_to_rad(0.2), deg_to_rad(0.02));
  EXPECT_NEAR(std::sqrt(d2 / frames), 0.02, 0.002);
}

TEST(RadarModel, NoiseGrowsAtLowSnr) {
  RadarParams params;
  params.false_alarms = false;
  params.speckle = false;
  const RadarModel model(params);
  // SNR 16 dB: σ_el = 2.0° / √(2·39.8) = 0.224°, above the 0.2° floor.
  const double relative = std::pow(10.0, (16.0 - params.snr_ref_db) / 10.0);
  const std::vector<Echo> echoes = {single_echo(model, 10.05, relative)};
  double el2 = 0;
  const int frames = 4000;
  for (int f = 0; f < frames; ++f) {
    const auto points = model.detect(echoes, 2, static_cast<std::uint64_t>(f));
    ASSERT_EQ(points.size(), 1u);
    el2 += points[0].elevation_rad * points[0].elevation_rad;
  }
  EXPECT_NEAR(rad_to_deg(std::sqrt(el2 / frames)), 2.0 / std::sqrt(2 * std::pow(10.0, 1.6)), 0.012);
}

TEST(RadarModel, OnePointPerRangePeakOfABeam) {
  RadarParams params;
  params.false_alarms = false;
  params.speckle = false;
  params.measurement_noise = false;
  const RadarModel model(params);
  const double strong = 1.0;  // 45 dB
  // Three adjacent cells 10.05, 10.15, 10.25 m rising then falling, and a separate one at 20 m.
  std::vector<Echo> echoes = {single_echo(model, 10.05, strong * 0.5), single_echo(model, 10.15, strong),
                              single_echo(model, 10.25, strong * 0.25), single_echo(model, 20.05, strong * 0.1)};
  const auto points = model.detect(echoes, 1, 0);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].range_m, 10.15, 1e-5);
  EXPECT_NEAR(points[0].power_db, 45.0, 1e-4);
  EXPECT_NEAR(points[1].range_m, 20.05, 1e-5);
  EXPECT_NEAR(points[1].power_db, 35.0, 1e-4);
  EXPECT_NEAR(points[1].rcs_dbsm, -10.0 + 40 * std::log10(2.005), 1e-3);
}

TEST(RadarModel, DominantDopplerAndOwnerOfACell) {
  RadarParams params;
  params.false_alarms = false;
  params.speckle = false;
  params.measurement_noise = false;
  const RadarModel model(params);
  const Material m{"m", 1.0, 0.0, 1.0, {}, 0.0, 0.1};
  std::vector<Echo> echoes;
  auto add = [&](double doppler, double power, std::uint16_t label, std::uint16_t instance) {
    auto e = model.echo(Eigen::Vector3f::UnitX(), 0.0f, 0.0f, 1e-4f, 10.05, 1.0, m, doppler, label, instance);
    e->power = static_cast<float>(power);
    echoes.push_back(*e);
  };
  add(0.0, 0.3, 0, 0);    // static background, the largest single echo
  add(-1.52, 0.2, 1, 2);  // a person's limb pair in one Doppler bin: together the strongest
  add(-1.57, 0.2, 1, 2);
  const auto points = model.detect(echoes, 1, 0);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].doppler_mps, -1.545, 1e-4);
  EXPECT_EQ(points[0].label, 1);
  EXPECT_EQ(points[0].instance, 2);
}

}  // namespace
}  // namespace radar4d::sim
