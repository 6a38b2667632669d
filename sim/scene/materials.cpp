#include "sim/scene/materials.hpp"

#include <algorithm>
#include <cctype>

namespace radar4d::sim {
namespace {

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

Material make(std::string name, double rho, double ks, double n, std::optional<double> t_c,
              double offset_k, double emissivity) {
  return Material{std::move(name), rho, ks, n, t_c, offset_k, emissivity};
}

}  // namespace

MaterialTable MaterialTable::defaults() {
  MaterialTable table;
  // ρ from permittivity tables at 60 GHz (concrete 0.11, skin 0.22, water 0.28, metal 1.0).
  for (const char* name : {"concrete", "shotcrete"}) table.set(make(name, 0.11, 0.1, 10, {}, 0, 0.95));
  table.set(make("rock", 0.18, 0.1, 10, {}, 0, 0.95));
  table.set(make("metal", 1.0, 0.9, 200, {}, 0, 0.1));
  table.set(make("skin", 0.22, 0.3, 20, 34.0, 0, 0.98));
  table.set(make("clothing", 0.2, 0.3, 20, 28.0, 0, 0.9));
  table.set(make("vegetation", 0.05, 0.05, 5, {}, 0, 0.95));
  for (const char* name : {"water", "wet"}) table.set(make(name, 0.28, 0.7, 100, {}, -2.0, 0.96));
  table.set(make("fabric", 0.03, 0.05, 5, {}, 0, 0.9));
  // A dummy: a person-shaped target with clothing radar values at ambient temperature.
  table.set(make("dummy", 0.2, 0.3, 20, {}, 0, 0.9));
  for (const char* name : {"ground", "gravel"}) table.set(make(name, 0.1, 0.05, 5, {}, 0, 0.95));
  // Added for the environments' props (not in radar-model.md): living wood holds water
  // (ε ≈ 10 → ~0.15), tyre rubber ε ≈ 4 (~0.1), window glass ε ≈ 6 (~0.18, smooth, LWIR-opaque).
  table.set(make("wood", 0.15, 0.1, 10, {}, 0, 0.95));
  table.set(make("rubber", 0.1, 0.3, 20, {}, 0, 0.95));
  table.set(make("glass", 0.18, 0.8, 100, {}, 0, 0.9));
  return table;
}

std::optional<int> MaterialTable::find(std::string_view name) const {
  const std::string wanted = lowercase(name);
  for (size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == wanted) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> MaterialTable::resolve_mesh_material(std::string_view mesh_material_name) const {
  const std::string name = lowercase(mesh_material_name);
  size_t start = 0;
  while (start < name.size()) {
    while (start < name.size() && !std::isalpha(static_cast<unsigned char>(name[start]))) ++start;
    size_t end = start;
    while (end < name.size() && std::isalpha(static_cast<unsigned char>(name[end]))) ++end;
    if (end > start) {
      if (auto index = find(std::string_view(name).substr(start, end - start))) return index;
    }
    start = end;
  }
  return std::nullopt;
}

int MaterialTable::set(const Material& material) {
  Material entry = material;
  entry.name = lowercase(material.name);
  if (auto index = find(entry.name)) {
    materials_[static_cast<size_t>(*index)] = entry;
    return *index;
  }
  materials_.push_back(entry);
  return static_cast<int>(materials_.size()) - 1;
}

}  // namespace radar4d::sim
