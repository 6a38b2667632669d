// The ray grid partitions the field of view: solid angles sum to the view's, with or without
// people's refined boxes, and box rays are finer.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.hpp"
#include "sim/radar/ray_grid.hpp"

namespace radar4d::sim {
namespace {

double fov_solid_angle(const RadarParams& p) {
  return deg_to_rad(p.fov_az_deg) * 2.0 * std::sin(deg_to_rad(p.fov_el_deg / 2));
}

double total(const std::vector<RadarRay>& rays) {
  double sum = 0;
  for (const auto& r : rays) sum += r.solid_angle_sr;
  return sum;
}

TEST(RayGrid, BaseGridCoversTheFieldOfViewWith48kRays) {
  const RadarParams params;
  const auto rays = generate_radar_rays(params, CounterRng(1, 0, RandomStream::kRayJitter), {});
  EXPECT_EQ(rays.size(), 400u * 120u);
  EXPECT_NEAR(total(rays), fov_solid_angle(params), 1e-4);
  for (const auto& r : rays) {
    ASSERT_LE(std::abs(r.azimuth_rad), deg_to_rad(50.0) + 1e-6);
    ASSERT_LE(std::abs(r.elevation_rad), deg_to_rad(15.0) + 1e-6);
    ASSERT_NEAR(r.direction.norm(), 1.0f, 1e-6f);
    ASSERT_NEAR(std::atan2(r.direction.y(), r.direction.x()), r.azimuth_rad, 1e-5);
  }
}

TEST(RayGrid, PersonBoxesRefineWithoutChangingTheTotalSolidAngle) {
  const RadarParams params;
  const std::vector<AngularBox> boxes = {
      {deg_to_rad(1.0), deg_to_rad(2.5), deg_to_rad(-3.0), deg_to_rad(2.0)},
      {deg_to_rad(2.0), deg_to_rad(3.0), deg_to_rad(0.0), deg_to_rad(4.0)},  // overlaps the first
  };
  const auto rays = generate_radar_rays(params, CounterRng(1, 0, RandomStream::kRayJitter), boxes);
  EXPECT_NEAR(total(rays), fov_solid_angle(params), 1e-4);
  size_t inside = 0;
  double inside_solid_angle = 0;
  for (const auto& r : rays) {
    if (boxes[0].contains(r.azimuth_rad, r.elevation_rad)) {
      ++inside;
      inside_solid_angle += r.solid_angle_sr;
    }
  }
  EXPECT_GE(inside, static_cast<size_t>(params.person_rays * 0.9));
  const double box_solid_angle = deg_to_rad(1.5) * (std::sin(deg_to_rad(2.0)) - std::sin(deg_to_rad(-3.0)));
  EXPECT_NEAR(inside_solid_angle, box_solid_angle, box_solid_angle * 0.02);
}

TEST(RayGrid, JitterDependsOnTheStreamNotOnCallOrder) {
  const RadarParams params;
  const auto a = generate_radar_rays(params, CounterRng(1, 4, RandomStream::kRayJitter), {});
  const auto b = generate_radar_rays(params, CounterRng(1, 4, RandomStream::kRayJitter), {});
  const auto c = generate_radar_rays(params, CounterRng(1, 5, RandomStream::kRayJitter), {});
  ASSERT_EQ(a.size(), b.size());
  size_t same_as_next_frame = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].azimuth_rad, b[i].azimuth_rad);
    same_as_next_frame += a[i].azimuth_rad == c[i].azimuth_rad;
  }
  EXPECT_LT(same_as_next_frame, a.size() / 100);
}

TEST(RayGrid, AngularBoxOfABoxAhead) {
  const RadarParams params;
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c) corners.emplace_back((c & 1) ? 10.5 : 10.0, (c & 2) ? 0.5 : -0.5, (c & 4) ? 1.0 : -1.0);
  const auto box = angular_box_of(corners, params);
  ASSERT_TRUE(box.has_value());
  EXPECT_LT(box->az_min_rad, -std::atan(0.5 / 10.0));
  EXPECT_GT(box->az_max_rad, std::atan(0.5 / 10.0));
  EXPECT_GT(box->el_max_rad, std::atan(1.0 / 10.0));
  EXPECT_LT(box->el_max_rad, std::atan(1.0 / 10.0) + deg_to_rad(2.0));
  corners[0].x() = -1.0;  // reaching behind the radar: no box
  EXPECT_FALSE(angular_box_of(corners, params).has_value());
}

}  // namespace
}  // namespace radar4d::sim
