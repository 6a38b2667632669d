#include "sim/camera/lwir_band.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace radar4d::sim {
namespace {

// CODATA 2018 exact values.
constexpr double kPlanck_Js = 6.62607015e-34;
constexpr double kLightSpeed_mps = 299792458.0;
constexpr double kBoltzmann_JpK = 1.380649e-23;

// Simpson intervals over the 6 µm band: 0.025 µm steps. Simpson's error falls as h⁴; at this
// step it is below 1e-9 relative for 150–450 K.
constexpr int kSimpsonIntervals = 240;

constexpr double kTableMin_k = 150.0;
constexpr double kTableMax_k = 450.0;
constexpr double kTableStep_k = 0.1;
constexpr int kTableSteps = 3000;  // (max − min) / step

// Upper limit of the bisection outside the table: far above anything a scene holds (1500 °C).
constexpr double kHottest_k = 10000.0;

double spectral_radiance(double wavelength_m, double temperature_k) {
  const double c1 = 2.0 * kPlanck_Js * kLightSpeed_mps * kLightSpeed_mps;
  const double c2 = kPlanck_Js * kLightSpeed_mps / kBoltzmann_JpK;
  const double l5 = std::pow(wavelength_m, 5);
  // expm1 keeps the small-exponent end (very hot bodies) accurate.
  return c1 / (l5 * std::expm1(c2 / (wavelength_m * temperature_k)));
}

class Table {
 public:
  Table() : radiance_(kTableSteps + 1) {
    for (int i = 0; i <= kTableSteps; ++i) radiance_[static_cast<size_t>(i)] = lwir_band_radiance_integral(kelvin(i));
  }

  double radiance(double temperature_k) const {
    const double x = (temperature_k - kTableMin_k) / kTableStep_k;
    const auto i = static_cast<size_t>(std::min(static_cast<int>(x), kTableSteps - 1));
    const double f = x - static_cast<double>(i);
    return radiance_[i] + f * (radiance_[i + 1] - radiance_[i]);
  }

  double temperature(double radiance_w_m2_sr) const {
    // The step whose radiance interval holds the value: radiance_[i] ≤ L < radiance_[i + 1].
    const auto above = std::upper_bound(radiance_.begin(), radiance_.end(), radiance_w_m2_sr);
    const int i = std::clamp(static_cast<int>(above - radiance_.begin()) - 1, 0, kTableSteps - 1);
    const double lo = radiance_[static_cast<size_t>(i)], hi = radiance_[static_cast<size_t>(i) + 1];
    return kelvin(i) + kTableStep_k * (radiance_w_m2_sr - lo) / (hi - lo);
  }

  double min_radiance() const { return radiance_.front(); }
  double max_radiance() const { return radiance_.back(); }

 private:
  static double kelvin(int i) { return kTableMin_k + kTableStep_k * i; }
  std::vector<double> radiance_;
};

const Table& table() {
  static const Table instance;
  return instance;
}

}  // namespace

double lwir_band_radiance_integral(double temperature_k) {
  if (!(temperature_k > 0.0)) return 0.0;
  const double h = (kLwirBandMax_m - kLwirBandMin_m) / kSimpsonIntervals;
  double sum = spectral_radiance(kLwirBandMin_m, temperature_k) + spectral_radiance(kLwirBandMax_m, temperature_k);
  for (int i = 1; i < kSimpsonIntervals; ++i) {
    sum += (i % 2 ? 4.0 : 2.0) * spectral_radiance(kLwirBandMin_m + i * h, temperature_k);
  }
  return sum * h / 3.0;
}

double lwir_band_radiance(double temperature_k) {
  if (temperature_k >= kTableMin_k && temperature_k <= kTableMax_k) return table().radiance(temperature_k);
  return lwir_band_radiance_integral(temperature_k);
}

double lwir_brightness_temperature(double radiance_w_m2_sr) {
  if (!(radiance_w_m2_sr > 0.0)) return 0.0;
  const Table& t = table();
  if (radiance_w_m2_sr >= t.min_radiance() && radiance_w_m2_sr <= t.max_radiance()) {
    return t.temperature(radiance_w_m2_sr);
  }
  // Outside the table: bisect the integral on the side the radiance lies (it is increasing).
  double lo = radiance_w_m2_sr < t.min_radiance() ? 0.0 : kTableMax_k;
  double hi = radiance_w_m2_sr < t.min_radiance() ? kTableMin_k : kHottest_k;
  for (int i = 0; i < 60 && hi - lo > 1e-7; ++i) {
    const double mid = 0.5 * (lo + hi);
    (lwir_band_radiance_integral(mid) < radiance_w_m2_sr ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace radar4d::sim
