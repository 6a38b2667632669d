// The field environments of the paper (mine, car wash, construction tent, forest) and the wheel
// loader prop, written as glTF binaries:
//
//   environments/mine.glb     underground drift along +x, x in [-5, 75.5], 5 m wide, 4.5 m high,
//                             rock walls, shotcrete arch, gravel floor at z = 0, blasted rock face
//                             at x ≈ 75, ventilation duct, pipes and cables, two niches, a rock
//                             pile; open at x = -5.
//   environments/carwash.glb  8 m x 20 m hall (x 2..22, y -4..4, 5 m high) of concrete, wet floor
//                             at z = 0 (with an apron out to x = -4), entrance at x = 2, a metal
//                             gantry at x ≈ 10 with two vertical and one top brush, spray arches,
//                             wall pipes, a floor drain and a metal roller door at the back.
//   environments/tent.glb     12 m x 20 m construction tent (x 0..20, y -6..6), fabric walls and
//                             gabled roof on metal arches every 4 m, gravel floor at z = 0,
//                             entrance at x = 0, concrete blocks and pallet stacks by the walls.
//   environments/forest.glb   uneven ground x in [-5, 75], y in [-25, 25] with a flat path
//                             |y| < 3 m, tree trunks with a few branches, bushes.
//   props/wheel_loader.glb    7 m wheel loader, origin on the ground at the machine centre,
//                             bucket towards +x, tyres on z = 0.
//
// Frame: ROS REP 103 (x forward, y left, z up), metres; gltf::write_glb turns it into glTF Y-up.
// Triangles are wound counter-clockwise seen from the side a sensor sees: into the room for the
// mine, car wash and tent shells, outwards for closed parts (props, trunks, bushes, slabs).
// Material names are radar4d's table names (it maps a material's first alphabetic token); the
// base colours are for camera rendering only.
//
// The output is deterministic: all randomness is value noise and draws from a 64-bit integer
// hash of grid coordinates (no std:: distributions, no clock), evaluated in a fixed order.

#include "assets/tools/environments.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "assets/tools/gltf_writer.hpp"

namespace assets {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------
// Small vector type
// ---------------------------------------------------------------------------

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double length(Vec3 a) { return std::sqrt(dot(a, a)); }
Vec3 normalized(Vec3 a) {
  const double len = length(a);
  return len > 0.0 ? (1.0 / len) * a : Vec3{0.0, 0.0, 1.0};
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }
double clamp01(double t) { return std::clamp(t, 0.0, 1.0); }
// 0 below edge0, 1 above edge1, C1-smooth in between.
double smoothstep(double edge0, double edge1, double x) {
  const double t = clamp01((x - edge0) / (edge1 - edge0));
  return t * t * (3.0 - 2.0 * t);
}
// 1 on [inner0, inner1], 0 outside [inner0 - ramp, inner1 + ramp], smooth in between.
double plateau(double x, double inner0, double inner1, double ramp) {
  return smoothstep(inner0 - ramp, inner0, x) * (1.0 - smoothstep(inner1, inner1 + ramp, x));
}

// ---------------------------------------------------------------------------
// Deterministic randomness: a 64-bit integer hash (SplitMix64 finaliser) of integer
// coordinates, and value noise built on it. Identical on every run and machine.
// ---------------------------------------------------------------------------

std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t hash_of(std::uint64_t seed, std::int64_t a, std::int64_t b = 0, std::int64_t c = 0) {
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ static_cast<std::uint64_t>(a));
  h = mix64(h ^ static_cast<std::uint64_t>(b));
  return mix64(h ^ static_cast<std::uint64_t>(c));
}

// Uniform in [0, 1) from the top 53 bits of the hash.
double unit_from(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }
double signed_from(std::uint64_t h) { return 2.0 * unit_from(h) - 1.0; }

// The k-th random number of object (a, b): independent draws per object without a stateful
// generator, so adding a draw never shifts the others.
double draw(std::uint64_t seed, std::int64_t a, std::int64_t b, int k) { return unit_from(hash_of(seed, a, b, k)); }

double quintic(double t) { return t * t * t * (t * (6.0 * t - 15.0) + 10.0); }

// Value noise in [-1, 1] with unit cells: random values on the integer lattice, blended with a
// quintic so the surface and its slope are continuous.
double value_noise_2d(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double sx = quintic(x - fx), sy = quintic(y - fy);
  auto at = [&](std::int64_t dx, std::int64_t dy) { return signed_from(hash_of(seed, ix + dx, iy + dy)); };
  return lerp(lerp(at(0, 0), at(1, 0), sx), lerp(at(0, 1), at(1, 1), sx), sy);
}

double value_noise_3d(double x, double y, double z, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy), iz = static_cast<std::int64_t>(fz);
  const double sx = quintic(x - fx), sy = quintic(y - fy), sz = quintic(z - fz);
  auto at = [&](std::int64_t dx, std::int64_t dy, std::int64_t dz) {
    return signed_from(hash_of(seed, ix + dx, iy + dy, iz + dz));
  };
  const double z0 = lerp(lerp(at(0, 0, 0), at(1, 0, 0), sx), lerp(at(0, 1, 0), at(1, 1, 0), sx), sy);
  const double z1 = lerp(lerp(at(0, 0, 1), at(1, 0, 1), sx), lerp(at(0, 1, 1), at(1, 1, 1), sx), sy);
  return lerp(z0, z1, sz);
}

// Fractal sum of octaves (each half the cell size and half the weight of the one before),
// normalised so the result stays in [-1, 1].
double fbm_2d(double x, double y, double cell_m, int octaves, std::uint64_t seed) {
  double sum = 0.0, weight_sum = 0.0, weight = 1.0, cell = cell_m;
  for (int k = 0; k < octaves; ++k) {
    sum += weight * value_noise_2d(x / cell, y / cell, seed + static_cast<std::uint64_t>(k));
    weight_sum += weight;
    weight *= 0.5;
    cell *= 0.5;
  }
  return sum / weight_sum;
}

double fbm_3d(Vec3 p, double cell_m, int octaves, std::uint64_t seed) {
  double sum = 0.0, weight_sum = 0.0, weight = 1.0, cell = cell_m;
  for (int k = 0; k < octaves; ++k) {
    sum += weight * value_noise_3d(p.x / cell, p.y / cell, p.z / cell, seed + static_cast<std::uint64_t>(k));
    weight_sum += weight;
    weight *= 0.5;
    cell *= 0.5;
  }
  return sum / weight_sum;
}

// ---------------------------------------------------------------------------
// Parts: triangle soups with a material per triangle, built in double precision
// ---------------------------------------------------------------------------

struct Part {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // one per position
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<int> materials;  // one per triangle: index into the environment's palette
};

std::uint32_t add_vertex(Part& part, Vec3 position, Vec3 normal) {
  part.positions.push_back(position);
  part.normals.push_back(normal);
  return static_cast<std::uint32_t>(part.positions.size() - 1);
}

void add_triangle(Part& part, std::uint32_t a, std::uint32_t b, std::uint32_t c, int material) {
  part.triangles.push_back({a, b, c});
  part.materials.push_back(material);
}

// Smooth vertex normals: the area-weighted mean of the adjacent face normals.
void compute_smooth_normals(Part& part) {
  std::vector<Vec3> sum(part.positions.size());
  for (const auto& t : part.triangles) {
    const Vec3 face = cross(part.positions[t[1]] - part.positions[t[0]], part.positions[t[2]] - part.positions[t[0]]);
    for (std::uint32_t v : t) sum[v] = sum[v] + face;
  }
  part.normals.resize(part.positions.size());
  for (size_t i = 0; i < sum.size(); ++i) part.normals[i] = normalized(sum[i]);
}

// A planar convex polygon with its own vertices and one flat normal, wound so that the normal
// points away from `inside` (a point inside the convex solid it bounds).
void add_convex_face(Part& part, std::vector<Vec3> corners, Vec3 inside, int material) {
  Vec3 newell{}, centre{};
  for (size_t i = 0; i < corners.size(); ++i) {
    const Vec3 a = corners[i], b = corners[(i + 1) % corners.size()];
    newell = newell + cross(a, b);
    centre = centre + a;
  }
  centre = (1.0 / static_cast<double>(corners.size())) * centre;
  if (dot(newell, centre - inside) < 0.0) {
    std::reverse(corners.begin(), corners.end());
    newell = -newell;
  }
  const Vec3 normal = normalized(newell);
  const auto base = static_cast<std::uint32_t>(part.positions.size());
  for (const Vec3& c : corners) add_vertex(part, c, normal);
  for (std::uint32_t k = 1; k + 1 < corners.size(); ++k) add_triangle(part, base, base + k, base + k + 1, material);
}

// A convex hexahedron from its corners c[i], i = x_bit + 2 * y_bit + 4 * z_bit; flat faces.
Part hexahedron(const std::array<Vec3, 8>& c, int material) {
  Vec3 inside{};
  for (const Vec3& p : c) inside = inside + 0.125 * p;
  constexpr int kFaces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  Part part;
  for (const auto& f : kFaces) add_convex_face(part, {c[f[0]], c[f[1]], c[f[2]], c[f[3]]}, inside, material);
  return part;
}

// Axis-aligned box from its lowest to its highest corner.
Part box(Vec3 lo, Vec3 hi, int material) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) c[i] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
  return hexahedron(c, material);
}

// A beam of rectangular section centred on the segment a-b; its height runs along `up_hint`
// (made perpendicular to the beam).
Part beam(Vec3 a, Vec3 b, double width_m, double height_m, Vec3 up_hint, int material) {
  const Vec3 along = b - a;
  const Vec3 side = normalized(cross(up_hint, along));
  const Vec3 up = normalized(cross(along, side));
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Vec3 end = (i & 1) ? b : a;
    c[i] = end + ((i & 2) ? 0.5 : -0.5) * width_m * side + ((i & 4) ? 0.5 : -0.5) * height_m * up;
  }
  return hexahedron(c, material);
}

// A prism: the convex polygon (u, v) in the plane through `origin` spanned by e_u, e_v, swept
// along `extrusion`. Flat faces, wound outwards.
Part prism(const std::vector<std::array<double, 2>>& polygon, Vec3 origin, Vec3 e_u, Vec3 e_v, Vec3 extrusion,
           int material) {
  std::vector<Vec3> bottom, top;
  Vec3 inside{};
  for (const auto& p : polygon) {
    bottom.push_back(origin + p[0] * e_u + p[1] * e_v);
    top.push_back(bottom.back() + extrusion);
    inside = inside + (1.0 / static_cast<double>(polygon.size())) * (bottom.back() + 0.5 * extrusion);
  }
  Part part;
  add_convex_face(part, bottom, inside, material);
  add_convex_face(part, top, inside, material);
  for (size_t i = 0; i < polygon.size(); ++i) {
    const size_t j = (i + 1) % polygon.size();
    add_convex_face(part, {bottom[i], bottom[j], top[j], top[i]}, inside, material);
  }
  return part;
}

// ---------------------------------------------------------------------------
// Parametric grids: the workhorse for walls, terrain, tubes and blobs
// ---------------------------------------------------------------------------

struct Grid {
  int cells_u = 1;
  int cells_v = 1;
  bool wrap_u = false;   // column cells_u is column 0 (closed around u)
  bool wrap_v = false;   // row cells_v is row 0
  bool pole_v0 = false;  // row 0 is a single point (the tip of a tube or sphere)
  bool pole_v1 = false;  // row cells_v is a single point
};

// Vertices point(i, j), i in [0, cells_u], j in [0, cells_v]; cell (i, j) gets material(i, j).
// Triangles face the side of cross(dP/du, dP/dv). Normals are smooth over the whole grid.
template <class PointFn, class MaterialFn>
Part grid_part(const Grid& g, PointFn&& point, MaterialFn&& material) {
  const int columns = g.wrap_u ? g.cells_u : g.cells_u + 1;
  const int rows = g.wrap_v ? g.cells_v : g.cells_v + 1;
  auto is_pole = [&](int j) { return (j == 0 && g.pole_v0) || (j == rows - 1 && !g.wrap_v && g.pole_v1); };
  Part part;
  std::vector<std::uint32_t> row_start(static_cast<size_t>(rows));
  for (int j = 0; j < rows; ++j) {
    row_start[static_cast<size_t>(j)] = static_cast<std::uint32_t>(part.positions.size());
    const int count = is_pole(j) ? 1 : columns;
    for (int i = 0; i < count; ++i) add_vertex(part, point(i, j), Vec3{});
  }
  auto index = [&](int i, int j) {
    const int row = g.wrap_v ? j % g.cells_v : j;
    if (is_pole(row)) return row_start[static_cast<size_t>(row)];
    const int column = g.wrap_u ? i % g.cells_u : i;
    return row_start[static_cast<size_t>(row)] + static_cast<std::uint32_t>(column);
  };
  for (int j = 0; j < g.cells_v; ++j) {
    for (int i = 0; i < g.cells_u; ++i) {
      const std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      const int m = material(i, j);
      if (a != b && b != c) add_triangle(part, a, b, c, m);  // a pole collapses one of the two
      if (a != c && c != d) add_triangle(part, a, c, d, m);
    }
  }
  compute_smooth_normals(part);
  return part;
}

template <class PointFn>
Part grid_part(const Grid& g, PointFn&& point, int material) {
  return grid_part(g, std::forward<PointFn>(point), [material](int, int) { return material; });
}

// A thin closed slab (fabric, sheet metal): the grid surface offset by ±thickness/2 along its
// normal, plus the rim, so it looks right from both sides and is watertight.
template <class PointFn>
Part sheet_part(int cells_u, int cells_v, PointFn&& point, double thickness_m, int material) {
  const Grid g{cells_u, cells_v};
  const Part mid = grid_part(g, point, material);
  Part part;
  const double half = 0.5 * thickness_m;
  for (size_t i = 0; i < mid.positions.size(); ++i) add_vertex(part, mid.positions[i] + half * mid.normals[i], mid.normals[i]);
  const auto back = static_cast<std::uint32_t>(part.positions.size());
  for (size_t i = 0; i < mid.positions.size(); ++i) add_vertex(part, mid.positions[i] - half * mid.normals[i], -mid.normals[i]);
  for (const auto& t : mid.triangles) {
    add_triangle(part, t[0], t[1], t[2], material);
    add_triangle(part, back + t[0], back + t[2], back + t[1], material);
  }
  // The front faces run along the border counter-clockwise in (u, v): +u on row 0, +v on the
  // last column, -u on the last row, -v on column 0. Each rim quad runs the shared edge the
  // other way, which closes the slab with consistent winding.
  const auto vertex = [&](int i, int j) { return static_cast<std::uint32_t>(j * (cells_u + 1) + i); };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> border;
  for (int i = 0; i < cells_u; ++i) border.emplace_back(vertex(i, 0), vertex(i + 1, 0));
  for (int j = 0; j < cells_v; ++j) border.emplace_back(vertex(cells_u, j), vertex(cells_u, j + 1));
  for (int i = cells_u; i > 0; --i) border.emplace_back(vertex(i, cells_v), vertex(i - 1, cells_v));
  for (int j = cells_v; j > 0; --j) border.emplace_back(vertex(0, j), vertex(0, j - 1));
  for (const auto& [p, q] : border) {
    const Vec3 qf = part.positions[q], pf = part.positions[p], pb = part.positions[back + p], qb = part.positions[back + q];
    const Vec3 normal = normalized(cross(pf - qf, pb - qf));
    const std::uint32_t a = add_vertex(part, qf, normal), b = add_vertex(part, pf, normal);
    const std::uint32_t c = add_vertex(part, pb, normal), d = add_vertex(part, qb, normal);
    add_triangle(part, a, b, c, material);
    add_triangle(part, a, c, d, material);
  }
  return part;
}

// An orthonormal frame for tubes: rings lie in planes perpendicular to `along`; angle 0 points
// along e1 and e1 x e2 = along.
struct Axis {
  Vec3 origin;
  Vec3 along;
  Vec3 e1;
  Vec3 e2;
};

Axis make_axis(Vec3 origin, Vec3 direction, Vec3 e1_hint) {
  Axis a;
  a.origin = origin;
  a.along = normalized(direction);
  a.e1 = normalized(e1_hint - dot(e1_hint, a.along) * a.along);
  a.e2 = cross(a.along, a.e1);
  return a;
}

Axis make_axis(Vec3 origin, Vec3 direction) {
  const Vec3 d = normalized(direction);
  return make_axis(origin, d, std::fabs(d.z) < 0.9 ? Vec3{0.0, 0.0, 1.0} : Vec3{1.0, 0.0, 0.0});
}

struct Ring {
  double t_m;         // position along the axis
  double radius_m;    // 0 at an end makes that end a pole (a tip) instead of a flat cap
  Vec3 offset_m{};    // shifts the ring's centre (a sagging cable, a leaning trunk)
};

// A generalised cylinder through the rings, outward normals, smooth sides and flat caps.
// radius_scale(unscaled ring point) perturbs the radius (bark, brush fibres); it is applied to
// the cap rims too, so caps and sides meet exactly.
template <class ScaleFn>
Part tube(const Axis& axis, const std::vector<Ring>& rings, int segments, int material, ScaleFn&& radius_scale) {
  auto point = [&](int i, int j) {
    const Ring& r = rings[static_cast<size_t>(j)];
    const double phi = 2.0 * kPi * i / segments;
    const Vec3 centre = axis.origin + r.offset_m + r.t_m * axis.along;
    const Vec3 radial = std::cos(phi) * axis.e1 + std::sin(phi) * axis.e2;
    return centre + (r.radius_m * radius_scale(centre + r.radius_m * radial)) * radial;
  };
  Grid g;
  g.cells_u = segments;
  g.cells_v = static_cast<int>(rings.size()) - 1;
  g.wrap_u = true;
  g.pole_v0 = rings.front().radius_m == 0.0;
  g.pole_v1 = rings.back().radius_m == 0.0;
  Part part = grid_part(g, point, material);
  for (const int end : {0, g.cells_v}) {
    const Ring& r = rings[static_cast<size_t>(end)];
    if (r.radius_m == 0.0) continue;
    const Vec3 centre = axis.origin + r.offset_m + r.t_m * axis.along;
    const Vec3 normal = end == 0 ? -axis.along : axis.along;
    const std::uint32_t hub = add_vertex(part, centre, normal);
    for (int i = 0; i < segments; ++i) add_vertex(part, point(i, end), normal);
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = hub + 1 + static_cast<std::uint32_t>(i);
      const std::uint32_t b = hub + 1 + static_cast<std::uint32_t>((i + 1) % segments);
      // Rim points run counter-clockwise about +along.
      if (end == 0) add_triangle(part, hub, b, a, material);
      else add_triangle(part, hub, a, b, material);
    }
  }
  return part;
}

Part tube(const Axis& axis, const std::vector<Ring>& rings, int segments, int material) {
  return tube(axis, rings, segments, material, [](Vec3) { return 1.0; });
}

// A straight closed cylinder from a to b.
Part cylinder(Vec3 a, Vec3 b, double radius_m, int segments, int material) {
  const double len = length(b - a);
  return tube(make_axis(a, b - a), {{0.0, radius_m}, {len, radius_m}}, segments, material);
}

// A closed blob: an ellipsoid with semi-axes `radii` about `centre`, its radius perturbed by
// 3-D value noise (rocks, bushes). Outward normals.
Part blob(Vec3 centre, Vec3 radii, int segments, int rings, double roughness, double noise_cell_m, std::uint64_t seed,
          int material) {
  Grid g;
  g.cells_u = segments;
  g.cells_v = rings;
  g.wrap_u = true;
  g.pole_v0 = true;
  g.pole_v1 = true;
  auto point = [&](int i, int j) {
    const double polar = kPi * (1.0 - static_cast<double>(j) / rings);  // from the bottom pole up
    const double phi = 2.0 * kPi * i / segments;
    const Vec3 dir{std::sin(polar) * std::cos(phi), std::sin(polar) * std::sin(phi), std::cos(polar)};
    const Vec3 surface{radii.x * dir.x, radii.y * dir.y, radii.z * dir.z};
    const double scale = 1.0 + roughness * fbm_3d(centre + surface, noise_cell_m, 2, seed);
    return centre + scale * surface;
  };
  return grid_part(g, point, material);
}

// ---------------------------------------------------------------------------
// Environments: one mesh, one primitive per material, one node at identity
// ---------------------------------------------------------------------------

gltf::Material make_material(std::string name, std::array<float, 3> rgb, float metallic, float roughness) {
  gltf::Material m;
  m.name = std::move(name);
  m.base_color = {rgb[0], rgb[1], rgb[2], 1.0f};
  m.metallic = metallic;
  m.roughness = roughness;
  return m;
}

class Environment {
 public:
  Environment(std::string name, std::vector<gltf::Material> palette)
      : name_(std::move(name)), palette_(std::move(palette)), primitives_(palette_.size()) {}

  int material(std::string_view name) const {
    for (size_t i = 0; i < palette_.size(); ++i) {
      if (palette_[i].name == name) return static_cast<int>(i);
    }
    throw std::logic_error("environment " + name_ + " has no material " + std::string(name));
  }

  // Splits the part by material; vertices are copied once into each primitive that uses them.
  void add(const Part& part) {
    if (part.normals.size() != part.positions.size()) throw std::logic_error("part without normals in " + name_);
    std::vector<std::int64_t> remap(part.positions.size());
    for (size_t m = 0; m < palette_.size(); ++m) {
      gltf::Primitive& prim = primitives_[m];
      std::fill(remap.begin(), remap.end(), -1);
      for (size_t t = 0; t < part.triangles.size(); ++t) {
        if (part.materials[t] != static_cast<int>(m)) continue;
        std::array<std::uint32_t, 3> tri{};
        for (size_t k = 0; k < 3; ++k) {
          const std::uint32_t v = part.triangles[t][k];
          if (remap[v] < 0) {
            remap[v] = static_cast<std::int64_t>(prim.positions.size());
            const Vec3 p = part.positions[v], n = normalized(part.normals[v]);
            prim.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
            prim.normals.push_back({static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)});
          }
          tri[k] = static_cast<std::uint32_t>(remap[v]);
        }
        prim.triangles.push_back(tri);
      }
    }
  }

  // Only materials with triangles are written, in palette order.
  gltf::Document document() const {
    gltf::Document doc;
    gltf::Mesh mesh;
    mesh.name = name_;
    for (size_t m = 0; m < palette_.size(); ++m) {
      if (primitives_[m].triangles.empty()) continue;
      doc.materials.push_back(palette_[m]);
      gltf::Primitive prim = primitives_[m];
      prim.material = static_cast<int>(doc.materials.size() - 1);
      mesh.primitives.push_back(std::move(prim));
    }
    doc.meshes.push_back(std::move(mesh));
    gltf::Node node;
    node.name = name_;
    node.mesh = 0;
    doc.nodes.push_back(node);
    return doc;
  }

  size_t triangle_count() const {
    size_t n = 0;
    for (const auto& p : primitives_) n += p.triangles.size();
    return n;
  }

 private:
  std::string name_;
  std::vector<gltf::Material> palette_;
  std::vector<gltf::Primitive> primitives_;
};

bool write_environment(const Environment& env, const std::filesystem::path& file) {
  if (!gltf::write_glb(file.string(), env.document())) return false;
  std::cout << "wrote " << file.string() << " (" << env.triangle_count() << " triangles)\n";
  return true;
}

// ---------------------------------------------------------------------------
// Mine drift
//
// A drill-and-blast drift: vertical rock walls to the springline, a circular shotcrete arch
// above, a gravel floor. The wall relief is fractal noise over (x, s), s the arc length round
// the profile, so it has no seam where walls meet the arch; a sawtooth along x imitates the
// overbreak of 3.6 m blast rounds. Walls and arch reach below the floor and past the face so
// no gap shows at their joints.
// ---------------------------------------------------------------------------

constexpr std::uint64_t kMineSeed = 0x4D494E45;  // "MINE"
constexpr double kMineOpenX_m = -5.0;            // open end behind the sensor
constexpr double kMineFaceX_m = 75.0;            // mean position of the blasted face
constexpr double kMineWallEndX_m = 75.5;         // walls run on behind the face
constexpr double kMineHalfWidth_m = 2.5;
constexpr double kMineSpringlineZ_m = 3.0;  // vertical walls meet the arch
constexpr double kMineCrownZ_m = 4.5;
constexpr double kMineWallFootZ_m = -0.2;  // walls reach under the floor
constexpr double kMineGrid_m = 0.25;
constexpr double kRockRelief_m = 0.15;      // fractal part of the rock relief
constexpr double kBlastRelief_m = 0.04;     // overbreak sawtooth of the blast rounds
constexpr double kBlastRound_m = 3.6;
constexpr double kShotcreteRelief_m = 0.03;  // sprayed concrete smooths the rock
constexpr double kShotcreteBlend_m = 0.75;   // arc length over which the arch turns smooth
constexpr double kGravelRelief_m = 0.02;     // keeps the floor within ±0.03 m of z = 0
constexpr double kFloorBeyondWall_m = 0.35;  // floor reaches under the wall relief

// Arch through both springlines and the crown: radius and centre height.
constexpr double kArchRise_m = kMineCrownZ_m - kMineSpringlineZ_m;
constexpr double kArchRadius_m = (kMineHalfWidth_m * kMineHalfWidth_m + kArchRise_m * kArchRise_m) / (2.0 * kArchRise_m);
constexpr double kArchCentreZ_m = kMineCrownZ_m - kArchRadius_m;

struct Niche {
  double side;  // +1: left wall (+y), -1: right wall (-y)
  double x0_m, x1_m;
  double depth_m;
  double height_m;
};
// Two refuge / cable niches, one per wall; the rock pile lies between them.
constexpr Niche kNiches[] = {{+1.0, 22.0, 25.5, 1.8, 2.6}, {-1.0, 50.0, 53.0, 1.5, 2.4}};
constexpr double kNicheRamp_m = 0.8;

// How far the wall on `side` is pushed outwards at (x, z) by the niches.
double niche_depth_m(double side, double x, double z) {
  double depth = 0.0;
  for (const Niche& n : kNiches) {
    if (n.side != side) continue;
    const double across = plateau(x, n.x0_m, n.x1_m, kNicheRamp_m);
    const double up = 1.0 - smoothstep(n.height_m - 0.2, kMineSpringlineZ_m, z);
    depth = std::max(depth, n.depth_m * across * up);
  }
  return depth;
}

enum class Band { kRightWall, kArch, kLeftWall };

struct ProfileSample {
  double y_m, z_m;      // undisplaced profile point
  double ny, nz;        // unit normal into the drift
  double s_m;           // arc length from the right wall's foot
  double arch_depth_m;  // arc length from the nearer springline (0 on the walls)
  Band band;            // of the cell above (towards larger s)
  double side;          // wall side for niches: -1 right, +1 left, 0 arch
};

std::vector<ProfileSample> mine_profile() {
  const double wall_m = kMineSpringlineZ_m - kMineWallFootZ_m;
  const int wall_cells = static_cast<int>(std::ceil(wall_m / kMineGrid_m));
  const double theta0 = std::acos(kMineHalfWidth_m / kArchRadius_m);  // springline angle
  const double arch_m = kArchRadius_m * (kPi - 2.0 * theta0);
  const int arch_cells = static_cast<int>(std::ceil(arch_m / kMineGrid_m));
  const double w = kMineHalfWidth_m;

  std::vector<ProfileSample> rows;
  for (int k = 0; k < wall_cells; ++k) {  // right wall, upwards
    const double z = kMineWallFootZ_m + wall_m * k / wall_cells;
    rows.push_back({-w, z, 1.0, 0.0, 0.0, 0.0, Band::kRightWall, -1.0});
  }
  for (int k = 0; k <= arch_cells; ++k) {  // arch, right springline over the crown to the left
    const double phi = (kPi - theta0) - (kPi - 2.0 * theta0) * k / arch_cells;
    const double depth = std::min(k, arch_cells - k) * arch_m / arch_cells;
    rows.push_back({kArchRadius_m * std::cos(phi), kArchCentreZ_m + kArchRadius_m * std::sin(phi), -std::cos(phi),
                    -std::sin(phi), 0.0, depth, Band::kArch, 0.0});
  }
  // The springline vertices sit on the kink: give them the mean of both normals, and mark the
  // left one as the start of the left wall's band.
  auto blend = [](ProfileSample& s, double wall_ny) {
    const double ny = s.ny + wall_ny, nz = s.nz;
    const double len = std::hypot(ny, nz);
    s.ny = ny / len;
    s.nz = nz / len;
  };
  blend(rows[static_cast<size_t>(wall_cells)], 1.0);
  blend(rows.back(), -1.0);
  rows.back().band = Band::kLeftWall;
  for (int k = 1; k <= wall_cells; ++k) {  // left wall, downwards
    const double z = kMineSpringlineZ_m - wall_m * k / wall_cells;
    rows.push_back({w, z, -1.0, 0.0, 0.0, 0.0, Band::kLeftWall, 1.0});
  }
  for (size_t k = 1; k < rows.size(); ++k) {
    rows[k].s_m = rows[k - 1].s_m + std::hypot(rows[k].y_m - rows[k - 1].y_m, rows[k].z_m - rows[k - 1].z_m);
  }
  return rows;
}

// Relief of walls and arch along the inward normal at (x, s).
double mine_relief_m(double x, const ProfileSample& row) {
  const double fractal = kRockRelief_m * fbm_2d(x, row.s_m, 1.2, 3, kMineSeed + 10);
  const double round_phase = (x - kMineOpenX_m) / kBlastRound_m;
  const double blast = kBlastRelief_m * (2.0 * (round_phase - std::floor(round_phase)) - 1.0);
  const double rock = fractal + blast;
  const double shotcrete = kShotcreteRelief_m * fbm_2d(x, row.s_m, 0.8, 2, kMineSeed + 20);
  // Walls have arch_depth 0, so they keep the full rock relief; so do the springline vertices.
  return lerp(rock, shotcrete, smoothstep(0.0, kShotcreteBlend_m, row.arch_depth_m));
}

double mine_floor_half_width_m(double side, double x) {
  return kMineHalfWidth_m + kFloorBeyondWall_m + niche_depth_m(side, x, 0.0);
}

void add_mine_shell(Environment& env) {
  const int rock = env.material("rock"), shotcrete = env.material("shotcrete"), gravel = env.material("gravel");
  const int x_cells = static_cast<int>(std::lround((kMineWallEndX_m - kMineOpenX_m) / kMineGrid_m));
  auto x_at = [&](int j) { return kMineOpenX_m + (kMineWallEndX_m - kMineOpenX_m) * j / x_cells; };

  // Walls and arch: u runs round the profile, v along x, so cross(dP/ds, dP/dx) points inwards.
  const std::vector<ProfileSample> profile = mine_profile();
  Grid walls{static_cast<int>(profile.size()) - 1, x_cells};
  auto wall_point = [&](int i, int j) {
    const ProfileSample& row = profile[static_cast<size_t>(i)];
    const double x = x_at(j);
    const double d = mine_relief_m(x, row) - (row.side != 0.0 ? niche_depth_m(row.side, x, row.z_m) : 0.0);
    return Vec3{x, row.y_m + d * row.ny, row.z_m + d * row.nz};
  };
  auto wall_material = [&](int i, int) { return profile[static_cast<size_t>(i)].band == Band::kArch ? shotcrete : rock; };
  env.add(grid_part(walls, wall_point, wall_material));

  // Floor: u along x, v across from right to left, so the normal points up. Its width follows
  // the niches so their floor is gravel too.
  constexpr int kFloorAcrossCells = 22;
  Grid floor{x_cells, kFloorAcrossCells};
  auto floor_point = [&](int i, int j) {
    const double x = x_at(i);
    const double y = lerp(-mine_floor_half_width_m(-1.0, x), mine_floor_half_width_m(1.0, x),
                          static_cast<double>(j) / kFloorAcrossCells);
    return Vec3{x, y, kGravelRelief_m * fbm_2d(x, y, 0.4, 2, kMineSeed + 30)};
  };
  env.add(grid_part(floor, floor_point, gravel));

  // Blasted face: u up, v towards +y, so the normal points to -x (back at the sensor). It is
  // larger than the profile; its rim hides behind the walls.
  const double face_half_width_m = kMineHalfWidth_m + 0.5;
  const double face_top_m = kMineCrownZ_m + 0.3;
  const int face_up_cells = static_cast<int>(std::ceil((face_top_m - kMineWallFootZ_m) / kMineGrid_m));
  const int face_across_cells = static_cast<int>(std::ceil(2.0 * face_half_width_m / kMineGrid_m));
  Grid face{face_up_cells, face_across_cells};
  auto face_point = [&](int i, int j) {
    const double z = lerp(kMineWallFootZ_m, face_top_m, static_cast<double>(i) / face_up_cells);
    const double y = lerp(-face_half_width_m, face_half_width_m, static_cast<double>(j) / face_across_cells);
    const double relief = 0.15 * fbm_3d({0.0, y, z}, 0.9, 3, kMineSeed + 40);
    return Vec3{kMineFaceX_m + relief, y, z};
  };
  env.add(grid_part(face, face_point, rock));
}

// Roof height of the undisplaced arch at lateral position y.
double mine_arch_z_m(double y) {
  return kArchCentreZ_m + std::sqrt(kArchRadius_m * kArchRadius_m - y * y);
}

void add_mine_services(Environment& env) {
  const int metal = env.material("metal");
  const Vec3 along_x{1.0, 0.0, 0.0};
  const Vec3 up{0.0, 0.0, 1.0};

  // Ventilation duct high on the left, hung every 3 m, sagging a little between hangers.
  constexpr double kDuctY_m = 1.5, kDuctZ_m = 3.35, kDuctRadius_m = 0.4;
  constexpr double kDuctStartX_m = kMineOpenX_m, kDuctEndX_m = 73.5, kHangerSpacing_m = 3.0, kDuctSag_m = 0.04;
  {
    std::vector<Ring> rings;
    const int cells = static_cast<int>(std::lround((kDuctEndX_m - kDuctStartX_m) / 0.5));
    for (int k = 0; k <= cells; ++k) {
      const double x = lerp(kDuctStartX_m, kDuctEndX_m, static_cast<double>(k) / cells);
      const double sag = kDuctSag_m * std::pow(std::sin(kPi * x / kHangerSpacing_m), 2);
      rings.push_back({x - kDuctStartX_m, kDuctRadius_m, Vec3{0.0, 0.0, -sag}});
    }
    env.add(tube(make_axis({kDuctStartX_m, kDuctY_m, kDuctZ_m}, along_x, up), rings, 24, metal));
  }
  // Flanges at the joints (on the hangers, where the duct does not sag) and the hanger rods.
  for (int k = -1; k * kHangerSpacing_m < kDuctEndX_m; ++k) {
    const double x = k * kHangerSpacing_m;
    env.add(cylinder({x - 0.03, kDuctY_m, kDuctZ_m}, {x + 0.03, kDuctY_m, kDuctZ_m}, kDuctRadius_m + 0.03, 24, metal));
    env.add(cylinder({x, kDuctY_m, kDuctZ_m + kDuctRadius_m - 0.02}, {x, kDuctY_m, mine_arch_z_m(kDuctY_m) + 0.1}, 0.012,
                     6, metal));
  }

  // Pipes and cables on the right wall, clear of its relief (it reaches y = -2.31 at most).
  struct Line {
    double y_m, z_m, radius_m, sag_m, hook_spacing_m;
    int segments;
  };
  constexpr Line kLines[] = {
      {-2.12, 1.90, 0.050, 0.00, 6.0, 12},  // water pipe
      {-2.14, 2.12, 0.040, 0.00, 6.0, 12},  // compressed air
      {-2.18, 2.38, 0.025, 0.05, 2.0, 8},   // power cable, hung on hooks
      {-2.18, 2.48, 0.020, 0.05, 2.0, 8},   // signal cable
  };
  constexpr double kLineStartX_m = kMineOpenX_m, kLineEndX_m = 74.0;
  for (const Line& line : kLines) {
    std::vector<Ring> rings;
    const double step = line.sag_m > 0.0 ? 0.5 : line.hook_spacing_m;
    const int cells = static_cast<int>(std::lround((kLineEndX_m - kLineStartX_m) / step));
    for (int k = 0; k <= cells; ++k) {
      const double x = lerp(kLineStartX_m, kLineEndX_m, static_cast<double>(k) / cells);
      const double u = (x - kLineStartX_m) / line.hook_spacing_m;
      const double f = u - std::floor(u);
      rings.push_back({x - kLineStartX_m, line.radius_m, Vec3{0.0, 0.0, -4.0 * line.sag_m * f * (1.0 - f)}});
    }
    env.add(tube(make_axis({kLineStartX_m, line.y_m, line.z_m}, along_x, up), rings, line.segments, metal));
  }
}

void add_mine_rocks(Environment& env) {
  const int rock = env.material("rock");
  // A muck pile against the right wall beyond x = 40 m (clear of the scenes' people), its lower
  // half sunk below the floor; it reaches y ≈ -1.3 m and 0.76 m high.
  env.add(blob({42.0, -2.1, -0.25}, {1.5, 0.9, 1.0}, 20, 10, 0.18, 0.6, kMineSeed + 50, rock));
  // Loose boulders at the foot of both walls; they keep |y| > 1.85 m, so the middle of the drift
  // stays free for people.
  for (int k = 0; k < 10; ++k) {
    const double x = 4.0 + 6.5 * k + 3.0 * draw(kMineSeed + 60, k, 0, 0);
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    const double radius = 0.12 + 0.18 * draw(kMineSeed + 60, k, 0, 1);
    const double y = side * (kMineHalfWidth_m - 0.1 - 0.85 * radius);
    env.add(blob({x, y, 0.35 * radius}, {radius, 0.85 * radius, 0.7 * radius}, 10, 6, 0.25, 0.3,
                 kMineSeed + 61 + static_cast<std::uint64_t>(k), rock));
  }
}

bool write_mine(const std::filesystem::path& file) {
  Environment env("mine", {make_material("rock", {0.20f, 0.18f, 0.16f}, 0.0f, 0.95f),
                           make_material("shotcrete", {0.40f, 0.39f, 0.36f}, 0.0f, 0.9f),
                           make_material("gravel", {0.26f, 0.24f, 0.21f}, 0.0f, 1.0f),
                           make_material("metal", {0.56f, 0.57f, 0.58f}, 1.0f, 0.45f)});
  add_mine_shell(env);
  add_mine_services(env);
  add_mine_rocks(env);
  return write_environment(env, file);
}

// ---------------------------------------------------------------------------
// Car wash
//
// A concrete hall with 0.25 m walls and roof as closed slabs (their outward faces are the
// room's inner faces), a wet floor at z = 0, a rollover gantry on floor rails around x = 10.
// The lane |y| < 1.5 m stays clear for x in [2, 9] and [12, 20]: brushes are at the sides
// (or overhead) and the gantry spans x in [9.2, 11.8].
// ---------------------------------------------------------------------------

constexpr std::uint64_t kCarwashSeed = 0x43415257;  // "CARW"
constexpr double kHallX0_m = 2.0, kHallX1_m = 22.0, kHallHalfWidth_m = 4.0, kHallHeight_m = 5.0;
constexpr double kHallWall_m = 0.25;
constexpr double kApronX_m = -4.0;  // the wet floor runs out of the door, under the sensor
constexpr double kDoorHalfWidth_m = 2.75, kDoorHeight_m = 4.3;
constexpr double kDrainX_m = 16.0, kDrainHalfWidth_m = 0.15;

void add_carwash_hall(Environment& env) {
  const int concrete = env.material("concrete"), wet = env.material("wet"), metal = env.material("metal");
  const double w = kHallHalfWidth_m, t = kHallWall_m;
  env.add(box({kHallX0_m, w, 0.0}, {kHallX1_m, w + t, kHallHeight_m}, concrete));    // left wall
  env.add(box({kHallX0_m, -w - t, 0.0}, {kHallX1_m, -w, kHallHeight_m}, concrete));  // right wall
  env.add(box({kHallX1_m, -w - t, 0.0}, {kHallX1_m + t, w + t, kHallHeight_m}, concrete));  // back wall
  // Front wall around the door.
  env.add(box({kHallX0_m - t, kDoorHalfWidth_m, 0.0}, {kHallX0_m, w + t, kHallHeight_m}, concrete));
  env.add(box({kHallX0_m - t, -w - t, 0.0}, {kHallX0_m, -kDoorHalfWidth_m, kHallHeight_m}, concrete));
  env.add(box({kHallX0_m - t, -kDoorHalfWidth_m, kDoorHeight_m}, {kHallX0_m, kDoorHalfWidth_m, kHallHeight_m}, concrete));
  env.add(box({kHallX0_m - t, -w - t, kHallHeight_m}, {kHallX1_m + t, w + t, kHallHeight_m + t}, concrete));  // roof

  // Wet floor from the apron to the back wall, cut by the flush drain grate across the bay.
  // Faint ripples (±2 mm) only shade the camera image; the floor stays at z = 0 for people.
  auto floor_patch = [&](double x0, double x1) {
    const int x_cells = static_cast<int>(std::ceil((x1 - x0) / 0.5));
    constexpr int kAcrossCells = 17;
    auto point = [&](int i, int j) {
      const double x = lerp(x0, x1, static_cast<double>(i) / x_cells);
      const double y = lerp(-w - t, w + t, static_cast<double>(j) / kAcrossCells);
      return Vec3{x, y, 0.0};
    };
    env.add(grid_part(Grid{x_cells, kAcrossCells}, point, wet));
  };
  floor_patch(kApronX_m, kDrainX_m - kDrainHalfWidth_m);
  floor_patch(kDrainX_m + kDrainHalfWidth_m, kHallX1_m + t);
  {
    Part grate;
    add_convex_face(grate,
                    {{kDrainX_m - kDrainHalfWidth_m, -w, 0.0}, {kDrainX_m + kDrainHalfWidth_m, -w, 0.0},
                     {kDrainX_m + kDrainHalfWidth_m, w, 0.0}, {kDrainX_m - kDrainHalfWidth_m, w, 0.0}},
                    {kDrainX_m, 0.0, -1.0}, metal);
    env.add(grate);
  }

  // Closed roller door at the back (a strong specular reflector, as in real halls) and its
  // roll housing.
  const double door_x = kHallX1_m - 0.08;
  for (int slat = 0; slat < 21; ++slat) {  // ribbed slats
    const double z0 = kDoorHeight_m * slat / 21.0, z1 = kDoorHeight_m * (slat + 1) / 21.0;
    env.add(box({door_x - (slat % 2 == 0 ? 0.03 : 0.0), -kDoorHalfWidth_m, z0}, {kHallX1_m, kDoorHalfWidth_m, z1}, metal));
  }
  env.add(cylinder({kHallX1_m - 0.3, -kDoorHalfWidth_m - 0.2, kDoorHeight_m + 0.3},
                   {kHallX1_m - 0.3, kDoorHalfWidth_m + 0.2, kDoorHeight_m + 0.3}, 0.28, 24, metal));
}

// A rotating wash brush: a fibre cylinder (radius modulated by its fibre bundles) on a shaft.
Part brush(Vec3 start, Vec3 end, double radius_m, std::uint64_t seed, int material) {
  const Axis axis = make_axis(start, end - start);
  const double len = length(end - start);
  std::vector<Ring> rings;
  const int cells = static_cast<int>(std::ceil(len / 0.15));
  for (int k = 0; k <= cells; ++k) rings.push_back({len * k / cells, radius_m});
  auto fibres = [&](Vec3 p) {
    const Vec3 radial = p - axis.origin - dot(p - axis.origin, axis.along) * axis.along;
    const double phi = std::atan2(dot(radial, axis.e2), dot(radial, axis.e1));
    return 1.0 + 0.05 * std::cos(12.0 * phi) + 0.05 * fbm_3d(p, 0.25, 2, seed);
  };
  return tube(axis, rings, 36, material, fibres);
}

void add_carwash_gantry(Environment& env) {
  const int metal = env.material("metal"), fabric = env.material("fabric");
  constexpr double kFrontX_m = 9.3, kRearX_m = 11.7, kPostY_m = 3.7, kPost_m = 0.25;
  constexpr double kBeamZ0_m = 4.2, kBeamZ1_m = 4.5, kRailZ_m = 0.08;
  constexpr double kSideBrushX_m = 9.85, kSideBrushY_m = 2.55, kTopBrushX_m = 11.0, kTopBrushZ_m = 3.0;
  constexpr double kBrushRadius_m = 0.5;
  const double hp = 0.5 * kPost_m;

  for (const double side : {1.0, -1.0}) {
    const double y = side * kPostY_m;
    env.add(box({6.5, y - 0.06, 0.0}, {14.5, y + 0.06, kRailZ_m}, metal));  // floor rail, between the spray arches
    for (const double x : {kFrontX_m, kRearX_m}) env.add(box({x - hp, y - hp, kRailZ_m}, {x + hp, y + hp, kBeamZ0_m}, metal));
    env.add(box({kFrontX_m - hp, y - hp, kBeamZ0_m}, {kRearX_m + hp, y + hp, kBeamZ1_m}, metal));  // top side beam
  }
  for (const double x : {kFrontX_m, kRearX_m}) {  // cross beams
    env.add(box({x - hp, -kPostY_m + hp, kBeamZ0_m}, {x + hp, kPostY_m - hp, kBeamZ1_m}, metal));
  }
  env.add(box({kSideBrushX_m - 0.1, -kPostY_m + hp, kBeamZ0_m + 0.05}, {kSideBrushX_m + 0.1, kPostY_m - hp, kBeamZ1_m - 0.05},
              metal));  // trolley beam of the side brushes
  env.add(box({9.6, kPostY_m - hp + 0.01, 1.0}, {11.4, kPostY_m + hp - 0.01, 2.2}, metal));  // control cabinet

  // Side brushes hang from the trolley beam.
  for (const double side : {1.0, -1.0}) {
    const double y = side * kSideBrushY_m;
    env.add(brush({kSideBrushX_m, y, 0.15}, {kSideBrushX_m, y, 3.5}, kBrushRadius_m,
                  kCarwashSeed + (side > 0 ? 1u : 2u), fabric));
    env.add(cylinder({kSideBrushX_m, y, 3.45}, {kSideBrushX_m, y, kBeamZ0_m + 0.1}, 0.05, 12, metal));  // shaft
    env.add(box({kSideBrushX_m - 0.15, y - 0.15, 3.6}, {kSideBrushX_m + 0.15, y + 0.15, 3.95}, metal));  // motor
  }
  // Top brush across the bay, its axle hung from the side beams; the motor sits on the left.
  env.add(brush({kTopBrushX_m, -2.9, kTopBrushZ_m}, {kTopBrushX_m, 2.9, kTopBrushZ_m}, kBrushRadius_m, kCarwashSeed + 3,
                fabric));
  env.add(cylinder({kTopBrushX_m, -3.65, kTopBrushZ_m}, {kTopBrushX_m, 3.65, kTopBrushZ_m}, 0.05, 12, metal));
  env.add(cylinder({kTopBrushX_m, 2.95, kTopBrushZ_m}, {kTopBrushX_m, 3.45, kTopBrushZ_m}, 0.16, 16, metal));
  for (const double side : {1.0, -1.0}) {
    const double y = side * 3.65;
    env.add(box({kTopBrushX_m - 0.05, y - 0.05, kTopBrushZ_m - 0.1}, {kTopBrushX_m + 0.05, y + 0.05, kBeamZ0_m}, metal));
  }
}

void add_carwash_pipes(Environment& env) {
  const int metal = env.material("metal");
  // Supply pipes along both walls.
  constexpr double kPipeX0_m = 2.3, kPipeX1_m = 21.7;
  env.add(cylinder({kPipeX0_m, 3.88, 1.2}, {kPipeX1_m, 3.88, 1.2}, 0.05, 16, metal));
  env.add(cylinder({kPipeX0_m, 3.91, 2.6}, {kPipeX1_m, 3.91, 2.6}, 0.03, 12, metal));
  env.add(cylinder({kPipeX0_m, -3.88, 1.2}, {kPipeX1_m, -3.88, 1.2}, 0.05, 16, metal));
  // Spray arches (pre-wash and rinse): pipe portals over the lane, 4 m up.
  for (const double x : {5.5, 19.0}) {
    for (const double side : {1.0, -1.0}) {
      env.add(cylinder({x, side * 3.75, 0.0}, {x, side * 3.75, 4.04}, 0.04, 12, metal));
      for (int k = 0; k < 8; ++k) {  // nozzles on the uprights
        const double z = 0.5 + 0.45 * k;
        env.add(cylinder({x, side * 3.75, z}, {x, side * 3.62, z}, 0.015, 6, metal));
      }
    }
    env.add(cylinder({x, -3.79, 4.0}, {x, 3.79, 4.0}, 0.04, 12, metal));
  }
}

bool write_carwash(const std::filesystem::path& file) {
  Environment env("carwash", {make_material("concrete", {0.46f, 0.45f, 0.42f}, 0.0f, 0.85f),
                              make_material("wet", {0.10f, 0.10f, 0.11f}, 0.0f, 0.12f),
                              make_material("metal", {0.62f, 0.64f, 0.66f}, 1.0f, 0.35f),
                              make_material("fabric", {0.10f, 0.25f, 0.70f}, 0.0f, 1.0f)});
  add_carwash_hall(env);
  add_carwash_gantry(env);
  add_carwash_pipes(env);
  return write_environment(env, file);
}

// ---------------------------------------------------------------------------
// Construction tent
//
// Fabric slabs (2 cm, closed) on aluminium arches every 4 m: vertical walls to the eaves at
// 3.5 m, a gabled roof to the ridge at 5.5 m. Between the arches the fabric sags slightly
// (zero on the arches, where the frame holds it). The front gable has a 5 m x 4 m entrance.
// ---------------------------------------------------------------------------

constexpr double kTentLength_m = 20.0, kTentHalfWidth_m = 6.0, kEaveZ_m = 3.5, kRidgeZ_m = 5.5;
constexpr double kArchSpacing_m = 4.0;
constexpr double kFabric_m = 0.02;
constexpr double kRoofOverhang_m = 0.1;
constexpr double kEntranceHalfWidth_m = 2.5, kEntranceHeight_m = 4.0;

double tent_roof_z_m(double y) { return kEaveZ_m + (kRidgeZ_m - kEaveZ_m) * (1.0 - std::fabs(y) / kTentHalfWidth_m); }
double arch_sag(double x) { return std::pow(std::sin(kPi * x / kArchSpacing_m), 2); }

// One gable panel at x over y in [y0, y1], from z_lo up to just under the roof.
Part gable_panel(double x, double y0, double y1, double z_lo, int material) {
  const int y_cells = static_cast<int>(std::lround((y1 - y0) / 0.5));
  const int z_cells = static_cast<int>(std::ceil((tent_roof_z_m(0.0) - z_lo) / 0.5));
  auto point = [&](int i, int j) {
    const double y = lerp(y0, y1, static_cast<double>(i) / y_cells);
    const double z_top = tent_roof_z_m(y) - kFabric_m;
    return Vec3{x, y, lerp(z_lo, z_top, static_cast<double>(j) / z_cells)};
  };
  return sheet_part(y_cells, z_cells, point, kFabric_m, material);
}

void add_tent_shell(Environment& env) {
  const int fabric = env.material("fabric"), gravel = env.material("gravel");
  const int x_cells = static_cast<int>(std::lround(kTentLength_m / 0.5));

  // Side walls, pegged at the ground and tied to the eave beam; they bow in between arches.
  for (const double side : {1.0, -1.0}) {
    constexpr int kZCells = 7;
    const double top = kEaveZ_m - kFabric_m;
    auto point = [&](int i, int j) {
      const double x = kTentLength_m * i / x_cells;
      const double z = top * j / kZCells;
      const double bow = 0.04 * arch_sag(x) * std::sin(kPi * z / top);
      return Vec3{x, side * (kTentHalfWidth_m - bow), z};
    };
    env.add(sheet_part(x_cells, kZCells, point, kFabric_m, fabric));
  }
  // Roof planes from the eave overhang to the ridge, sagging between the rafters.
  for (const double side : {1.0, -1.0}) {
    constexpr int kSlopeCells = 13;
    const double rise = kRidgeZ_m - kEaveZ_m;
    const Vec3 outward = normalized({side * rise / kTentHalfWidth_m, 0.0, 1.0});
    const double x0 = -kRoofOverhang_m, x1 = kTentLength_m + kRoofOverhang_m;
    const int cells = static_cast<int>(std::lround((x1 - x0) / 0.5));
    auto point = [&](int i, int j) {
      const double x = lerp(x0, x1, static_cast<double>(i) / cells);
      const double f = static_cast<double>(j) / kSlopeCells;
      const double y = side * lerp(kTentHalfWidth_m + kRoofOverhang_m, 0.0, f);
      const double sag = 0.06 * arch_sag(x) * std::sin(kPi * f);
      return Vec3{x, y, tent_roof_z_m(y)} - sag * outward;
    };
    env.add(sheet_part(cells, kSlopeCells, point, kFabric_m, fabric));
  }
  // Gables: the back one whole, the front one round the entrance.
  env.add(gable_panel(kTentLength_m, -kTentHalfWidth_m, kTentHalfWidth_m, 0.0, fabric));
  env.add(gable_panel(0.0, kEntranceHalfWidth_m, kTentHalfWidth_m, 0.0, fabric));
  env.add(gable_panel(0.0, -kTentHalfWidth_m, -kEntranceHalfWidth_m, 0.0, fabric));
  env.add(gable_panel(0.0, -kEntranceHalfWidth_m, kEntranceHalfWidth_m, kEntranceHeight_m, fabric));

  // Gravel floor, in and around the tent, flat at z = 0 (±1 cm).
  constexpr double kFloorX0_m = -5.0, kFloorX1_m = 22.0, kFloorHalfWidth_m = 7.0;
  const int fx = static_cast<int>(std::lround((kFloorX1_m - kFloorX0_m) / 0.5));
  const int fy = static_cast<int>(std::lround(2.0 * kFloorHalfWidth_m / 0.5));
  auto floor_point = [&](int i, int j) {
    const double x = lerp(kFloorX0_m, kFloorX1_m, static_cast<double>(i) / fx);
    const double y = lerp(-kFloorHalfWidth_m, kFloorHalfWidth_m, static_cast<double>(j) / fy);
    return Vec3{x, y, 0.01 * fbm_2d(x, y, 0.5, 2, 0x54454E54)};
  };
  env.add(grid_part(Grid{fx, fy}, floor_point, gravel));
}

void add_tent_frame(Environment& env) {
  const int metal = env.material("metal");
  constexpr double kPostY_m = kTentHalfWidth_m - 0.12, kDepth_m = 0.2, kThick_m = 0.1;
  const double rise = kRidgeZ_m - kEaveZ_m;
  const double post_top = kEaveZ_m - 0.1;
  std::vector<double> arches;
  for (int k = 0; k * kArchSpacing_m <= kTentLength_m; ++k) arches.push_back(k * kArchSpacing_m);
  arches.front() += 0.08;  // gable arches stand just inside the gable fabric
  arches.back() -= 0.08;
  for (const double x : arches) {
    for (const double side : {1.0, -1.0}) {
      const double y = side * kPostY_m;
      env.add(box({x - 0.5 * kThick_m, y - 0.5 * kDepth_m, 0.0}, {x + 0.5 * kThick_m, y + 0.5 * kDepth_m, post_top}, metal));
      // Rafter just under the roof fabric, from the post head to the ridge.
      const Vec3 outward = normalized({side * rise / kTentHalfWidth_m, 0.0, 1.0});
      const double below = 0.5 * kFabric_m + 0.02 + 0.5 * kDepth_m;
      const Vec3 eave = Vec3{x, y, tent_roof_z_m(y)} - below * outward;
      const Vec3 ridge = Vec3{x, 0.0, kRidgeZ_m} - below * outward;
      env.add(beam(eave, ridge, kThick_m, kDepth_m, outward, metal));
    }
  }
  // Eave beams, ridge beam and one purlin per roof side along the tent.
  const double x0 = arches.front(), x1 = arches.back();
  for (const double side : {1.0, -1.0}) {
    env.add(box({x0, side * kPostY_m - 0.05, post_top - 0.12}, {x1, side * kPostY_m + 0.05, post_top}, metal));
    const double y = side * 3.0;
    const Vec3 outward = normalized({side * rise / kTentHalfWidth_m, 0.0, 1.0});
    const double below = 0.5 * kFabric_m + 0.02 + kDepth_m + 0.04;
    const Vec3 a = Vec3{x0, y, tent_roof_z_m(y)} - below * outward, b = Vec3{x1, y, tent_roof_z_m(y)} - below * outward;
    env.add(beam(a, b, 0.06, 0.08, outward, metal));
  }
  env.add(box({x0, -0.05, kRidgeZ_m - 0.5 * kFabric_m - 0.4}, {x1, 0.05, kRidgeZ_m - 0.5 * kFabric_m - 0.25}, metal));
  // Entrance frame.
  for (const double side : {1.0, -1.0}) {
    const double y = side * (kEntranceHalfWidth_m + 0.05);
    env.add(box({0.03, y - 0.05, 0.0}, {0.13, y + 0.05, kEntranceHeight_m}, metal));
  }
  env.add(box({0.03, -kEntranceHalfWidth_m - 0.1, kEntranceHeight_m}, {0.13, kEntranceHalfWidth_m + 0.1, kEntranceHeight_m + 0.1},
              metal));
}

// A EUR pallet (1.2 m x 0.8 m x 0.144 m) with its lower corner at `corner`, long side along x.
void add_pallet(Environment& env, Vec3 corner, int material) {
  const Vec3 c = corner;
  auto board = [&](double x0, double y0, double z0, double x1, double y1, double z1) {
    env.add(box(c + Vec3{x0, y0, z0}, c + Vec3{x1, y1, z1}, material));
  };
  for (const double y : {0.0, 0.35, 0.70}) board(0.0, y, 0.0, 1.2, y + 0.10, 0.022);  // bottom boards
  for (const double x : {0.0, 0.5275, 1.055}) {
    for (const double y : {0.0, 0.35, 0.70}) board(x, y, 0.022, x + 0.145, y + 0.10, 0.100);  // blocks
    board(x, 0.0, 0.100, x + 0.145, 0.8, 0.122);  // stringer boards
  }
  for (int k = 0; k < 5; ++k) {  // top deck boards
    const double y = 0.0 + k * (0.8 - 0.1) / 4.0;
    board(0.0, y, 0.122, 1.2, y + 0.10, 0.144);
  }
}

void add_tent_props(Environment& env) {
  const int concrete = env.material("concrete"), wood = env.material("wood");
  // Interlocking concrete blocks (1.6 x 0.8 x 0.8 m) stacked two high by the right wall, and
  // one by the entrance. Props keep |y| > 3 m and leave x > 12 m on the right free for the
  // wheel loader the scenes park there.
  constexpr double kBlockLength_m = 1.6, kBlockSide_m = 0.8, kGap_m = 0.02, kStackX_m = 8.4;
  for (int k = 0; k < 3; ++k) {
    const double y0 = -5.5 + k * (kBlockSide_m + kGap_m);
    env.add(box({kStackX_m, y0, 0.0}, {kStackX_m + kBlockLength_m, y0 + kBlockSide_m, kBlockSide_m}, concrete));
  }
  for (int k = 0; k < 2; ++k) {
    const double y0 = -5.1 + k * (kBlockSide_m + kGap_m);
    env.add(box({kStackX_m, y0, kBlockSide_m + kGap_m},
                {kStackX_m + kBlockLength_m, y0 + kBlockSide_m, 2.0 * kBlockSide_m + kGap_m}, concrete));
  }
  env.add(box({2.5, -5.4, 0.0}, {2.5 + kBlockLength_m, -5.4 + kBlockSide_m, kBlockSide_m}, concrete));
  // Pallet stacks by the left wall.
  constexpr double kPallet_m = 0.144;
  for (int k = 0; k < 8; ++k) add_pallet(env, {16.0, 4.6, k * (kPallet_m + 0.001)}, wood);
  for (int k = 0; k < 5; ++k) add_pallet(env, {3.5, 4.8, k * (kPallet_m + 0.001)}, wood);
}

bool write_tent(const std::filesystem::path& file) {
  Environment env("tent", {make_material("fabric", {0.82f, 0.82f, 0.78f}, 0.0f, 0.9f),
                           make_material("gravel", {0.30f, 0.28f, 0.24f}, 0.0f, 1.0f),
                           make_material("metal", {0.70f, 0.72f, 0.75f}, 1.0f, 0.4f),
                           make_material("concrete", {0.50f, 0.49f, 0.46f}, 0.0f, 0.85f),
                           make_material("wood", {0.52f, 0.40f, 0.24f}, 0.0f, 0.9f)});
  add_tent_shell(env);
  add_tent_frame(env);
  add_tent_props(env);
  return write_environment(env, file);
}

// ---------------------------------------------------------------------------
// Forest
//
// Ground: fractal height noise, soft-clipped to ±0.3 m and faded out towards a path |y| < 3 m
// that stays within ±1.5 cm of z = 0. Trees on a jittered 4 m grid (one or none per cell),
// bushes on a jittered 5 m grid, both off the path; a few small bushes at its edge.
// ---------------------------------------------------------------------------

constexpr std::uint64_t kForestSeed = 0x464F5245;  // "FORE"
constexpr double kForestX0_m = -5.0, kForestX1_m = 75.0, kForestHalfWidth_m = 25.0;
constexpr double kForestGrid_m = 0.5;
constexpr double kPathHalfWidth_m = 3.0;     // people stand here at z = 0
constexpr double kPathFade_m = 3.0;          // the relief fades in over this much beyond the path
constexpr double kTrunkClearance_m = 3.5;    // no trunk closer to the path centre line
constexpr double kTreeCell_m = 4.0, kTreeProbability = 0.62;
constexpr double kBushCell_m = 5.0, kBushProbability = 0.62;

double forest_ground_z_m(double x, double y) {
  const double away = smoothstep(kPathHalfWidth_m, kPathHalfWidth_m + kPathFade_m, std::fabs(y));
  const double relief = 0.3 * std::tanh(1.6 * fbm_2d(x, y, 5.0, 4, kForestSeed + 1));
  const double path = 0.015 * fbm_2d(x, y, 0.7, 2, kForestSeed + 2);
  return away * relief + (1.0 - away) * path;
}

struct Trunk {
  double x_m, y_m, radius_m;
};

void add_forest_ground(Environment& env) {
  const int ground = env.material("ground");
  const int x_cells = static_cast<int>(std::lround((kForestX1_m - kForestX0_m) / kForestGrid_m));
  const int y_cells = static_cast<int>(std::lround(2.0 * kForestHalfWidth_m / kForestGrid_m));
  auto point = [&](int i, int j) {
    const double x = kForestX0_m + kForestGrid_m * i;
    const double y = -kForestHalfWidth_m + kForestGrid_m * j;  // rows fall on y = ±3 exactly
    return Vec3{x, y, forest_ground_z_m(x, y)};
  };
  env.add(grid_part(Grid{x_cells, y_cells}, point, ground));
}

// One tree: a tapered, slightly leaning trunk with a root flare and bark relief, sunk 0.3 m
// into the ground, ending in a tip; a few thin branches in its upper part.
void add_tree(Environment& env, int index, Trunk trunk, double height_m) {
  const int wood = env.material("wood");
  const std::uint64_t seed = kForestSeed + 100;
  const double base_z = forest_ground_z_m(trunk.x_m, trunk.y_m) - 0.3;
  const double lean_deg = 3.0 * draw(seed, index, 1, 0);
  const double lean_dir = 2.0 * kPi * draw(seed, index, 1, 1);
  const double lean = std::tan(lean_deg * kPi / 180.0);
  const Vec3 lean_per_m{lean * std::cos(lean_dir), lean * std::sin(lean_dir), 0.0};

  auto radius_at = [&](double t) {
    const double above_ground = std::max(0.0, t - 0.3);
    const double flare = 1.0 + 0.35 * std::exp(-above_ground / 0.4);
    return trunk.radius_m * (1.0 - 0.65 * t / height_m) * flare;
  };
  std::vector<double> ts = {0.0, 0.3, 0.6, 1.0, 1.6};
  for (double t = 2.5; t < height_m - 0.5; t += 1.5) ts.push_back(t);
  std::vector<Ring> rings;
  for (const double t : ts) rings.push_back({t, radius_at(t), t * lean_per_m});
  rings.push_back({height_m, 0.0, height_m * lean_per_m});
  auto bark = [&](Vec3 p) { return 1.0 + 0.05 * fbm_3d(p, 0.3, 2, seed + static_cast<std::uint64_t>(index)); };
  env.add(tube(make_axis({trunk.x_m, trunk.y_m, base_z}, {0.0, 0.0, 1.0}), rings, 10, wood, bark));

  const int branches = 2 + static_cast<int>(4.0 * draw(seed, index, 2, 0));
  for (int b = 0; b < branches; ++b) {
    const double t = lerp(0.35, 0.85, draw(seed, index, 3, b)) * height_m;
    const double azimuth = 2.0 * kPi * draw(seed, index, 4, b);
    const double pitch = lerp(15.0, 50.0, draw(seed, index, 5, b)) * kPi / 180.0;
    const double len = lerp(1.0, 2.5, draw(seed, index, 6, b)) * (1.0 - 0.4 * t / height_m);
    const Vec3 dir{std::cos(pitch) * std::cos(azimuth), std::cos(pitch) * std::sin(azimuth), std::sin(pitch)};
    const Vec3 start = Vec3{trunk.x_m, trunk.y_m, base_z + t} + t * lean_per_m;
    const Vec3 tip = start + len * dir;
    if (std::fabs(tip.y) < kPathHalfWidth_m) continue;  // keep the air over the path clear
    const double r = std::max(0.02, 0.35 * radius_at(t));
    env.add(tube(make_axis(start, dir), {{0.0, r}, {0.5 * len, 0.6 * r}, {len, 0.0}}, 5, wood));
  }
}

// A bush: a noisy low-poly ellipsoid, or (one in four) a young spruce cone.
void add_bush(Environment& env, int index, double x, double y, double size_m) {
  const int vegetation = env.material("vegetation");
  const std::uint64_t seed = kForestSeed + 200;
  const double ground = forest_ground_z_m(x, y);
  if (draw(seed, index, 0, 0) < 0.25) {
    const double r = 0.35 * size_m;
    std::vector<Ring> rings = {{0.0, r}, {0.35 * size_m, 0.8 * r}, {0.7 * size_m, 0.45 * r}, {size_m + 0.1, 0.0}};
    auto ragged = [&](Vec3 p) { return 1.0 + 0.3 * fbm_3d(p, 0.2, 2, seed + static_cast<std::uint64_t>(index)); };
    env.add(tube(make_axis({x, y, ground - 0.1}, {0.0, 0.0, 1.0}), rings, 9, vegetation, ragged));
    return;
  }
  const double r = 0.5 * size_m;
  const double stretch = lerp(0.8, 1.2, draw(seed, index, 0, 1));
  const double flat = lerp(0.6, 0.9, draw(seed, index, 0, 2));
  env.add(blob({x, y, ground + 0.3 * flat * r}, {r * stretch, r / stretch, r * flat}, 10, 6, 0.3, 0.35 * size_m,
               seed + 1 + static_cast<std::uint64_t>(index), vegetation));
}

bool write_forest(const std::filesystem::path& file) {
  Environment env("forest", {make_material("ground", {0.13f, 0.10f, 0.06f}, 0.0f, 1.0f),
                             make_material("wood", {0.15f, 0.11f, 0.08f}, 0.0f, 0.95f),
                             make_material("vegetation", {0.06f, 0.16f, 0.04f}, 0.0f, 0.9f)});
  add_forest_ground(env);

  std::vector<Trunk> trunks;
  const int tree_cells_x = static_cast<int>(std::floor((kForestX1_m - kForestX0_m - 2.0) / kTreeCell_m));
  const int tree_cells_y = static_cast<int>(std::floor((2.0 * kForestHalfWidth_m - 2.0) / kTreeCell_m));
  for (int cx = 0; cx < tree_cells_x; ++cx) {
    for (int cy = 0; cy < tree_cells_y; ++cy) {
      if (draw(kForestSeed + 10, cx, cy, 0) > kTreeProbability) continue;
      const double x = kForestX0_m + 1.0 + (cx + 0.1 + 0.8 * draw(kForestSeed + 10, cx, cy, 1)) * kTreeCell_m;
      const double y = -kForestHalfWidth_m + 1.0 + (cy + 0.1 + 0.8 * draw(kForestSeed + 10, cx, cy, 2)) * kTreeCell_m;
      const double size = draw(kForestSeed + 10, cx, cy, 3);
      const double radius = 0.10 + 0.25 * size * size;  // many thin trees, few thick ones
      const double flare = 1.35 * radius;
      if (std::fabs(y) - flare < kTrunkClearance_m) continue;
      const double height = 8.0 + 10.0 * clamp01(0.7 * std::sqrt(size) + 0.3 * draw(kForestSeed + 10, cx, cy, 4));
      add_tree(env, static_cast<int>(trunks.size()), {x, y, radius}, height);
      trunks.push_back({x, y, flare});
    }
  }

  int bushes = 0;
  auto clear_of_trunks = [&](double x, double y, double r) {
    return std::none_of(trunks.begin(), trunks.end(),
                        [&](const Trunk& t) { return std::hypot(x - t.x_m, y - t.y_m) < t.radius_m + r + 0.1; });
  };
  const int bush_cells_x = static_cast<int>(std::floor((kForestX1_m - kForestX0_m) / kBushCell_m));
  const int bush_cells_y = static_cast<int>(std::floor(2.0 * kForestHalfWidth_m / kBushCell_m));
  for (int cx = 0; cx < bush_cells_x; ++cx) {
    for (int cy = 0; cy < bush_cells_y; ++cy) {
      if (draw(kForestSeed + 20, cx, cy, 0) > kBushProbability) continue;
      const double x = kForestX0_m + (cx + 0.1 + 0.8 * draw(kForestSeed + 20, cx, cy, 1)) * kBushCell_m;
      const double y = -kForestHalfWidth_m + (cy + 0.1 + 0.8 * draw(kForestSeed + 20, cx, cy, 2)) * kBushCell_m;
      const double size = lerp(0.3, 1.2, draw(kForestSeed + 20, cx, cy, 3));
      if (std::fabs(y) - 0.6 * size < kTrunkClearance_m || !clear_of_trunks(x, y, 0.6 * size)) continue;
      add_bush(env, bushes++, x, y, size);
    }
  }
  // Small bushes at the path's edge (|y| in [2.5, 3.5]), reaching a little onto it.
  constexpr double kEdgeBushX_m[] = {7.0, 13.5, 21.0, 29.5, 38.0, 47.5};
  for (int k = 0; k < 6; ++k) {
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    const double y = side * lerp(2.9, 3.3, draw(kForestSeed + 30, k, 0, 0));
    const double size = lerp(0.3, 0.45, draw(kForestSeed + 30, k, 0, 1));
    if (!clear_of_trunks(kEdgeBushX_m[k], y, 0.6 * size)) continue;
    add_bush(env, bushes++, kEdgeBushX_m[k], y, size);
  }
  std::cout << "forest: " << trunks.size() << " trees, " << bushes << " bushes\n";
  return write_environment(env, file);
}

// ---------------------------------------------------------------------------
// Wheel loader (a medium front loader, ~7 m with the bucket on the ground)
//
// Axles at x = ±1.5 m, the articulation joint at x = 0; tyres of 0.75 m radius on z = 0; the
// bucket (2.5 m wide) lowered to 4 cm above the ground in front. Body, arms and bucket are
// "metal" (painted loader yellow for the camera), tyres "rubber", cab windows "glass".
// ---------------------------------------------------------------------------

constexpr double kAxleX_m = 1.5, kTyreY_m = 0.95, kTyreRadius_m = 0.75, kTyreHalfWidth_m = 0.3;
constexpr double kRimRadius_m = 0.42;
constexpr int kTyreLugs = 20;

// A tyre: a boxy torus (superellipse section) about the axle, with tread lugs on its running
// surface; angle 0 points down so a raised lug rests exactly on z = 0.
Part tyre(Vec3 centre, int material) {
  const Axis axis = make_axis(centre, {0.0, 1.0, 0.0}, {0.0, 0.0, -1.0});
  constexpr int kAround = 4 * kTyreLugs, kSection = 24;
  constexpr double kLug_m = 0.03;
  const double section_centre = 0.5 * (kTyreRadius_m - kLug_m + kRimRadius_m - 0.04);
  const double section_half = 0.5 * (kTyreRadius_m - kLug_m - (kRimRadius_m - 0.04));
  auto superellipse = [](double c) { return (c < 0.0 ? -1.0 : 1.0) * std::pow(std::fabs(c), 0.5); };  // exponent 4
  auto point = [&](int i, int j) {
    const double phi = 2.0 * kPi * i / kAround;
    const double theta = 2.0 * kPi * j / kSection;
    // The section runs clockwise in (t, r): the tread (largest r) towards +t, so normals point out.
    const double t = kTyreHalfWidth_m * superellipse(std::cos(theta));
    double r = section_centre - section_half * superellipse(std::sin(theta));
    const double tread = smoothstep(0.6, 0.9, -std::sin(theta));  // 1 on the running surface
    if (i % 4 < 2) r += kLug_m * tread;
    return axis.origin + t * axis.along + r * (std::cos(phi) * axis.e1 + std::sin(phi) * axis.e2);
  };
  Grid g;
  g.cells_u = kAround;
  g.cells_v = kSection;
  g.wrap_u = true;
  g.wrap_v = true;
  return grid_part(g, point, material);
}

bool write_wheel_loader(const std::filesystem::path& file) {
  Environment env("wheel_loader", {make_material("metal", {0.85f, 0.60f, 0.05f}, 0.3f, 0.5f),
                                   make_material("rubber", {0.03f, 0.03f, 0.03f}, 0.0f, 0.9f),
                                   make_material("glass", {0.30f, 0.40f, 0.45f}, 0.0f, 0.05f)});
  const int metal = env.material("metal"), rubber = env.material("rubber"), glass = env.material("glass");
  const Vec3 up{0.0, 0.0, 1.0};

  // Running gear: tyres, rims, axles.
  for (const double x : {kAxleX_m, -kAxleX_m}) {
    for (const double side : {1.0, -1.0}) {
      const Vec3 c{x, side * kTyreY_m, kTyreRadius_m};
      env.add(tyre(c, rubber));
      env.add(cylinder(c - Vec3{0.0, 0.26, 0.0}, c + Vec3{0.0, 0.26, 0.0}, kRimRadius_m, 24, metal));
    }
    env.add(cylinder({x, -0.7, kTyreRadius_m}, {x, 0.7, kTyreRadius_m}, 0.13, 12, metal));
  }

  // Rear frame with engine hood, counterweight, fenders, exhaust; front frame and the
  // articulation joint between them.
  env.add(box({-3.1, -0.55, 0.55}, {-0.15, 0.55, 1.3}, metal));
  env.add(prism({{-3.15, 1.3}, {-1.0, 1.3}, {-1.0, 2.1}, {-2.9, 2.2}, {-3.15, 2.0}}, {0.0, -0.85, 0.0}, {1.0, 0.0, 0.0}, up,
                {0.0, 1.7, 0.0}, metal));
  env.add(box({-3.45, -1.1, 0.5}, {-3.1, 1.1, 1.7}, metal));
  env.add(cylinder({-2.6, 0.45, 2.1}, {-2.6, 0.45, 2.7}, 0.07, 12, metal));
  env.add(box({0.0, -0.3, 0.55}, {2.3, 0.3, 1.35}, metal));
  env.add(cylinder({0.0, 0.0, 0.5}, {0.0, 0.0, 1.4}, 0.2, 16, metal));
  for (const double side : {1.0, -1.0}) {
    for (const double x : {kAxleX_m, -kAxleX_m}) {
      const double y0 = side > 0 ? 0.6 : -1.3, y1 = side > 0 ? 1.3 : -0.6;
      env.add(box({x - 0.8, y0, 1.55}, {x + 0.8, y1, 1.6}, metal));
    }
  }

  // Cab: metal base, glass cabin between four pillars, roof.
  env.add(box({-1.1, -0.8, 1.3}, {0.25, 0.8, 1.9}, metal));
  env.add(box({-1.05, -0.75, 1.9}, {0.2, 0.75, 3.15}, glass));
  for (const double x : {-1.1, 0.17}) {
    for (const double y : {-0.8, 0.72}) env.add(box({x, y, 1.9}, {x + 0.08, y + 0.08, 3.15}, metal));
  }
  env.add(box({-1.15, -0.85, 3.15}, {0.3, 0.85, 3.3}, metal));

  // Loader tower, lift arms, cross tube, lift and tilt cylinders.
  env.add(box({0.3, -0.7, 1.0}, {0.8, 0.7, 2.1}, metal));
  // The arms end on brackets behind the bucket's back plate (which bulges back to x = 2.66 m).
  const Vec3 arm_pivot{0.55, 0.0, 1.95}, bucket_pivot{2.55, 0.0, 0.6};
  for (const double side : {1.0, -1.0}) {
    const Vec3 s{0.0, side * 0.52, 0.0};
    env.add(beam(arm_pivot + s, bucket_pivot + s, 0.14, 0.35, up, metal));
    env.add(box(Vec3{2.45, side * 0.52 - 0.1, 0.4}, Vec3{2.7, side * 0.52 + 0.1, 0.85}, metal));  // bucket bracket
    env.add(cylinder(Vec3{0.85, side * 0.37, 0.85}, Vec3{1.75, side * 0.37, 1.22}, 0.08, 12, metal));
  }
  env.add(cylinder({1.9, -0.52, 1.13}, {1.9, 0.52, 1.13}, 0.09, 12, metal));
  env.add(cylinder({0.75, 0.0, 2.15}, {2.3, 0.0, 1.4}, 0.09, 12, metal));
  env.add(beam({2.3, 0.0, 1.4}, {2.78, 0.0, 1.05}, 0.12, 0.15, up, metal));

  // Bucket: its inner surface is the convex curve `inner` in (x, z) from the lip back and up
  // to the top edge; plates lie outside it, side plates close it; 4 cm above the ground.
  constexpr double kBucketHalfWidth_m = 1.25, kPlate_m = 0.04;
  const std::vector<std::array<double, 2>> inner = {{3.55, 0.08}, {2.95, 0.08}, {2.75, 0.24},
                                                    {2.7, 0.69},  {2.8, 1.04},  {3.05, 1.24}};
  const Vec3 across{0.0, 2.0 * kBucketHalfWidth_m, 0.0};
  const Vec3 right_edge{0.0, -kBucketHalfWidth_m, 0.0};
  for (size_t k = 0; k + 1 < inner.size(); ++k) {
    const double ax = inner[k][0], az = inner[k][1], bx = inner[k + 1][0], bz = inner[k + 1][1];
    const double len = std::hypot(bx - ax, bz - az);
    const double ox = -(bz - az) / len * kPlate_m, oz = (bx - ax) / len * kPlate_m;  // away from the mouth
    env.add(prism({{ax, az}, {bx, bz}, {bx + ox, bz + oz}, {ax + ox, az + oz}}, right_edge, {1.0, 0.0, 0.0}, up, across,
                  metal));
  }
  for (const double side : {1.0, -1.0}) {
    const double y0 = side > 0 ? kBucketHalfWidth_m - kPlate_m : -kBucketHalfWidth_m;
    env.add(prism(inner, {0.0, y0, 0.0}, {1.0, 0.0, 0.0}, up, {0.0, kPlate_m, 0.0}, metal));
  }
  env.add(box({3.45, -kBucketHalfWidth_m, 0.04}, {3.62, kBucketHalfWidth_m, 0.09}, metal));  // cutting edge
  return write_environment(env, file);
}

}  // namespace

bool write_environments(const std::filesystem::path& root) {
  const std::filesystem::path environments = root / "environments";
  const std::filesystem::path props = root / "props";
  std::error_code ec;
  std::filesystem::create_directories(environments, ec);
  if (!ec) std::filesystem::create_directories(props, ec);
  if (ec) {
    std::cerr << "make_assets: cannot create directories under " << root.string() << ": " << ec.message() << "\n";
    return false;
  }
  bool ok = write_mine(environments / "mine.glb");
  ok = ok && write_carwash(environments / "carwash.glb");
  ok = ok && write_tent(environments / "tent.glb");
  ok = ok && write_forest(environments / "forest.glb");
  ok = ok && write_wheel_loader(props / "wheel_loader.glb");
  return ok;
}

}  // namespace assets
