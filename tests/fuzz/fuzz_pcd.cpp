// libFuzzer target: the PCD readers (infer/io/radar_pcd.hpp, infer/io/recorded_pcd.hpp), ASCII
// and binary, through our header checks and PCL: this tool's layout, the layout recognised from
// the fields, and each layout forced as `radar4d project --layout` does.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "infer/io/radar_pcd.hpp"
#include "infer/io/recorded_pcd.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

namespace {

// The readers promise finite values in every field they return.
void check_finite(const std::vector<radar4d::RadarPoint>& points) {
  for (const auto& p : points) {
    for (float value : {p.x_m, p.y_m, p.z_m, p.range_m, p.azimuth_rad, p.elevation_rad, p.doppler_mps, p.power_db,
                        p.rcs_dbsm}) {
      if (!std::isfinite(value)) __builtin_trap();
    }
  }
}

void check_finite(const std::vector<radar4d::infer::ProjectedPoint>& points) {
  for (const auto& p : points) {
    for (float value : {p.u_px, p.v_px, p.range_m, p.power_db, p.doppler_mps, p.rcs_dbsm}) {
      if (!std::isfinite(value)) __builtin_trap();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using radar4d::infer::PcdLayout;
  static const radar4d::fuzz::FuzzFolder folder;
  const auto file = folder.write("input.pcd", data, size);
  radar4d::fuzz::expect_input_errors_only([&] { check_finite(radar4d::infer::read_radar_pcd(file)); });
  for (const std::optional<PcdLayout> layout :
       {std::optional<PcdLayout>{}, std::optional{PcdLayout::kRadar4d}, std::optional{PcdLayout::kSensrad},
        std::optional{PcdLayout::kProjected}}) {
    radar4d::fuzz::expect_input_errors_only([&] {
      const auto frame = radar4d::infer::read_recorded_pcd(file, layout);
      check_finite(frame.radar_points);
      check_finite(frame.projected_points);
    });
  }
  return 0;
}
