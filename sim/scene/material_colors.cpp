#include "sim/scene/material_colors.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <utility>

#include "sim/scene/materials.hpp"

namespace radar4d::sim {
namespace {

// Linear RGB. Environment materials match the shipped environments' palettes
// (assets/tools/environments.cpp) so a primitive box of concrete looks like the car wash's
// concrete; people's match the humanoid's glTF base colours.
constexpr std::pair<std::string_view, LinearRgb> kColors[] = {
    {"concrete", {0.46f, 0.45f, 0.42f}},   {"shotcrete", {0.40f, 0.39f, 0.36f}}, {"rock", {0.20f, 0.18f, 0.16f}},
    {"metal", {0.56f, 0.57f, 0.58f}},      {"skin", {0.80f, 0.62f, 0.52f}},      {"clothing", {0.20f, 0.25f, 0.40f}},
    {"vegetation", {0.06f, 0.16f, 0.04f}}, {"water", {0.04f, 0.07f, 0.09f}},     {"wet", {0.10f, 0.10f, 0.11f}},
    {"fabric", {0.75f, 0.74f, 0.70f}},     {"dummy", {0.90f, 0.38f, 0.06f}},     {"ground", {0.22f, 0.18f, 0.12f}},
    {"gravel", {0.30f, 0.28f, 0.24f}},     {"wood", {0.40f, 0.28f, 0.16f}},      {"rubber", {0.03f, 0.03f, 0.03f}},
    {"glass", {0.30f, 0.40f, 0.45f}},
};

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

std::optional<LinearRgb> table_material_color(std::string_view table_name) {
  const std::string name = lowercase(table_name);
  for (const auto& [known, color] : kColors) {
    if (known == name) return color;
  }
  return std::nullopt;
}

LinearRgb fallback_material_color(std::string_view mesh_material_name) {
  static const MaterialTable defaults = MaterialTable::defaults();
  if (const auto index = defaults.resolve_mesh_material(mesh_material_name)) {
    return table_material_color(defaults.at(*index).name).value_or(kUnknownMaterialColor);
  }
  return kUnknownMaterialColor;
}

}  // namespace radar4d::sim
