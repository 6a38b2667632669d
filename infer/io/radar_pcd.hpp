// Radar point clouds as PCD files, written and read with PCL. The one place that owns the
// format of radar.pcd: fields `x y z range azimuth elevation doppler power rcs label instance`
// in that order, binary by default, ASCII on request (9 significant digits, so every float
// reads back exactly). The reader accepts any field order and extra fields.
#pragma once

#include <filesystem>
#include <vector>

#include "core/radar_point.hpp"

namespace radar4d::infer {

enum class PcdEncoding { kBinary, kAscii };

// Written to a temporary name and renamed into place.
void write_radar_pcd(const std::filesystem::path& file, const std::vector<RadarPoint>& points,
                     PcdEncoding encoding = PcdEncoding::kBinary);

// InputError naming the file (and the header or ASCII line) when it is not a PCD file, lacks x,
// y or z, holds a NaN or infinite value, or holds more or less point data than its header says
// (PCL's own page padding after binary data excepted). Missing range, azimuth and elevation are
// computed from x, y, z; other missing fields read as 0.
std::vector<RadarPoint> read_radar_pcd(const std::filesystem::path& file);

}  // namespace radar4d::infer
