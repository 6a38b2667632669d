// The paper's five-view heatmaps (heatmaps-and-datasets.md, exact): radar points seen in the
// thermal image are binned into the raw elevation/azimuth/range/Doppler grids (28 × 44 × 256 ×
// 256, round-half-to-even, the spec's skip and clamp rules, one of six cell realizations) and
// each raw view is resized bilinearly with OpenCV's pixel-centre convention to the network's
// input sizes. Everything is float64, as in the authors' compilation code.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/calibration.hpp"
#include "core/radar_point.hpp"

namespace radar4d::infer {

// A radar point seen in the thermal image: the record of the authors' pre-projected PCD files
// (x = column u, y = row v, z = range, then power and Doppler), plus RCS (derived from power and
// range where a layout has none). Single precision, as on disk, so a synthetic frame and the PCD
// file written from it bin identically.
struct ProjectedPoint {
  float u_px = 0;
  float v_px = 0;
  float range_m = 0;
  float power_db = 0;
  float doppler_mps = 0;
  float rcs_dbsm = 0;
};

struct ValueInterval {
  double min = 0;
  double max = 0;
  bool operator==(const ValueInterval&) const = default;
};

// The first-pass statistics of a dataset (pcd_stats.json): range ignoring range = 0 (invalid
// points), power ignoring power = 0, Doppler over all points; RCS (our addition, for the RCS
// realizations) over the points whose power is not 0.
struct PointStatistics {
  ValueInterval range_m;
  ValueInterval power_db;
  ValueInterval doppler_mps;
  ValueInterval rcs_dbsm;
  bool operator==(const PointStatistics&) const = default;
};

// Collects PointStatistics over any number of frames; the result does not depend on the order
// points are added in (min and max only). NaN values are ignored.
class PointStatisticsAccumulator {
 public:
  void add(std::span<const ProjectedPoint> points);
  void merge(const PointStatisticsAccumulator& other);
  // std::nullopt until at least one point with range ≠ 0 and power ≠ 0 was added.
  std::optional<PointStatistics> result() const;

 private:
  ValueInterval range_m_{+1e300, -1e300};
  ValueInterval power_db_{+1e300, -1e300};
  ValueInterval doppler_mps_{+1e300, -1e300};
  ValueInterval rcs_dbsm_{+1e300, -1e300};
  bool any_range_ = false;
  bool any_power_ = false;
  bool any_doppler_ = false;
};

// The cell update of the binning (the paper's best is kMaxPower, "Max power").
enum class Realization { kMaxPower, kMeanPower, kSumPower, kMaxRcs, kMeanRcs, kSumRcs };

// "max-power", "mean-power", "sum-power", "max-rcs", "mean-rcs", "sum-rcs".
std::string_view to_string(Realization realization);
std::optional<Realization> realization_from_string(std::string_view name);
std::vector<std::string> realization_names();

enum class View { kElevationAzimuth, kElevationRange, kElevationDoppler, kRangeAzimuth, kDopplerAzimuth };
inline constexpr std::array<View, 5> kViews = {View::kElevationAzimuth, View::kElevationRange,
                                               View::kElevationDoppler, View::kRangeAzimuth,
                                               View::kDopplerAzimuth};

// "ea", "er", "ed", "ra", "da": the prefix of <view>_stats_all.json.
std::string_view short_name(View view);
// "elevation_azimuth", ...: the Dataset4d folder is "<long_name>_processed".
std::string_view long_name(View view);

// The raw grid sizes of the spec.
inline constexpr int kElevationBins = 28;
inline constexpr int kAzimuthBins = 44;
inline constexpr int kRangeBins = 256;
inline constexpr int kDopplerBins = 256;

struct GridShape {
  int rows = 0;
  int cols = 0;
  bool operator==(const GridShape&) const = default;
};
// EA 28×44, ER 28×256, ED 28×256, RA 256×44, DA 256×44.
GridShape raw_shape(View view);
// EA 128×128, ER 128×256, ED 128×256, RA 256×128, DA 256×128.
GridShape network_shape(View view);

// A row-major float64 matrix.
struct Grid {
  int rows = 0;
  int cols = 0;
  std::vector<double> values;  // rows × cols

  Grid() = default;
  Grid(int rows_, int cols_) : rows(rows_), cols(cols_), values(static_cast<std::size_t>(rows_) * cols_, 0.0) {}
  double& at(int row, int col) { return values[static_cast<std::size_t>(row) * cols + col]; }
  double at(int row, int col) const { return values[static_cast<std::size_t>(row) * cols + col]; }
};

// One frame's five views, indexed by View.
struct HeatmapSet {
  std::array<Grid, 5> views;
  Grid& operator[](View view) { return views[static_cast<std::size_t>(view)]; }
  const Grid& operator[](View view) const { return views[static_cast<std::size_t>(view)]; }
};

// The image the points were projected into; the spec's 639 and 511 are width − 1 and height − 1
// of the paper's 640 × 512 thermal camera.
struct ImageSize {
  int width_px = 640;
  int height_px = 512;
};

// The raw views of one frame (shapes raw_shape()). Points are skipped and clamped as the spec
// says; `stats` supplies range, Doppler and power (or RCS) minima and the range and Doppler spans.
// Beyond the spec (which leaves these undefined, or would divide by zero):
//   - a point with a NaN u, v, range, Doppler or value is skipped; ±inf follows the rules
//     (skipped outside the frame, range and Doppler clamped);
//   - a range span of 0 (range max = min) puts every point with range ≥ range min into range
//     bin 0 (below it is skipped, as r < 0 would be); a Doppler span of 0 puts every point into
//     Doppler bin 0;
//   - std::invalid_argument when the range or Doppler interval is not finite or has max < min,
//     the used minimum (power or RCS) is not finite, or the image is smaller than 2 × 2.
// Rounding assumes the default floating-point rounding mode (round to nearest).
HeatmapSet bin_points(std::span<const ProjectedPoint> points, const PointStatistics& stats, Realization realization,
                      ImageSize image = {});

// The raw views resized to network_shape() with bilinear interpolation exactly as OpenCV's
// cv::resize(INTER_LINEAR) computes it for CV_64F (bit-identical, tested against OpenCV 4.6).
// std::invalid_argument when a view does not have its raw_shape().
HeatmapSet resize_to_network(const HeatmapSet& raw);

// Any grid resized to `dst` exactly as cv::resize(INTER_LINEAR) does for CV_64F (the same
// arithmetic as resize_to_network, with the tables computed per call). std::invalid_argument for
// an empty shape and for an exact 2× reduction of both axes, where OpenCV switches to INTER_AREA.
Grid resize_linear(const Grid& src, GridShape dst);

// bin_points then resize_to_network.
HeatmapSet project_heatmaps(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                            Realization realization, ImageSize image = {});
// The same into `out`, reusing its grids' storage when their shapes already match: a loop over
// frames then allocates nothing (the by-value version also allocates and zero-fills 1.2 MB per
// frame, about a third more time on a 5000-point frame).
void project_heatmaps_into(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                           Realization realization, HeatmapSet& out, ImageSize image = {});

// Threads of project_heatmaps_into: kOne, the calling thread only; kTwo, two TBB tasks (the views
// in two groups, EA/ER/ED and RA/DA, each binned from all the points and resized by one task,
// so that neither reads what the other wrote); kAuto, kTwo when the current TBB arena has more
// than one thread, else kOne. The output is the same bits whichever is used. The five-argument
// overload above is kAuto.
enum class HeatmapThreads { kAuto, kOne, kTwo };
void project_heatmaps_into(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                           Realization realization, HeatmapSet& out, ImageSize image, HeatmapThreads threads);

// The binning runs an AVX2 kernel where the CPU has AVX2 (chosen at run time; the same bits as
// the baseline SSE2 kernel). true: the SSE2 kernel everywhere, so tests can compare the two.
void use_baseline_kernels_for_testing(bool baseline);
// The AVX2 horizontal pass (RA, DA, EA's first pass) starts its four-output groups at output 0,
// or at output 2 where a row begins 16 bytes past a 32-byte boundary, so that the groups are
// aligned stores. 0 or 1 forces groups from output 0 or 2 whatever the alignment (the same bits,
// so tests can check both); -1 goes back to choosing by alignment.
void use_horizontal_phase_for_testing(int phase);

// Radar-frame points into the thermal image with the pinhole model (no distortion): u = fx·x/z + cx,
// v = fy·y/z + cy in the optical frame, computed in double and stored as float. Points at or
// behind the camera (z ≤ 0) are dropped. Range, power, Doppler and RCS are carried over.
std::vector<ProjectedPoint> project_to_image(std::span<const RadarPoint> points,
                                             const Eigen::Isometry3d& thermal_from_radar,
                                             const PinholeIntrinsics& intrinsics);

}  // namespace radar4d::infer
