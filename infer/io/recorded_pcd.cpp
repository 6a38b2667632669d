#include "infer/io/recorded_pcd.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "core/error.hpp"
#include "infer/io/pcd_header.hpp"

namespace radar4d::infer {
namespace {

using pcd::PcdCloud;
using pcd::PcdHeader;

// This tool's field order up to power: a file whose fields are a prefix of it (at least x y z)
// is ours even without rcs, label and instance.
constexpr std::array<const char*, 8> kOwnOrder = {"x", "y", "z", "range", "azimuth", "elevation", "doppler", "power"};
constexpr std::array<const char*, 8> kSensradFields = {"x",         "y",       "z",    "range",
                                                       "elevation", "azimuth", "power", "doppler"};

bool has_any(const PcdHeader& header, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    if (header.find(name)) return true;
  }
  return false;
}

bool is_own_prefix(const PcdHeader& header) {
  if (header.fields.size() < 3 || header.fields.size() > kOwnOrder.size()) return false;
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    if (header.fields[i].name != kOwnOrder[i]) return false;
  }
  return true;
}

std::string missing_sensrad_fields(const PcdHeader& header) {
  std::string missing;
  for (const char* name : kSensradFields) {
    if (!header.find(name)) missing += std::string(missing.empty() ? "" : ", ") + "'" + name + "'";
  }
  return missing;
}

// Why the fields cannot be a pre-projected record (u v range power doppler by position), or "".
std::string projected_mismatch(const PcdHeader& header) {
  if (header.fields.size() != 5) {
    return "a pre-projected file has exactly five fields (u, v, range, power, Doppler), this one has " +
           std::to_string(header.fields.size()) + " (" + header.field_names() + ")";
  }
  for (std::size_t i = 0; i < 5; ++i) {
    if (header.fields[i].count != 1) {
      return "field '" + header.fields[i].name + "' has COUNT " + std::to_string(header.fields[i].count) +
             ": a pre-projected file holds one value per field";
    }
    if (i != 2 && header.fields[i].name == "range") {
      return "field " + std::to_string(i + 1) + " is 'range', but a pre-projected file holds range in field 3";
    }
  }
  return "";
}

PcdLayout detect_layout(const PcdCloud& cloud) {
  const PcdHeader& header = cloud.header();
  if (has_any(header, {"rcs", "label", "instance"}) || is_own_prefix(header)) return PcdLayout::kRadar4d;
  if (missing_sensrad_fields(header).empty()) return PcdLayout::kSensrad;
  if (projected_mismatch(header).empty()) return PcdLayout::kProjected;
  cloud.fail_at_fields("cannot tell the layout from the fields '" + header.field_names() +
                       "': expected this tool's (with rcs, label or instance), Sensrad's (x y z range elevation "
                       "azimuth power doppler) or a pre-projected one (five fields: u v range power doppler); "
                       "name the layout explicitly if it is one of them");
}

void check_layout_fields(const PcdCloud& cloud, PcdLayout layout) {
  const PcdHeader& header = cloud.header();
  switch (layout) {
    case PcdLayout::kRadar4d: break;  // radar_points_from checks x, y and z
    case PcdLayout::kSensrad: {
      const std::string missing = missing_sensrad_fields(header);
      if (!missing.empty()) {
        cloud.fail_at_fields("a Sensrad file needs the fields x y z range elevation azimuth power doppler; "
                             "missing " + missing + " (the fields are " + header.field_names() + ")");
      }
      break;
    }
    case PcdLayout::kProjected: {
      const std::string why = projected_mismatch(header);
      if (!why.empty()) cloud.fail_at_fields(why);
      break;
    }
  }
}

std::vector<RadarPoint> sensrad_points(const PcdCloud& cloud, const RcsModel& rcs_model) {
  const PcdHeader& h = cloud.header();
  const std::size_t x = *h.find("x"), y = *h.find("y"), z = *h.find("z"), range = *h.find("range"),
                    elevation = *h.find("elevation"), azimuth = *h.find("azimuth"), power = *h.find("power"),
                    doppler = *h.find("doppler");
  std::vector<RadarPoint> points(cloud.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    RadarPoint& out = points[p];
    out.x_m = cloud.finite_float(p, x);
    out.y_m = cloud.finite_float(p, y);
    out.z_m = cloud.finite_float(p, z);
    out.range_m = cloud.finite_float(p, range);
    out.elevation_rad = cloud.finite_float(p, elevation);
    out.azimuth_rad = cloud.finite_float(p, azimuth);
    out.power_db = cloud.finite_float(p, power);
    out.doppler_mps = cloud.finite_float(p, doppler);
    out.rcs_dbsm = rcs_model.rcs_dbsm(out.power_db, out.range_m);
  }
  return points;
}

std::vector<ProjectedPoint> projected_points(const PcdCloud& cloud, const RcsModel& rcs_model) {
  std::vector<ProjectedPoint> points(cloud.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    ProjectedPoint& out = points[p];
    out.u_px = cloud.finite_float(p, 0);
    out.v_px = cloud.finite_float(p, 1);
    out.range_m = cloud.finite_float(p, 2);
    out.power_db = cloud.finite_float(p, 3);
    out.doppler_mps = cloud.finite_float(p, 4);
    out.rcs_dbsm = rcs_model.rcs_dbsm(out.power_db, out.range_m);
  }
  return points;
}

}  // namespace

std::string_view to_string(PcdLayout layout) {
  switch (layout) {
    case PcdLayout::kRadar4d: return "radar4d";
    case PcdLayout::kSensrad: return "sensrad";
    case PcdLayout::kProjected: return "projected";
  }
  return "unknown";
}

std::optional<PcdLayout> pcd_layout_from_string(std::string_view name) {
  for (PcdLayout layout : {PcdLayout::kRadar4d, PcdLayout::kSensrad, PcdLayout::kProjected}) {
    if (name == to_string(layout)) return layout;
  }
  return std::nullopt;
}

float RcsModel::rcs_dbsm(float power_db, float range_m) const {
  // Range 0 marks an invalid point (heatmaps-and-datasets.md); log10 would make it −inf.
  if (!(range_m > 0) || !std::isfinite(range_m)) return 0.0f;
  const double rcs = static_cast<double>(power_db) - (reference_snr_db + power_offset_db) +
                     40.0 * std::log10(static_cast<double>(range_m) / 10.0);
  return static_cast<float>(rcs);
}

RecordedFrame read_recorded_pcd(const std::filesystem::path& file, std::optional<PcdLayout> layout,
                                const RcsModel& rcs_model) {
  const PcdCloud cloud = PcdCloud::read(file);
  RecordedFrame frame;
  frame.layout = layout ? *layout : detect_layout(cloud);
  check_layout_fields(cloud, frame.layout);
  switch (frame.layout) {
    case PcdLayout::kRadar4d: {
      frame.radar_points = pcd::radar_points_from(cloud);
      // Without an rcs field RCS comes from the link budget, as for the foreign layouts, rather
      // than reading 0 (read_radar_pcd keeps 0: it reports what the file holds).
      if (!cloud.header().find("rcs") && cloud.header().find("power")) {
        for (RadarPoint& p : frame.radar_points) p.rcs_dbsm = rcs_model.rcs_dbsm(p.power_db, p.range_m);
      }
      break;
    }
    case PcdLayout::kSensrad: frame.radar_points = sensrad_points(cloud, rcs_model); break;
    case PcdLayout::kProjected: frame.projected_points = projected_points(cloud, rcs_model); break;
  }
  return frame;
}

void write_sensrad_pcd(const std::filesystem::path& file, const std::vector<RadarPoint>& points) {
  std::vector<float> values;
  values.reserve(points.size() * kSensradFields.size());
  for (const RadarPoint& p : points) {
    values.insert(values.end(), {p.x_m, p.y_m, p.z_m, p.range_m, p.elevation_rad, p.azimuth_rad, p.power_db,
                                 p.doppler_mps});
  }
  pcd::write_float_pcd(file, {kSensradFields.begin(), kSensradFields.end()}, values);
}

void write_projected_pcd(const std::filesystem::path& file, const std::vector<ProjectedPoint>& points) {
  std::vector<float> values;
  values.reserve(points.size() * 5);
  for (const ProjectedPoint& p : points) {
    values.insert(values.end(), {p.u_px, p.v_px, p.range_m, p.power_db, p.doppler_mps});
  }
  pcd::write_float_pcd(file, {"x", "y", "z", "power", "doppler"}, values);
}

}  // namespace radar4d::infer
