// What the color camera sees of a material when the mesh file does not say (radar-model.md,
// "Materials" gives the physics; this is the look): one linear-RGB base colour per name of the
// default material table, close to the colours the shipped assets use.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace radar4d::sim {

// Linear RGB in [0, 1] (not sRGB-encoded).
using LinearRgb = std::array<float, 3>;

// The colour of a material with no colour of its own and no name in the table below.
inline constexpr LinearRgb kUnknownMaterialColor = {0.5f, 0.5f, 0.5f};

// The base colour of the default-table material called exactly `table_name` (case-insensitive):
// skin, clothing, concrete, rock, metal, dummy (orange, so a dummy reads as one), ...;
// std::nullopt for any other name (a material a scene file adds).
std::optional<LinearRgb> table_material_color(std::string_view table_name);

// The colour for a mesh material that carries none: that of the default-table material its
// name resolves to by MaterialTable::resolve_mesh_material's token rule ("Skin.001" → skin),
// else kUnknownMaterialColor.
LinearRgb fallback_material_color(std::string_view mesh_material_name);

}  // namespace radar4d::sim
