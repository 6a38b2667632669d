// Particles as the radar sees them (radar-model.md, "Particles" and step 6): the two-way
// attenuation along a path through particle volumes, the volume reflectivity η of a medium,
// and volume clutter: false points from the radar cells whose centres lie inside a volume,
// in front of the first surface along their beam.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "sim/particles/particle_media.hpp"
#include "sim/radar/radar_model.hpp"
#include "sim/scene/scene.hpp"

namespace radar4d::sim {

// |K|² of water at 77 GHz (radar-model.md).
inline constexpr double kWaterDielectricFactor = 0.93;

// Two-way attenuation (dB) of the path origin + t·direction, t in [0, t_max], through the
// volumes (world frame, unit direction): 2 · Σ α_i [dB/km] · density_i · L_i [km].
double two_way_attenuation_db(const std::vector<ParticleVolume>& volumes, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, double t_max_m);

// Volume reflectivity η (m²/m³ = 1/m) of a volume: π⁵·|K|²·Z/λ⁴ with
// Z = density · 10^(dBZ/10) mm⁶/m³ = density · 10^(dBZ/10) · 1e-18 m⁶/m³.
double volume_reflectivity_per_m(const ParticleVolume& volume, double wavelength_m);

// The centre of each beam (angular cell) whose centre lies inside the field of view.
struct BeamCentre {
  std::uint32_t beam = 0;  // el_cell · az_cells + az_cell, as Echo::beam
  double azimuth_rad = 0, elevation_rad = 0;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, radar frame
};
std::vector<BeamCentre> beam_centres(const RadarParams& params);

struct VolumeClutterStats {
  size_t cells = 0;   // cells whose centre lies inside a volume and in front of the first surface
  size_t points = 0;  // of them, detected
};

// Volume clutter of one frame. `clear_range_m[k]` is the range of the first surface along
// beams[k]'s centre (range_max when none). Every cell of those beams with its centre inside a
// volume, inside the range window and nearer than the clear range is a candidate: clutter
// σ = Σ η_i · V_cell with V_cell = R²·cos(el)·Δaz·Δel·ΔR, clutter-to-noise
// C = SNR_ref · σ / 1 m² · (10 m / R)⁴ · 10^(−A/10) (A the two-way attenuation to the cell),
// detected with probability exp(−T/(1+C)). A detection's power is the Swerling-1 power of
// noise plus clutter conditioned above the threshold: SNR = T + (1+C)·Exp(1) (memoryless).
// The point sits at the cell centre plus measurement noise, label clutter, instance 0,
// Doppler (v_particles − v_sensor)·r̂ + N(0, spread) of the dominant volume. Draws come from
// the kParticleClutter stream keyed by the cell, so the result depends on nothing else.
std::vector<KeyedPoint> volume_clutter(const RadarModel& model, const std::vector<ParticleVolume>& volumes,
                                       const Eigen::Isometry3d& world_from_radar,
                                       const Eigen::Vector3d& sensor_velocity_mps, const std::vector<BeamCentre>& beams,
                                       const std::vector<double>& clear_range_m, std::uint64_t seed,
                                       std::uint64_t frame, VolumeClutterStats* stats = nullptr);

}  // namespace radar4d::sim
