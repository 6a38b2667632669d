// Recorded radar sequences as PCD files, in the three layouts heatmaps-and-datasets.md names:
// this tool's own radar.pcd, the Sensrad driver's radar-frame fields
// (`x y z range elevation azimuth power doppler`) and the authors' pre-projected files
// (x = image column u, y = image row v, z = range, field 4 power, field 5 Doppler). One reader
// for all three; the layout is recognised from the field names or forced by the caller.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/radar_point.hpp"
#include "infer/heatmap/heatmaps.hpp"

namespace radar4d::infer {

enum class PcdLayout {
  kRadar4d,    // x y z range azimuth elevation doppler power rcs label instance (any order)
  kSensrad,    // x y z range elevation azimuth power doppler: radar frame, no RCS
  kProjected,  // u v range power doppler (by position; x y z power doppler on disk): in the image
};

// "radar4d", "sensrad", "projected".
std::string_view to_string(PcdLayout layout);
std::optional<PcdLayout> pcd_layout_from_string(std::string_view name);

// The radar's link budget, used to derive RCS for layouts without an rcs field:
// rcs_dbsm = power_db − (reference_snr_db + power_offset_db) + 40·log10(range / 10 m)
// (radar-model.md step 9), in double, returned as float. Range ≤ 0 marks an invalid point
// (heatmaps-and-datasets.md): its RCS is 0 rather than −inf, so statistics stay finite.
struct RcsModel {
  double reference_snr_db = 45.0;  // hugin-a3: SNR of σ = 1 m² at 10 m
  double power_offset_db = 0.0;    // power_db = SNR + offset
  float rcs_dbsm(float power_db, float range_m) const;
};

// One recorded frame: radar-frame points (kRadar4d, kSensrad) or points already in the image
// (kProjected); the other vector is empty.
struct RecordedFrame {
  PcdLayout layout = PcdLayout::kRadar4d;
  std::vector<RadarPoint> radar_points;
  std::vector<ProjectedPoint> projected_points;
};

// Reads one PCD file. With `layout` unset the layout is recognised from the field names, first
// rule that matches:
//   1. an `rcs`, `label` or `instance` field, or fields that are, in order, a prefix of ours
//      (x y z [range azimuth elevation doppler power]) → kRadar4d;
//   2. all of x y z range elevation azimuth power doppler, any order, extra fields allowed
//      → kSensrad;
//   3. exactly five fields of COUNT 1, with `range` nowhere or third (`x y z power doppler`,
//      `x y z intensity velocity`, `u v range power doppler`) → kProjected, by position;
//   4. anything else is an InputError listing the fields (force the layout to read it).
// A forced layout checks its fields: kRadar4d needs x, y, z; kSensrad all eight; kProjected the
// five-field shape of rule 3. kRadar4d reads as read_radar_pcd does, except that RCS is derived
// with `rcs_model` when there is no rcs field but a power field; kSensrad and kProjected always
// derive it. InputError naming the file (and the line for header and ASCII errors) for anything
// malformed: a missing or empty file or a directory, truncated data or data beyond POINTS, a
// header that lies about the point count, field-count mismatches, NaN or infinite values (or
// values beyond the float range) in a field the layout uses, or fields the layout needs but lacks.
RecordedFrame read_recorded_pcd(const std::filesystem::path& file, std::optional<PcdLayout> layout = std::nullopt,
                                const RcsModel& rcs_model = {});

// Writers for the two foreign layouts (tests and `radar4d` conversions), float32, binary through
// PCL, atomically. Sensrad: x y z range elevation azimuth power doppler (label, instance and rcs
// are not written); pre-projected: x y z power doppler with x = u, y = v, z = range (rcs is not
// written).
void write_sensrad_pcd(const std::filesystem::path& file, const std::vector<RadarPoint>& points);
void write_projected_pcd(const std::filesystem::path& file, const std::vector<ProjectedPoint>& points);

}  // namespace radar4d::infer
