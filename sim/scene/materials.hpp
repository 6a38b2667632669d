// Radar and thermal properties of surface materials (radar-model.md, "Materials"), and the
// rule that maps a mesh's own material names onto the table.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace radar4d::sim {

struct Material {
  std::string name;
  double reflectivity = 0.1;       // ρ: power reflectance of the diffuse part
  double specular_fraction = 0.1;  // k_s
  double specular_exponent = 10;   // n of the |cos 2θ|ⁿ lobe
  // Thermal: absolute temperature, or ambient plus an offset when unset.
  std::optional<double> temperature_c;
  double ambient_offset_k = 0.0;
  double emissivity = 0.95;
};

class MaterialTable {
 public:
  // The defaults of radar-model.md. With them the built-in 1.78 m humanoid seen from the front
  // sums to −5.5 dBsm, the "about −5 dBsm" the spec asks for, so person materials need no
  // extra scale (tests/sim/radar/test_analytic_physics.cpp checks it).
  static MaterialTable defaults();

  // Index of the material called exactly `name` (case-insensitive), if any.
  std::optional<int> find(std::string_view name) const;
  // Maps a mesh's material name onto the table: the first token (split at anything that is
  // not a letter) that names a table entry wins, so "Skin.001", "metal_rusty" and
  // "wall-concrete" resolve; std::nullopt when no token matches.
  std::optional<int> resolve_mesh_material(std::string_view mesh_material_name) const;

  // Adds or replaces an entry; returns its index.
  int set(const Material& material);
  const Material& at(int index) const { return materials_.at(static_cast<size_t>(index)); }
  const std::vector<Material>& all() const { return materials_; }
  int size() const { return static_cast<int>(materials_.size()); }

 private:
  std::vector<Material> materials_;
};

}  // namespace radar4d::sim
