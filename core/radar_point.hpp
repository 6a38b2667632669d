// One radar detection, in the radar frame (REP 103: x forward, y left, z up), and a frame of
// them. The field order is the PCD field order of the product contract.
#pragma once

#include <cstdint>
#include <vector>

namespace radar4d {

enum class PointLabel : std::uint16_t {
  kBackground = 0,
  kPerson = 1,
  kClutter = 2,  // particle clutter (water spray, dust, rain)
};

struct RadarPoint {
  float x_m = 0;
  float y_m = 0;
  float z_m = 0;
  float range_m = 0;
  float azimuth_rad = 0;    // atan2(y, x): positive to the left
  float elevation_rad = 0;  // atan2(z, hypot(x, y)): positive up
  float doppler_mps = 0;    // range rate: negative when approaching
  float power_db = 0;       // SNR plus the preset's floor offset
  float rcs_dbsm = 0;
  std::uint16_t label = 0;     // PointLabel
  std::uint16_t instance = 0;  // 0 none, else person id (1-based)
};
// Packed, so PCL writes the struct without padding fields.
static_assert(sizeof(RadarPoint) == 40, "RadarPoint must stay packed: it is the PCD record");

struct RadarFrame {
  int frame_index = 0;
  double time_s = 0.0;
  std::vector<RadarPoint> points;
};

}  // namespace radar4d
