// Airborne particles as the sensors see them (radar-model.md, "Particles"): the per-type
// constants of the spec's table, scaled linearly by a volume's density, and the path length of
// a ray inside an axis-aligned particle box. The radar (attenuation, volume clutter) and the
// cameras (transmittance toward the medium) both start from here.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sim/scene/scene.hpp"

namespace radar4d::sim {

// One particle type at density 1 (radar-model.md's table).
struct ParticleMedium {
  double reflectivity_dbz = 0.0;           // radar reflectivity Z, 10·log10(mm⁶/m³)
  double radar_attenuation_db_per_km = 0;  // one way
  double doppler_spread_mps = 0.0;         // 1σ spread of the clutter's radial velocity
  // Mean motion of the particles when the scene gives none (fall speed for mist and rain).
  Eigen::Vector3d default_velocity_mps = Eigen::Vector3d::Zero();
  double visible_extinction_per_m = 0.0;   // β of the color camera
  double thermal_extinction_per_m = 0.0;   // β of the LWIR camera
  std::array<float, 3> color = {0.8f, 0.8f, 0.8f};  // linear RGB the camera sees the medium as
  double temperature_offset_k = 0.0;       // medium temperature relative to ambient
};

// The spec's table. The colors and temperatures are model choices: dust is tan, smoke grey,
// water white-grey; sprayed water and rain sit 2 K below ambient (like wet surfaces).
inline ParticleMedium particle_medium(ParticleType type) {
  ParticleMedium m;
  switch (type) {
    case ParticleType::kDust:
      m = {0.0, 20.0, 0.3, Eigen::Vector3d::Zero(), 0.5, 0.05, {0.55f, 0.47f, 0.36f}, 0.0};
      break;
    case ParticleType::kMist:
      m = {25.0, 1.8, 0.5, Eigen::Vector3d(0, 0, -1.0), 0.8, 0.3, {0.78f, 0.80f, 0.82f}, 0.0};
      break;
    case ParticleType::kSmoke:
      m = {-20.0, 0.0, 0.2, Eigen::Vector3d::Zero(), 0.6, 0.02, {0.35f, 0.35f, 0.36f}, 0.0};
      break;
    case ParticleType::kSpray:
      m = {40.0, 10.0, 2.0, Eigen::Vector3d::Zero(), 1.5, 1.0, {0.85f, 0.87f, 0.90f}, -2.0};
      break;
    case ParticleType::kRain:
      m = {45.0, 11.0, 1.0, Eigen::Vector3d(0, 0, -5.0), 0.01, 0.005, {0.70f, 0.72f, 0.75f}, -2.0};
      break;
  }
  return m;
}

// The mean particle velocity of a volume: the scene's velocity_mps when it gives one (non-zero),
// else the type's default (mist and rain fall).
inline Eigen::Vector3d particle_velocity_mps(const ParticleVolume& volume) {
  return volume.velocity_mps.isZero() ? particle_medium(volume.type).default_velocity_mps : volume.velocity_mps;
}

// The interval [t_enter, t_exit] (metres along a unit direction) where the ray origin + t·d lies
// inside the box, clipped to [t_min, t_max]; empty (t_enter >= t_exit) when it misses. Slab
// method; a zero direction component is handled as "inside the slab or never".
struct PathInterval {
  double t_enter_m = 0.0;
  double t_exit_m = 0.0;
  double length_m() const { return std::max(0.0, t_exit_m - t_enter_m); }
};

inline PathInterval path_inside_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                    const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max, double t_min_m,
                                    double t_max_m) {
  double enter = t_min_m, exit = t_max_m;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = direction[axis];
    if (std::abs(d) < 1e-15) {
      if (origin[axis] < box_min[axis] || origin[axis] > box_max[axis]) return {0.0, 0.0};
      continue;
    }
    double t0 = (box_min[axis] - origin[axis]) / d;
    double t1 = (box_max[axis] - origin[axis]) / d;
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    exit = std::min(exit, t1);
  }
  if (!(enter < exit)) return {0.0, 0.0};
  return {enter, exit};
}

}  // namespace radar4d::sim
