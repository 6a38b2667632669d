// Projection: a known radar point lands on the expected pixel; points behind the camera or
// outside the image are dropped; points come back to front; boxes project to their rectangle.
#include <gtest/gtest.h>

#include <numbers>

#include "render/projection.hpp"
#include "tests/render/render_fixtures.hpp"

namespace radar4d::render {
namespace {

using radar4d::testing::body_from_optical_at;

TEST(Projection, KnownRadarPointLandsOnTheExpectedPixel) {
  const PinholeIntrinsics k = PinholeIntrinsics::from_hfov(640, 512, std::numbers::pi / 3);  // fx = 320/tan(30°)
  // The camera 0.1 m left of (y = +0.1) and 0.2 m above the radar, both looking along +x.
  const Eigen::Isometry3d body_from_radar = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d optical_from_radar = body_from_optical_at({0, 0.1, 0.2}).inverse() * body_from_radar;
  RadarPoint p;
  p.x_m = 10;
  p.y_m = -0.9;  // 1 m right of the camera
  p.z_m = 0.7;   // 0.5 m above it
  p.range_m = 10;
  const auto projected = project_radar_points({p}, optical_from_radar, k);
  ASSERT_EQ(projected.size(), 1u);
  const double fx = 320.0 / std::tan(std::numbers::pi / 6);
  EXPECT_NEAR(projected[0].u_px, 319.5 + fx * 1.0 / 10.0, 1e-4);
  EXPECT_NEAR(projected[0].v_px, 255.5 - fx * 0.5 / 10.0, 1e-4);
  EXPECT_NEAR(projected[0].distance_m, std::sqrt(100.0 + 1.0 + 0.25), 1e-5);

  // At half the size the pixel halves (centres at integers: (u + 0.5)/2 − 0.5).
  const auto half = project_radar_points({p}, optical_from_radar, scaled_intrinsics(k, 320, 256));
  ASSERT_EQ(half.size(), 1u);
  EXPECT_NEAR(half[0].u_px, (projected[0].u_px + 0.5) / 2 - 0.5, 1e-4);
  EXPECT_NEAR(half[0].v_px, (projected[0].v_px + 0.5) / 2 - 0.5, 1e-4);
}

TEST(Projection, DropsPointsBehindOrOutsideAndSortsFarFirst) {
  const PinholeIntrinsics k = PinholeIntrinsics::from_hfov(100, 80, std::numbers::pi / 2);
  const Eigen::Isometry3d optical_from_radar = body_from_optical_at({0, 0, 0}).inverse();
  auto at = [](float x, float y, float z) {
    RadarPoint p;
    p.x_m = x;
    p.y_m = y;
    p.z_m = z;
    return p;
  };
  const std::vector<RadarPoint> points = {at(5, 0, 0), at(-5, 0, 0), at(0.01f, 0, 0), at(20, 0, 1),
                                          at(3, 10, 0) /* 73° left: outside the 90° view */, at(12, -1, 0)};
  const auto projected = project_radar_points(points, optical_from_radar, k);
  ASSERT_EQ(projected.size(), 3u);
  EXPECT_EQ(projected[0].index, 3u);
  EXPECT_EQ(projected[1].index, 5u);
  EXPECT_EQ(projected[2].index, 0u);
}

TEST(Projection, BoxProjectsToItsRectangleAndClipsAtTheNearPlane) {
  const PinholeIntrinsics k = PinholeIntrinsics::from_hfov(101, 81, std::numbers::pi / 2);  // fx = 50.5
  const Eigen::Isometry3d optical_from_world = body_from_optical_at({0, 0, 0}).inverse();
  // A box 10 m ahead, 2 m wide and 2 m high: its front face spans ±1 m at 10 m → ±5.05 px.
  const auto rect = project_box({10, -1, -1}, {12, 1, 1}, optical_from_world, k);
  ASSERT_TRUE(rect);
  EXPECT_EQ(*rect, cv::Rect(45, 35, 11, 11));  // u 44.95..55.05 → 45..55 around cx = 50
  // Behind the camera: nothing.
  EXPECT_FALSE(project_box({-12, -1, -1}, {-10, 1, 1}, optical_from_world, k));
  // Around the camera: clipped to the image.
  const auto around = project_box({-1, -1, -1}, {1, 1, 1}, optical_from_world, k);
  ASSERT_TRUE(around);
  EXPECT_EQ(*around, cv::Rect(0, 0, 101, 81));
}

}  // namespace
}  // namespace radar4d::render
