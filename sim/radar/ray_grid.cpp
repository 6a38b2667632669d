#include "sim/radar/ray_grid.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/rotation.hpp"

namespace radar4d::sim {
namespace {

// Box strata draw from counter indices far above the base grid's.
constexpr std::uint64_t kBoxIndexStride = 1ULL << 40;

// Appends one stratified ray per cell of an n_az × n_el grid over [az0, az1) × [el0, el1).
// Elevation is drawn uniform in sin(el), so the ray is uniform in solid angle over its cell.
// Rows are drawn in parallel into fixed slots (each ray's jitter is keyed by its grid index),
// then the kept rays are appended in grid order: the result does not depend on threads.
template <typename Keep>
void add_grid(std::vector<RadarRay>& rays, double az0, double az1, double el0, double el1, int n_az, int n_el,
              const CounterRng& jitter, std::uint64_t index_base, Keep keep) {
  const double step_az = (az1 - az0) / n_az;
  const double step_el = (el1 - el0) / n_el;
  const size_t slots = static_cast<size_t>(n_az) * static_cast<size_t>(n_el);
  std::vector<RadarRay> drawn(slots);
  std::vector<std::uint8_t> kept(slots, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n_el, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int row = rows.begin(); row != rows.end(); ++row) {
      const double lo = el0 + row * step_el;
      const double hi = row + 1 == n_el ? el1 : lo + step_el;
      const double sin_lo = std::sin(lo);
      const double sin_hi = std::sin(hi);
      const float solid_angle = static_cast<float>(step_az * (sin_hi - sin_lo));
      for (int col = 0; col < n_az; ++col) {
        const size_t slot = static_cast<size_t>(row) * static_cast<size_t>(n_az) + static_cast<size_t>(col);
        const std::uint64_t index = index_base + slot;
        const double az = az0 + (col + jitter.uniform(index, 0)) * step_az;
        const double z = sin_lo + jitter.uniform(index, 1) * (sin_hi - sin_lo);
        const double el = std::asin(z);
        if (!keep(az, el)) continue;
        const double c = std::sqrt(1.0 - z * z);
        drawn[slot] = RadarRay{Eigen::Vector3f(static_cast<float>(c * std::cos(az)), static_cast<float>(c * std::sin(az)),
                                               static_cast<float>(z)),
                               static_cast<float>(az), static_cast<float>(el), solid_angle};
        kept[slot] = 1;
      }
    }
  }, tbb::simple_partitioner());
  for (size_t slot = 0; slot < slots; ++slot) {
    if (kept[slot]) rays.push_back(drawn[slot]);
  }
}

}  // namespace

std::optional<AngularBox> angular_box_of(std::span<const Eigen::Vector3d> corners, const RadarParams& params) {
  if (corners.size() != 8) return std::nullopt;
  double az_lo = INFINITY, az_hi = -INFINITY, el_lo = INFINITY, el_hi = -INFINITY;
  // Elevation over an edge can peak between its ends (its level sets are cones), so sample
  // the 12 edges, not only the corners.
  static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& edge : kEdges) {
    for (int s = 0; s <= 8; ++s) {
      const Eigen::Vector3d p = corners[edge[0]] + (corners[edge[1]] - corners[edge[0]]) * (s / 8.0);
      if (p.x() <= 0.05) return std::nullopt;  // beside or behind the radar: the base grid covers it
      const double az = std::atan2(p.y(), p.x());
      const double el = std::atan2(p.z(), std::hypot(p.x(), p.y()));
      az_lo = std::min(az_lo, az);
      az_hi = std::max(az_hi, az);
      el_lo = std::min(el_lo, el);
      el_hi = std::max(el_hi, el);
    }
  }
  const double margin_az = 0.1 * (az_hi - az_lo) + deg_to_rad(0.1);
  const double margin_el = 0.1 * (el_hi - el_lo) + deg_to_rad(0.1);
  const double half_az = deg_to_rad(params.fov_az_deg / 2);
  const double half_el = deg_to_rad(params.fov_el_deg / 2);
  AngularBox box{std::max(-half_az, az_lo - margin_az), std::min(half_az, az_hi + margin_az),
                 std::max(-half_el, el_lo - margin_el), std::min(half_el, el_hi + margin_el)};
  if (!(box.az_max_rad > box.az_min_rad && box.el_max_rad > box.el_min_rad)) return std::nullopt;
  return box;
}

std::vector<RadarRay> generate_radar_rays(const RadarParams& params, const CounterRng& jitter,
                                          std::span<const AngularBox> person_boxes) {
  const double half_az = deg_to_rad(params.fov_az_deg / 2);
  const double half_el = deg_to_rad(params.fov_el_deg / 2);
  const double step = deg_to_rad(params.ray_step_deg);
  const int n_az = std::max(1, static_cast<int>(std::lround(2 * half_az / step)));
  const int n_el = std::max(1, static_cast<int>(std::lround(2 * half_el / step)));

  // Boxes whose own grid would be no finer than the base grid are left to the base grid.
  struct Refined {
    AngularBox box;
    int n_az, n_el;
  };
  std::vector<Refined> refined;
  if (params.person_rays > 0) {
    for (const AngularBox& box : person_boxes) {
      const double width = box.az_max_rad - box.az_min_rad;
      const double height = box.el_max_rad - box.el_min_rad;
      const double fine = std::max(deg_to_rad(0.01), std::sqrt(width * height / params.person_rays));
      if (fine >= step) continue;
      refined.push_back({box, std::max(1, static_cast<int>(std::ceil(width / fine))),
                         std::max(1, static_cast<int>(std::ceil(height / fine)))});
    }
  }

  std::vector<RadarRay> rays;
  size_t expected = static_cast<size_t>(n_az) * static_cast<size_t>(n_el);
  for (const auto& r : refined) expected += static_cast<size_t>(r.n_az) * static_cast<size_t>(r.n_el);
  rays.reserve(expected);

  add_grid(rays, -half_az, half_az, -half_el, half_el, n_az, n_el, jitter, 0, [&](double az, double el) {
    for (const auto& r : refined) {
      if (r.box.contains(az, el)) return false;
    }
    return true;
  });
  for (size_t b = 0; b < refined.size(); ++b) {
    const AngularBox& box = refined[b].box;
    add_grid(rays, box.az_min_rad, box.az_max_rad, box.el_min_rad, box.el_max_rad, refined[b].n_az, refined[b].n_el,
             jitter, (b + 1) * kBoxIndexStride, [&](double az, double el) {
               for (size_t earlier = 0; earlier < b; ++earlier) {
                 if (refined[earlier].box.contains(az, el)) return false;
               }
               return true;
             });
  }
  return rays;
}

}  // namespace radar4d::sim
