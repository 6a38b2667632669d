#include "sim/camera/camera_images.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "core/thermal_display.hpp"
#include "sim/camera/label_camera.hpp"
#include "sim/camera/lwir_band.hpp"
#include "sim/camera/ray_batches.hpp"
#include "sim/particles/particle_media.hpp"

namespace radar4d::sim {
namespace {

// The centre ray of pixel `pixel` of a row-major image (one ray per pixel).
Ray pixel_index_ray(const PinholeIntrinsics& k, const Eigen::Isometry3d& world_from_optical, size_t pixel) {
  const size_t width = static_cast<size_t>(k.width_px);
  return pixel_centre_ray(k, world_from_optical, static_cast<int>(pixel % width), static_cast<int>(pixel / width));
}

constexpr size_t kRowBlock = 8;

// Linear RGB of the sky gradient's anchors.
constexpr std::array<float, 3> kHorizon = {0.62f, 0.70f, 0.80f};
constexpr std::array<float, 3> kZenith = {0.16f, 0.30f, 0.62f};
constexpr std::array<float, 3> kBelowHorizon = {0.20f, 0.19f, 0.18f};

std::array<float, 3> mix(const std::array<float, 3>& a, const std::array<float, 3>& b, float t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

void check_camera(const PinholeIntrinsics& k, const char* what) {
  if (k.width_px <= 0 || k.height_px <= 0 || !(k.fx_px > 0) || !(k.fy_px > 0)) {
    throw std::logic_error(std::string(what) + " needs a positive resolution and focal length, got " +
                           std::to_string(k.width_px) + "x" + std::to_string(k.height_px) + " px, fx " +
                           std::to_string(k.fx_px) + ", fy " + std::to_string(k.fy_px));
  }
}

// Runs body(v) for every image row in parallel; each row writes only its own pixels.
template <class Body>
void for_each_row(int height_px, Body body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, height_px, static_cast<int>(kRowBlock)),
                    [&](const tbb::blocked_range<int>& rows) {
                      for (int v = rows.begin(); v != rows.end(); ++v) body(v);
                    });
}

// A normalised Gaussian kernel of σ px, radius ⌈3σ⌉.
std::vector<double> gaussian_kernel(double sigma_px) {
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_px));
  std::vector<double> kernel(static_cast<size_t>(2 * radius + 1));
  double total = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    total += kernel[static_cast<size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma_px * sigma_px));
  }
  for (double& w : kernel) w /= total;
  return kernel;
}

// Separable Gaussian blur with replicated edges. Every output pixel sums its taps in a fixed
// order, so the result does not depend on how rows are shared among threads.
void blur(std::vector<double>& image, int width_px, int height_px, double sigma_px) {
  const std::vector<double> kernel = gaussian_kernel(sigma_px);
  const int radius = static_cast<int>(kernel.size() / 2);
  const auto w = static_cast<size_t>(width_px);
  std::vector<double> rows(image.size());
  for_each_row(height_px, [&](int v) {
    const double* in = image.data() + static_cast<size_t>(v) * w;
    double* out = rows.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < width_px; ++u) {
      double sum = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        sum += kernel[static_cast<size_t>(i + radius)] * in[std::clamp(u + i, 0, width_px - 1)];
      }
      out[u] = sum;
    }
  });
  for_each_row(height_px, [&](int v) {
    double* out = image.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < width_px; ++u) {
      double sum = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        const size_t row = static_cast<size_t>(std::clamp(v + i, 0, height_px - 1));
        sum += kernel[static_cast<size_t>(i + radius)] * rows[row * w + static_cast<size_t>(u)];
      }
      out[u] = sum;
    }
  });
}

// Two independent standard normals from the uniforms (index, 0) and (index, 1), by Box–Muller.
std::array<double, 2> normal_pair(const CounterRng& rng, std::uint64_t index) {
  const double radius = std::sqrt(-2.0 * std::log(rng.uniform(index, 0)));
  const double angle = 2.0 * std::numbers::pi * rng.uniform(index, 1);
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

// The detector's fixed pattern: per pixel T ↦ T_amb + gain·(T − T_amb) + offset.
struct FixedPattern {
  std::uint64_t seed = 0;
  size_t pixels = 0;
  double offset_sigma_k = 0, gain_sigma = 0;
  std::vector<double> offset_k, gain;
};

// The pattern is a pure function of (seed, pixel count, σs), and a run renders every frame of
// one camera with the same ones: the last pattern is kept, which saves a third of the thermal
// image's cost. The result is the same with or without the cache.
std::shared_ptr<const FixedPattern> fixed_pattern_for(std::uint64_t seed, size_t pixels,
                                                      const ThermalOptions& options) {
  static std::mutex mutex;
  static std::shared_ptr<const FixedPattern> last;
  const auto matches = [&](const FixedPattern& p) {
    return p.seed == seed && p.pixels == pixels && p.offset_sigma_k == options.fixed_offset_k &&
           p.gain_sigma == options.fixed_gain_fraction;
  };
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (last && matches(*last)) return last;
  }
  auto pattern = std::make_shared<FixedPattern>();
  pattern->seed = seed;
  pattern->pixels = pixels;
  pattern->offset_sigma_k = options.fixed_offset_k;
  pattern->gain_sigma = options.fixed_gain_fraction;
  pattern->offset_k.resize(pixels);
  pattern->gain.resize(pixels);
  const CounterRng rng(seed, 0, RandomStream::kThermalFixedPattern);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels, RayBatches::kRayBlock),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t pixel = range.begin(); pixel != range.end(); ++pixel) {
                        const std::array<double, 2> z = normal_pair(rng, pixel);
                        pattern->offset_k[pixel] = options.fixed_offset_k * z[0];
                        pattern->gain[pixel] = 1.0 + options.fixed_gain_fraction * z[1];
                      }
                    });
  const std::lock_guard<std::mutex> lock(mutex);
  last = pattern;
  return last;
}

double surface_temperature_k(const Material& material, double ambient_k) {
  return material.temperature_c ? *material.temperature_c + kZeroCelsiusK : ambient_k + material.ambient_offset_k;
}

// One particle volume's share of a pixel ray: where the ray enters it and its transmittance.
struct ParticleSegment {
  double t_enter_m = 0.0;
  double transmittance = 1.0;
  size_t volume = 0;
};

// The volumes `ray` crosses before `t_end_m` (its hit, +inf on a miss), nearest first (ties by
// scene order), with T = exp(−β·density·d); β from `extinction_per_m` of the volume's type.
// `segments` is the caller's scratch (reused per thread, so a pixel allocates nothing).
template <class Extinction>
void particle_segments(std::span<const ParticleVolume> particles, const Ray& ray, double t_end_m,
                       Extinction extinction_per_m, std::vector<ParticleSegment>& segments) {
  segments.clear();
  const Eigen::Vector3d origin = ray.origin_m.cast<double>(), direction = ray.direction.cast<double>();
  for (size_t i = 0; i < particles.size(); ++i) {
    const ParticleVolume& volume = particles[i];
    const PathInterval path = path_inside_box(origin, direction, volume.box_min_m, volume.box_max_m,
                                              static_cast<double>(ray.t_min_m), t_end_m);
    const double d = path.length_m();
    if (!(d > 0.0) || !(volume.density > 0.0)) continue;
    segments.push_back({path.t_enter_m, std::exp(-extinction_per_m(volume) * volume.density * d), i});
  }
  std::sort(segments.begin(), segments.end(), [](const ParticleSegment& a, const ParticleSegment& b) {
    return a.t_enter_m != b.t_enter_m ? a.t_enter_m < b.t_enter_m : a.volume < b.volume;
  });
}

}  // namespace

std::array<float, 3> sky_color(const Eigen::Vector3f& direction_world) {
  const float up = direction_world.z() / std::max(direction_world.norm(), 1e-30f);
  if (up >= 0.0f) return mix(kHorizon, kZenith, std::min(up, 1.0f));
  // Below the horizon the haze darkens quickly: by 12° down it is the below-horizon colour.
  return mix(kHorizon, kBelowHorizon, std::min(-5.0f * up, 1.0f));
}

std::uint8_t encode_srgb(float linear) {
  // Rounding 255·encode(c) to the nearest level is counting the levels whose lower half-way
  // point, decoded to linear, lies at or below c: 8 comparisons instead of a pow per channel.
  static const std::array<double, 255> half_way_linear = [] {
    std::array<double, 255> t{};
    for (size_t k = 0; k < t.size(); ++k) {
      const double encoded = (static_cast<double>(k) + 0.5) / 255.0;
      t[k] = encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
    }
    return t;
  }();
  const double c = linear;
  if (!(c > 0.0)) return 0;
  return static_cast<std::uint8_t>(std::upper_bound(half_way_linear.begin(), half_way_linear.end(), c) -
                                   half_way_linear.begin());
}

double apparent_temperature_k(double surface_k, double emissivity, double reflected_k) {
  return lwir_brightness_temperature(emissivity * lwir_band_radiance(surface_k) +
                                     (1.0 - emissivity) * lwir_band_radiance(reflected_k));
}

Rgb8Image render_color_image(const World& world, const CameraCalibration& camera,
                             const Eigen::Isometry3d& world_from_body, const ColorCameraOptions& options,
                             std::span<const ParticleVolume> particles) {
  const PinholeIntrinsics& k = camera.intrinsics;
  check_camera(k, "color camera");
  const Eigen::Isometry3d world_from_optical = world_from_body * camera.body_from_optical();
  Rgb8Image image(k.width_px, k.height_px);
  const size_t width = static_cast<size_t>(k.width_px);
  const size_t pixel_count = width * static_cast<size_t>(k.height_px);
  RayBatches batches;
  batches.cast(
      world, pixel_count, 1,
      [&](size_t pixel, size_t) { return pixel_index_ray(k, world_from_optical, pixel); },
      [&](size_t pixel, std::span<const Ray> ray, std::span<const RayHit> hit) {
        std::array<float, 3> color;
        if (hit[0].hit()) {
          const SurfacePoint surface = world.surface(hit[0]);
          const double facing = std::abs(static_cast<double>(hit[0].normal.dot(ray[0].direction)));
          const auto light = static_cast<float>(options.ambient_light + options.headlight * facing);
          color = {surface.color[0] * light, surface.color[1] * light, surface.color[2] * light};
        } else {
          color = sky_color(ray[0].direction);
        }
        // Particles: composite the volumes along ray[0] over `color`, farthest first.
        if (!particles.empty()) {
          thread_local std::vector<ParticleSegment> segments;
          particle_segments(
              particles, ray[0], static_cast<double>(hit[0].t_m),
              [](const ParticleVolume& v) { return particle_medium(v.type).visible_extinction_per_m; }, segments);
          for (auto s = segments.rbegin(); s != segments.rend(); ++s) {
            const std::array<float, 3> medium = particle_medium(particles[s->volume].type).color;
            const auto t = static_cast<float>(s->transmittance);
            for (int c = 0; c < 3; ++c) color[c] = t * color[c] + (1.0f - t) * medium[c];
          }
        }
        image.rgb[3 * pixel] = encode_srgb(color[0]);
        image.rgb[3 * pixel + 1] = encode_srgb(color[1]);
        image.rgb[3 * pixel + 2] = encode_srgb(color[2]);
      });
  return image;
}

TemperatureImage render_thermal_image(const World& world, const CameraCalibration& camera,
                                      const Eigen::Isometry3d& world_from_body, double ambient_c, std::uint64_t seed,
                                      std::uint64_t frame, const ThermalOptions& options,
                                      std::span<const ParticleVolume> particles) {
  const PinholeIntrinsics& k = camera.intrinsics;
  check_camera(k, "thermal camera");
  const Eigen::Isometry3d world_from_optical = world_from_body * camera.body_from_optical();
  const size_t width = static_cast<size_t>(k.width_px);
  const size_t pixel_count = width * static_cast<size_t>(k.height_px);
  const double ambient_k = ambient_c + kZeroCelsiusK;
  const double reflected_radiance = lwir_band_radiance(ambient_k);
  const double sky_radiance = lwir_band_radiance(ambient_k + options.sky_offset_k);
  // Each particle volume emits as a blackbody at ambient + its type's temperature offset.
  std::vector<double> medium_radiance;
  for (const ParticleVolume& volume : particles) {
    medium_radiance.push_back(lwir_band_radiance(ambient_k + particle_medium(volume.type).temperature_offset_k));
  }

  // Steps 1–3: the band radiance each pixel's ray brings back.
  std::vector<double> radiance(pixel_count);
  RayBatches batches;
  batches.cast(
      world, pixel_count, 1,
      [&](size_t pixel, size_t) { return pixel_index_ray(k, world_from_optical, pixel); },
      [&](size_t pixel, std::span<const Ray> ray, std::span<const RayHit> hit) {
        double l = sky_radiance;
        if (hit[0].hit()) {
          const Material& material = *world.surface(hit[0]).material;
          double emissivity = material.emissivity;
          if (options.rim_strength > 0) {
            const double cos_view = std::min(1.0, std::abs(static_cast<double>(hit[0].normal.dot(ray[0].direction))));
            const double grazing = (1.0 - cos_view) * (1.0 - cos_view);
            emissivity *= 1.0 - options.rim_strength * grazing * grazing;
          }
          l = emissivity * lwir_band_radiance(surface_temperature_k(material, ambient_k)) +
              (1.0 - emissivity) * reflected_radiance;
        }
        // Particles: composite the volumes' own emission B(T_medium) over `l`, farthest first.
        if (!particles.empty()) {
          thread_local std::vector<ParticleSegment> segments;
          particle_segments(
              particles, ray[0], static_cast<double>(hit[0].t_m),
              [](const ParticleVolume& v) { return particle_medium(v.type).thermal_extinction_per_m; }, segments);
          for (auto s = segments.rbegin(); s != segments.rend(); ++s) {
            const double medium = medium_radiance[s->volume];
            l = s->transmittance * l + (1.0 - s->transmittance) * medium;
          }
        }
        radiance[pixel] = l;
      });

  // Step 4: the optics.
  if (options.blur_sigma_px > 0) blur(radiance, k.width_px, k.height_px, options.blur_sigma_px);

  // Step 5: the detector. Box–Muller gives two independent normals per pair of uniforms: a
  // pixel's offset and gain share one pair, and two neighbouring pixels (2j, 2j + 1) share one
  // pair for their temporal noise, which halves the cost of the draws.
  const bool fixed = options.fixed_offset_k > 0 || options.fixed_gain_fraction > 0;
  const std::shared_ptr<const FixedPattern> pattern = fixed ? fixed_pattern_for(seed, pixel_count, options) : nullptr;
  const CounterRng temporal(seed, frame, RandomStream::kThermalTemporal);
  TemperatureImage image(k.width_px, k.height_px);
  for_each_row(k.height_px, [&](int v) {
    std::array<double, 2> temporal_pair{};
    size_t pair = std::numeric_limits<size_t>::max();
    for (size_t pixel = static_cast<size_t>(v) * width, end = pixel + width; pixel < end; ++pixel) {
      double t = lwir_brightness_temperature(radiance[pixel]);
      if (pattern) t = ambient_k + pattern->gain[pixel] * (t - ambient_k) + pattern->offset_k[pixel];
      if (options.netd_k > 0) {
        if (pixel / 2 != pair) temporal_pair = normal_pair(temporal, pair = pixel / 2);
        t += options.netd_k * temporal_pair[pixel % 2];
      }
      image.kelvin[pixel] = static_cast<float>(t);
    }
  });
  return image;
}

}  // namespace radar4d::sim
