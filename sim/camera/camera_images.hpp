// The color camera image (camera.png) and the thermal proxy image (thermal.png): pinhole
// cameras whose rays, one through each pixel centre, are cast through the posed world
// (radar-model.md, "Cameras and the thermal proxy"). Both are deterministic and do not depend on
// the thread count: rays and pixels are computed by index, random draws are counter-based.
//
// Color: the surface's base colour (World's SurfacePoint::color, linear RGB) lit by an ambient
// term plus a headlight on the rig, shaded Lambert-like by |n·d| (d the view ray, so the light
// sits at the camera). The rig carries its own lights because the paper's places are mostly
// dark (mines, tents, car wash bays at night): what the camera sees is what its lamps light.
// A ray that hits nothing shows a fixed sky gradient. Linear RGB is sRGB-encoded to 8 bits.
//
// Thermal: per pixel the apparent (brightness) temperature a FLIR AX5-class camera reports:
//  1. surface temperature T: the material's temperature_c, else ambient + ambient_offset_k;
//  2. band radiance L = ε·B(T) + (1 − ε)·B(T_reflected), B = Planck over 7.5–13.5 µm
//     (sim/camera/lwir_band.hpp); T_reflected = the scene's ambient (the surroundings a surface
//     mirrors are, on average, at ambient); a pixel whose ray hits nothing sees a cold sky,
//     L = B(ambient + sky_offset_k) with sky_offset_k = −20 K by default (a clear sky in LWIR is
//     tens of kelvin below the air; 20 K is a modest, overcast-like value);
//  3. darker rims: emissivity falls toward grazing view, ε_eff = ε·(1 − k·(1 − |cos θ|)⁴),
//     θ between the view ray and the surface normal, k = rim_strength (0.4: at 85° a 0.98 skin
//     emits like 0.71, at 60° like 0.96), as the Fresnel emissivity of dielectrics does;
//  4. optics blur: a Gaussian of σ = 0.7 px on the radiance image (optics spread radiance, not
//     temperature; edges replicated), then inverted to the apparent temperature;
//  5. detector noise: per pixel a fixed offset N(0, 0.05 K) and gain N(1, 0.5 %) drawn from
//     (seed, pixel) only, so the pattern is the same in every frame, and temporal noise
//     N(0, NETD = 0.05 K) drawn from (seed, frame, pixel) (Box–Muller's two normals serve a
//     pixel's offset and gain, and the temporal noise of pixels 2j and 2j + 1). The gain acts on
//     the difference from the ambient, the temperature the camera's shutter-based
//     non-uniformity correction is calibrated at: T_out = T_amb + g·(T − T_amb) + offset + noise
//     (a gain on absolute kelvin would make 0.5 % into 1.5 K of fixed pattern, 30× the NETD,
//     which no calibrated camera shows).
// Particles (radar-model.md, "Particles"; constants in sim/particles/particle_media.hpp): along
// each pixel ray, d_i = the path inside volume i up to the hit (to the volume's far side on a
// miss), transmittance T_i = exp(−β·density_i·d_i) with β the type's visible (color) or LWIR
// (thermal) extinction. The volumes are composited front to back in order of where the ray
// enters them (nearest in front): the background c is seen through all of them, c ← T_i·c +
// (1 − T_i)·m_i applied from the farthest volume to the nearest, m_i the medium's linear RGB
// (color, before the sRGB encoding) or the band radiance B(T_ambient + temperature_offset_k)
// (thermal, on the radiance before the blur and detector noise; the medium emits as a
// blackbody in proportion to what it absorbs). Overlapping boxes are treated as if they lay one
// behind the other in entry order (exact for disjoint boxes and for one box). Labels
// (label_camera) are unaffected: particles do not occlude a person.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>

#include "core/calibration.hpp"
#include "core/image.hpp"
#include "sim/scene/scene.hpp"
#include "sim/world/world.hpp"

namespace radar4d::sim {

struct ColorCameraOptions {
  double ambient_light = 0.25;  // fraction of the base colour seen without the rig's light
  double headlight = 0.75;      // the rig's lamp: a surface facing the camera shows its base colour
};

struct ThermalOptions {
  double sky_offset_k = -20.0;      // a miss sees a sky at ambient + this
  double rim_strength = 0.4;        // k of the grazing-angle emissivity fall-off; 0: no rims
  double blur_sigma_px = 0.7;       // optics; 0: no blur
  double fixed_offset_k = 0.05;     // σ of the per-pixel offset; 0: none
  double fixed_gain_fraction = 0.005;  // σ of the per-pixel gain about 1; 0: none
  double netd_k = 0.05;             // σ of the temporal noise; 0: none

  // Every effect off: each pixel shows the radiometric mix of step 2 alone.
  static ThermalOptions ideal() {
    ThermalOptions o;
    o.rim_strength = 0;
    o.blur_sigma_px = 0;
    o.fixed_offset_k = 0;
    o.fixed_gain_fraction = 0;
    o.netd_k = 0;
    return o;
  }
};

// The sky seen along a world-frame direction (linear RGB): pale at the horizon, deeper blue
// toward the zenith, a dim haze below the horizon. Fixed: never depends on the scene.
std::array<float, 3> sky_color(const Eigen::Vector3f& direction_world);

// sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1], to 8 bits.
std::uint8_t encode_srgb(float linear);

// The apparent temperature of a surface at `surface_k` of emissivity ε that reflects
// surroundings at `reflected_k`: B⁻¹(ε·B(T) + (1 − ε)·B(T_reflected)).
double apparent_temperature_k(double surface_k, double emissivity, double reflected_k);

// The color camera's image of the world as last posed, `camera` on a body at `world_from_body`,
// seen through the particle volumes `particles` (none by default).
Rgb8Image render_color_image(const World& world, const CameraCalibration& camera,
                             const Eigen::Isometry3d& world_from_body, const ColorCameraOptions& options = {},
                             std::span<const ParticleVolume> particles = {});

// The thermal camera's apparent-temperature image (kelvin) of the world as last posed, for a
// scene at `ambient_c`; `seed` and `frame` seed the detector noise; seen through `particles`.
TemperatureImage render_thermal_image(const World& world, const CameraCalibration& camera,
                                      const Eigen::Isometry3d& world_from_body, double ambient_c, std::uint64_t seed,
                                      std::uint64_t frame, const ThermalOptions& options = {},
                                      std::span<const ParticleVolume> particles = {});

}  // namespace radar4d::sim
