// Planck's law integrated over the thermal camera's long-wave infrared band, 7.5–13.5 µm (the
// FLIR AX5's spectral range, radar-model.md "Cameras and the thermal proxy"): the band radiance
// a blackbody at T sends, and its inverse, the brightness temperature of a band radiance.
//
// The thermal proxy mixes emitted and reflected radiance (not temperatures) and inverts the
// sum, so it needs both directions fast: 150–450 K is tabulated once at 0.1 K steps and
// interpolated linearly (the curve is smooth enough that this is within 0.1 mK of the
// integral); outside the table both directions fall back to the integral itself.
#pragma once

namespace radar4d::sim {

inline constexpr double kLwirBandMin_m = 7.5e-6;
inline constexpr double kLwirBandMax_m = 13.5e-6;

// ∫ 2hc²/λ⁵ / (exp(hc/(λ k T)) − 1) dλ over the band, in W·m⁻²·sr⁻¹, by composite Simpson's rule
// (fine enough that its error is far below the table's). 0 for T ≤ 0.
double lwir_band_radiance_integral(double temperature_k);

// The same from the table (the integral outside 150–450 K). Strictly increasing in T.
double lwir_band_radiance(double temperature_k);

// The temperature whose band radiance is `radiance_w_m2_sr`: the exact inverse of
// lwir_band_radiance (linear within each table step; bisection on the integral outside the
// table). 0 for a radiance ≤ 0.
double lwir_brightness_temperature(double radiance_w_m2_sr);

}  // namespace radar4d::sim
