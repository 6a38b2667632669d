// Counter-based randomness: every draw is a pure function of (run seed, frame, stream
// purpose, index, draw number), so outputs do not depend on thread count or order.
// The transforms (uniform, normal, exponential, Poisson) are written here rather than taken
// from <random>, whose distributions differ between standard libraries.
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>
#include <numbers>

namespace radar4d {

// What a draw is for. Each purpose has its own stream, so adding draws to one purpose never
// shifts the numbers of another. Values are part of the output contract: never renumber.
enum class RandomStream : std::uint64_t {
  kRayJitter = 1,
  kSpeckle = 2,
  kFalseAlarmCount = 3,
  kFalseAlarm = 4,
  kMeasurementNoise = 5,
  // The thermal detector's per-pixel offset and gain (drawn with frame 0: fixed over frames).
  kThermalFixedPattern = 6,
  // The thermal detector's temporal noise (NETD), per frame and pixel.
  kThermalTemporal = 7,
  // Particle volume clutter: detection, power, Doppler and noise per radar cell.
  kParticleClutter = 8,
  // The order sequences are dealt into dataset splits (drawn with frame 0).
  kDatasetSplit = 9,
  // Training: the order of an epoch's batches (drawn with the epoch as the frame).
  kTrainingBatchOrder = 10,
  // Training: the two flips of a sample (drawn with the epoch as the frame, the sample as index).
  kTrainingFlips = 11,
};

// The SplitMix64 finalizer (Steele, Lea, Flood 2014): a bijective 64-bit mixer with full
// avalanche, cheap enough to call per ray.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// FNV-1a (64-bit) of a text: a stable hash for names (sequence order, scene digests), the same
// on every platform and run.
constexpr std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

class CounterRng {
 public:
  constexpr CounterRng(std::uint64_t seed, std::uint64_t frame, RandomStream stream)
      : key_(mix64(mix64(mix64(seed) ^ frame) ^ static_cast<std::uint64_t>(stream))) {}

  constexpr std::uint64_t bits(std::uint64_t index, std::uint64_t draw = 0) const {
    return mix64(mix64(key_ ^ index) ^ draw);
  }

  // Uniform in the open interval (0, 1): safe for log().
  double uniform(std::uint64_t index, std::uint64_t draw = 0) const {
    return (static_cast<double>(bits(index, draw) >> 11) + 0.5) * 0x1.0p-53;
  }

  // Standard normal by Box–Muller from draws (2·draw, 2·draw + 1).
  double normal(std::uint64_t index, std::uint64_t draw = 0) const {
    const double u1 = uniform(index, 2 * draw);
    const double u2 = uniform(index, 2 * draw + 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

  // Exp(1), mean 1.
  double exponential(std::uint64_t index, std::uint64_t draw = 0) const {
    return -std::log(uniform(index, draw));
  }

  // Poisson(mean) by inversion for small means, normal approximation above 500 (where the
  // relative error of the approximation is far below the statistical spread).
  std::uint64_t poisson(double mean, std::uint64_t index) const {
    if (!(mean > 0.0)) return 0;
    if (mean > 500.0) {
      const double x = std::round(mean + std::sqrt(mean) * normal(index));
      return x < 0.0 ? 0 : static_cast<std::uint64_t>(x);
    }
    const double u = uniform(index);
    double p = std::exp(-mean);
    double cumulative = p;
    std::uint64_t k = 0;
    while (u > cumulative && k < 10000) {
      ++k;
      p *= mean / static_cast<double>(k);
      cumulative += p;
    }
    return k;
  }

 private:
  std::uint64_t key_;
};

}  // namespace radar4d
