#include "render/projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace radar4d::render {

PinholeIntrinsics scaled_intrinsics(const PinholeIntrinsics& k, int width_px, int height_px) {
  if (k.width_px <= 0 || k.height_px <= 0 || width_px <= 0 || height_px <= 0) {
    throw std::invalid_argument("scaled_intrinsics needs positive sizes, not " + std::to_string(k.width_px) + "x" +
                                std::to_string(k.height_px) + " to " + std::to_string(width_px) + "x" +
                                std::to_string(height_px));
  }
  const double sx = static_cast<double>(width_px) / k.width_px;
  const double sy = static_cast<double>(height_px) / k.height_px;
  PinholeIntrinsics s = k;
  s.width_px = width_px;
  s.height_px = height_px;
  s.fx_px = k.fx_px * sx;
  s.fy_px = k.fy_px * sy;
  s.cx_px = (k.cx_px + 0.5) * sx - 0.5;
  s.cy_px = (k.cy_px + 0.5) * sy - 0.5;
  return s;
}

std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& k, const Eigen::Vector3d& p, double min_depth_m) {
  if (!(p.z() >= min_depth_m)) return std::nullopt;
  return Eigen::Vector2d(k.fx_px * p.x() / p.z() + k.cx_px, k.fy_px * p.y() / p.z() + k.cy_px);
}

std::vector<ProjectedPoint> project_radar_points(const std::vector<RadarPoint>& points,
                                                 const Eigen::Isometry3d& optical_from_radar,
                                                 const PinholeIntrinsics& k) {
  std::vector<ProjectedPoint> out;
  out.reserve(points.size());
  const double u_max = k.width_px - 0.5, v_max = k.height_px - 0.5;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RadarPoint& r = points[i];
    const Eigen::Vector3d p = optical_from_radar * Eigen::Vector3d(r.x_m, r.y_m, r.z_m);
    const auto uv = project(k, p);
    if (!uv) continue;
    if (!(uv->x() >= -0.5 && uv->x() < u_max && uv->y() >= -0.5 && uv->y() < v_max)) continue;
    out.push_back({i, uv->x(), uv->y(), p.norm()});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ProjectedPoint& a, const ProjectedPoint& b) { return a.distance_m > b.distance_m; });
  return out;
}

std::optional<cv::Rect> project_box(const Eigen::Vector3d& min_world_m, const Eigen::Vector3d& max_world_m,
                                    const Eigen::Isometry3d& optical_from_world, const PinholeIntrinsics& k) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d w((i & 1) ? max_world_m.x() : min_world_m.x(), (i & 2) ? max_world_m.y() : min_world_m.y(),
                            (i & 4) ? max_world_m.z() : min_world_m.z());
    c[static_cast<std::size_t>(i)] = optical_from_world * w;
  }
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  bool any = false;
  auto add = [&](const Eigen::Vector3d& p) {
    const auto uv = project(k, p, 0.0);
    if (!uv) return;
    any = true;
    u0 = std::min(u0, uv->x());
    u1 = std::max(u1, uv->x());
    v0 = std::min(v0, uv->y());
    v1 = std::max(v1, uv->y());
  };
  // Edges join corners that differ in one coordinate bit; each is clipped to z ≥ kMinDepthM.
  for (int a = 0; a < 8; ++a) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int b = a | bit;
      if (b == a) continue;
      Eigen::Vector3d p = c[static_cast<std::size_t>(a)], q = c[static_cast<std::size_t>(b)];
      const bool p_in = p.z() >= kMinDepthM, q_in = q.z() >= kMinDepthM;
      if (!p_in && !q_in) continue;
      if (p_in != q_in) {
        const double t = (kMinDepthM - p.z()) / (q.z() - p.z());
        const Eigen::Vector3d x = p + t * (q - p);
        (p_in ? q : p) = x;
      }
      add(p);
      add(q);
    }
  }
  if (!any) return std::nullopt;
  // The rectangle of whole pixels whose centres the projected extent covers (at least one).
  const double last_u = k.width_px - 1, last_v = k.height_px - 1;
  if (u1 < -0.5 || v1 < -0.5 || u0 > last_u + 0.5 || v0 > last_v + 0.5) return std::nullopt;
  const int x0 = static_cast<int>(std::lround(std::clamp(u0, 0.0, last_u)));
  const int x1 = static_cast<int>(std::lround(std::clamp(u1, 0.0, last_u)));
  const int y0 = static_cast<int>(std::lround(std::clamp(v0, 0.0, last_v)));
  const int y1 = static_cast<int>(std::lround(std::clamp(v1, 0.0, last_v)));
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

}  // namespace radar4d::render
