// The five-view heatmaps: exact small cases of the binning rules (edges, skips, clamps,
// realizations), bit-identity of the resize with cv::resize, and the acceptance test: random and
// crafted frames projected by us and by reference_projection.py (an independent NumPy
// implementation), compared for exact float64 equality.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/calibration.hpp"
#include "infer/heatmap/heatmaps.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;
using radar4d::testing::TempDir;

constexpr double kInf = std::numeric_limits<double>::infinity();

ProjectedPoint point(float u, float v, float range, float power, float doppler = 0, float rcs = 0) {
  ProjectedPoint p;
  p.u_px = u;
  p.v_px = v;
  p.range_m = range;
  p.power_db = power;
  p.doppler_mps = doppler;
  p.rcs_dbsm = rcs;
  return p;
}

// Stats whose bins are exact: r = range, d = Doppler + 128, value = power − 10, rcs − (−30).
PointStatistics exact_stats() {
  PointStatistics s;
  s.range_m = {0, 255};
  s.doppler_mps = {-128, 127};
  s.power_db = {10, 90};
  s.rcs_dbsm = {-30, 30};
  return s;
}

// The cells of a grid that are not 0, as (row, col, value).
struct Cell {
  int row, col;
  double value;
  bool operator==(const Cell&) const = default;
};
std::vector<Cell> nonzero(const Grid& g) {
  std::vector<Cell> out;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
      if (g.at(r, c) != 0) out.push_back({r, c, g.at(r, c)});
  return out;
}
std::ostream& operator<<(std::ostream& os, const Cell& c) {
  return os << "(" << c.row << ", " << c.col << ": " << c.value << ")";
}

// The one nonzero cell of the EA view (row e, col a) for a single point, or (−1, −1).
std::pair<int, int> ea_cell(const ProjectedPoint& p, const PointStatistics& s, ImageSize image = {}) {
  const auto cells = nonzero(bin_points(std::span(&p, 1), s, Realization::kSumPower, image)[View::kElevationAzimuth]);
  if (cells.empty()) return {-1, -1};
  return {cells[0].row, cells[0].col};
}

// ---------------------------------------------------------------------------------------------
// Names and shapes

TEST(HeatmapNames, RealizationsRoundTrip) {
  const std::vector<std::string> names = realization_names();
  ASSERT_EQ(names, (std::vector<std::string>{"max-power", "mean-power", "sum-power", "max-rcs", "mean-rcs", "sum-rcs"}));
  for (const std::string& name : names) {
    const auto r = realization_from_string(name);
    ASSERT_TRUE(r.has_value()) << name;
    EXPECT_EQ(to_string(*r), name);
  }
  EXPECT_FALSE(realization_from_string("max").has_value());
  EXPECT_EQ(to_string(Realization::kMaxPower), "max-power");
}

TEST(HeatmapNames, ViewsAndShapes) {
  const char* shorts[] = {"ea", "er", "ed", "ra", "da"};
  const char* longs[] = {"elevation_azimuth", "elevation_range", "elevation_doppler", "range_azimuth",
                         "doppler_azimuth"};
  const GridShape raws[] = {{28, 44}, {28, 256}, {28, 256}, {256, 44}, {256, 44}};
  const GridShape nets[] = {{128, 128}, {128, 256}, {128, 256}, {256, 128}, {256, 128}};
  for (std::size_t i = 0; i < kViews.size(); ++i) {
    EXPECT_EQ(short_name(kViews[i]), shorts[i]);
    EXPECT_EQ(long_name(kViews[i]), longs[i]);
    EXPECT_EQ(raw_shape(kViews[i]), raws[i]);
    EXPECT_EQ(network_shape(kViews[i]), nets[i]);
  }
}

// ---------------------------------------------------------------------------------------------
// Binning, exact small cases

TEST(BinPoints, HalfwayAzimuthAndElevationRoundToEven) {
  const PointStatistics s = exact_stats();
  // 319.5 · 43 / 639 = 21.5 and 255.5 · 27 / 511 = 13.5 exactly in double: both round up to even.
  ASSERT_EQ((319.5 * 43) / 639, 21.5);
  ASSERT_EQ((255.5 * 27) / 511, 13.5);
  EXPECT_EQ(ea_cell(point(319.5f, 255.5f, 1, 20), s), std::make_pair(14, 22));
  // An image 44 × 28 wide makes a = round(u) and e = round(v): both directions of the tie.
  const ImageSize small{44, 28};
  EXPECT_EQ(ea_cell(point(2.5f, 2.5f, 1, 20), s, small), std::make_pair(2, 2));
  EXPECT_EQ(ea_cell(point(3.5f, 3.5f, 1, 20), s, small), std::make_pair(4, 4));
  EXPECT_EQ(ea_cell(point(42.5f, 26.5f, 1, 20), s, small), std::make_pair(26, 42));
  EXPECT_EQ(ea_cell(point(0.5f, 0.5f, 1, 20), s, small), std::make_pair(0, 0));
}

TEST(BinPoints, HalfwayRangeAndDopplerRoundToEven) {
  const PointStatistics s = exact_stats();
  const std::vector<ProjectedPoint> pts = {point(0, 0, 10.5f, 11, -117.5f), point(0, 0, 11.5f, 12, -116.5f)};
  const HeatmapSet h = bin_points(pts, s, Realization::kSumPower);
  // r = 10.5 → 10, 11.5 → 12; d = 10.5 → 10, 11.5 → 12.
  EXPECT_EQ(nonzero(h[View::kElevationRange]), (std::vector<Cell>{{0, 10, 1}, {0, 12, 2}}));
  EXPECT_EQ(nonzero(h[View::kElevationDoppler]), (std::vector<Cell>{{0, 10, 1}, {0, 12, 2}}));
  EXPECT_EQ(nonzero(h[View::kRangeAzimuth]), (std::vector<Cell>{{10, 0, 1}, {12, 0, 2}}));
  EXPECT_EQ(nonzero(h[View::kDopplerAzimuth]), (std::vector<Cell>{{10, 0, 1}, {12, 0, 2}}));
}

TEST(BinPoints, RoundingMatchesNearbyintOnRandomPoints) {
  const PointStatistics s = exact_stats();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-20, 660), v(-20, 530);
  for (int i = 0; i < 3000; ++i) {
    const ProjectedPoint p = point(u(rng), v(rng), 1, 20);
    const double a = std::nearbyint((static_cast<double>(p.u_px) * 43) / 639);
    const double e = std::nearbyint((static_cast<double>(p.v_px) * 27) / 511);
    const bool inside = a >= 0 && a <= 43 && e >= 0 && e <= 27;
    const auto expected = inside ? std::make_pair(static_cast<int>(e), static_cast<int>(a)) : std::make_pair(-1, -1);
    ASSERT_EQ(ea_cell(p, s), expected) << "u " << p.u_px << " v " << p.v_px;
  }
}

TEST(BinPoints, BinsAreThoseOfTheDivisionNotOfAReciprocal) {
  // For these spans and ranges, ((range − min) · 255) / span is (or lies just beside) a tie while
  // ((range − min) · 255) · (1 / span) lands on the other side of it: the bin must be the
  // division's, as Python computes it.
  struct Case {
    double min, max;
    float range;
  };
  const Case cases[] = {{1.869, 94.179, 38.25f}, {1.869, 94.179, 83.5f}, {1.02, 112.42, 79.0f}, {1.743, 115.83, 54.3125f}};
  for (const Case& c : cases) {
    PointStatistics s = exact_stats();
    s.range_m = {c.min, c.max};
    s.doppler_mps = {c.min, c.max};
    const double x = (static_cast<double>(c.range) - c.min) * 255;
    ASSERT_NE(std::nearbyint(x / (c.max - c.min)), std::nearbyint(x * (1 / (c.max - c.min)))) << c.range;
    const int expected = static_cast<int>(std::nearbyint(x / (c.max - c.min)));
    const ProjectedPoint p = point(0, 0, c.range, 20, c.range);
    // Alone, and inside a block of other points (the vectorized path).
    std::vector<ProjectedPoint> many(301, point(10, 10, static_cast<float>(c.min + 1), 20, static_cast<float>(c.min + 1)));
    many[150] = p;
    for (const auto& pts : {std::vector<ProjectedPoint>{p}, many}) {
      const HeatmapSet h = bin_points(pts, s, Realization::kMaxPower);
      EXPECT_EQ(h[View::kElevationRange].at(0, expected), 10) << c.range;
      EXPECT_EQ(h[View::kElevationDoppler].at(0, expected), 10) << c.range;
    }
  }
}

// The vector kernels bin in single precision and send lanes they cannot prove exact to the
// double path (heatmaps.cpp, FloatBinning): points within a few float ulps of every tie, on stats
// whose minimum is large next to the span (the bound's worst terms), binned in frames of 16
// (whole vector blocks), on both kernels, must land where the spec's double expression says.
// Each point's power is 2^i, so the sum realization's cells tell which points they hold.
TEST(BinPoints, VectorKernelsMatchTheDoubleExpressionNearTies) {
  struct Variant {
    ValueInterval range, doppler;
    ImageSize image;
  };
  const Variant variants[] = {{{0, 255}, {-128, 127}, {640, 512}},
                              {{0.4123, 83.7}, {-13.31, 13.3}, {640, 512}},
                              {{900.25, 1000.5}, {-500, 500}, {1920, 1080}},
                              {{-3000, -2950.5}, {4100, 4300.75}, {45, 29}}};
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> ulps(-48, 48);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr int kFrame = 16;
  int checked = 0;
  for (const Variant& var : variants) {
    PointStatistics s = exact_stats();
    s.range_m = var.range;
    s.doppler_mps = var.doppler;
    s.power_db = {0, 1e6};
    const double w1 = var.image.width_px - 1, h1 = var.image.height_px - 1;
    // A float near the tie k + 0.5 of (x − min) · bins / span, a few ulps to either side.
    auto near_tie = [&](double min, double span, int bins) {
      const int k = static_cast<int>(unit(rng) * (bins + 2)) - 1;
      float x = static_cast<float>(min + (k + 0.5) * span / bins);
      const int steps = ulps(rng);
      for (int i = 0; i < std::abs(steps); ++i) x = std::nextafter(x, steps < 0 ? -1e30f : 1e30f);
      return x;
    };
    for (bool baseline : {false, true}) {
      use_baseline_kernels_for_testing(baseline);
      for (int frame = 0; frame < 1500; ++frame) {
        std::vector<ProjectedPoint> pts(kFrame);
        for (int i = 0; i < kFrame; ++i)
          pts[i] = point(near_tie(0, w1, 43), near_tie(0, h1, 27), near_tie(s.range_m.min, s.range_m.max - s.range_m.min, 255),
                         static_cast<float>(1 << i), near_tie(s.doppler_mps.min, s.doppler_mps.max - s.doppler_mps.min, 255));
        const HeatmapSet h = bin_points(pts, s, Realization::kSumPower, var.image);
        // Where each point is in each view: the cells whose sums have its bit.
        using Cells = std::vector<std::pair<int, int>>;
        std::array<std::array<Cells, kFrame>, 5> where;
        for (std::size_t view = 0; view < 5; ++view) {
          const Grid& g = h.views[view];
          for (int row = 0; row < g.rows; ++row)
            for (int col = 0; col < g.cols; ++col)
              for (int i = 0; g.at(row, col) != 0 && i < kFrame; ++i)
                if ((static_cast<std::uint32_t>(g.at(row, col)) >> i) & 1) where[view][i].emplace_back(row, col);
        }
        for (int i = 0; i < kFrame; ++i) {
          const ProjectedPoint& p = pts[i];
          const double a = std::nearbyint((static_cast<double>(p.u_px) * 43) / w1);
          const double e = std::nearbyint((static_cast<double>(p.v_px) * 27) / h1);
          double r = std::nearbyint(((static_cast<double>(p.range_m) - s.range_m.min) * 255) / (s.range_m.max - s.range_m.min));
          double d = std::nearbyint(((static_cast<double>(p.doppler_mps) - s.doppler_mps.min) * 255) /
                                    (s.doppler_mps.max - s.doppler_mps.min));
          const bool kept = a >= 0 && a <= 43 && e >= 0 && e <= 27 && r >= 0;
          r = std::min(r, 255.0);
          d = std::clamp(d, 0.0, 255.0);
          auto cells_of = [&](View view) { return where[static_cast<std::size_t>(view)][i]; };
          auto one = [&](double row, double col) { return kept ? Cells{{static_cast<int>(row), static_cast<int>(col)}} : Cells{}; };
          const std::string what = "u " + std::to_string(p.u_px) + " v " + std::to_string(p.v_px) + " range " +
                                   std::to_string(p.range_m) + " doppler " + std::to_string(p.doppler_mps) +
                                   (baseline ? " (baseline)" : "");
          ASSERT_EQ(cells_of(View::kElevationAzimuth), one(e, a)) << what;
          ASSERT_EQ(cells_of(View::kElevationRange), one(e, r)) << what;
          ASSERT_EQ(cells_of(View::kElevationDoppler), one(e, d)) << what;
          ASSERT_EQ(cells_of(View::kRangeAzimuth), one(r, a)) << what;
          ASSERT_EQ(cells_of(View::kDopplerAzimuth), one(d, a)) << what;
          ++checked;
        }
      }
    }
  }
  use_baseline_kernels_for_testing(false);
  EXPECT_EQ(checked, 4 * 2 * 1500 * kFrame);
}

TEST(BinPoints, PointsOutsideTheExtendedFrameAreSkipped) {
  const PointStatistics s = exact_stats();
  // u = −6 gives −0.40 → bin 0 (kept); −7.5 gives −0.505 → −1 (skipped); 645 → 43.40 → 43 (kept),
  // 646 → 43.47 → 43; 650 → 43.74 → 44 (skipped). Likewise v: 520 → 27.47 (kept), 521 → 27.53.
  EXPECT_EQ(ea_cell(point(-6, 0, 1, 20), s), std::make_pair(0, 0));
  EXPECT_EQ(ea_cell(point(-7.5f, 0, 1, 20), s), std::make_pair(-1, -1));
  EXPECT_EQ(ea_cell(point(645, 0, 1, 20), s), std::make_pair(0, 43));
  EXPECT_EQ(ea_cell(point(650, 0, 1, 20), s), std::make_pair(-1, -1));
  EXPECT_EQ(ea_cell(point(0, 520, 1, 20), s), std::make_pair(27, 0));
  EXPECT_EQ(ea_cell(point(0, 521, 1, 20), s), std::make_pair(-1, -1));
  EXPECT_EQ(ea_cell(point(0, -10, 1, 20), s), std::make_pair(-1, -1));
  // 639/43/2 = 7.43: the last u that still rounds to −0 is just above −7.43.
  EXPECT_EQ(ea_cell(point(-7.4f, 0, 1, 20), s), std::make_pair(0, 0));
}

TEST(BinPoints, NegativeValueSkippedZeroValueKept) {
  const PointStatistics s = exact_stats();
  const std::vector<ProjectedPoint> pts = {point(0, 0, 1, 9.5f), point(0, 0, 2, 10), point(0, 0, 2, 14)};
  // 9.5 − 10 < 0: skipped entirely (no count); 10 − 10 = 0 is a point of value 0.
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kMeanPower)[View::kElevationRange]),
            (std::vector<Cell>{{0, 2, 2}}));
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kMaxPower)[View::kElevationRange]),
            (std::vector<Cell>{{0, 2, 4}}));
}

TEST(BinPoints, RangeClampedAboveAndSkippedBelow) {
  const PointStatistics s = exact_stats();
  const std::vector<ProjectedPoint> pts = {
      point(0, 0, 300, 11),      // r = 300 → 255
      point(0, 0, 255.4f, 12),   // 255
      point(0, 0, -0.4f, 13),    // round(−0.4) = −0, not < 0: bin 0
      point(0, 0, -0.6f, 14),    // −1: skipped
      point(0, 0, -100, 15),     // skipped
  };
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kSumPower)[View::kElevationRange]),
            (std::vector<Cell>{{0, 0, 3}, {0, 255, 3}}));
}

TEST(BinPoints, DopplerClampedOnBothSides) {
  const PointStatistics s = exact_stats();
  const std::vector<ProjectedPoint> pts = {point(0, 0, 1, 11, -500), point(0, 0, 1, 12, 500),
                                           point(0, 0, 1, 14, -128.6f)};
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kSumPower)[View::kElevationDoppler]),
            (std::vector<Cell>{{0, 0, 5}, {0, 255, 2}}));
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kSumPower)[View::kDopplerAzimuth]),
            (std::vector<Cell>{{0, 0, 5}, {255, 0, 2}}));
}

TEST(BinPoints, RealizationsOfTwoPointsInOneCell) {
  const PointStatistics s = exact_stats();
  // Same cell in every view; power values 3 and 5 above the minimum; RCS 7 and 2 above −30.
  const std::vector<ProjectedPoint> pts = {point(100, 200, 30, 13, 4, -23), point(100.2f, 200.1f, 30.2f, 15, 4.1f, -28)};
  const std::pair<Realization, double> expected[] = {
      {Realization::kMaxPower, 5}, {Realization::kSumPower, 8}, {Realization::kMeanPower, 4},
      {Realization::kMaxRcs, 7},   {Realization::kSumRcs, 9},   {Realization::kMeanRcs, 4.5},
  };
  for (const auto& [realization, value] : expected) {
    const HeatmapSet h = bin_points(pts, s, realization);
    const int a = static_cast<int>(std::nearbyint(100.0 * 43 / 639)), e = static_cast<int>(std::nearbyint(200.0 * 27 / 511));
    EXPECT_EQ(nonzero(h[View::kElevationAzimuth]), (std::vector<Cell>{{e, a, value}})) << to_string(realization);
    EXPECT_EQ(nonzero(h[View::kElevationRange]), (std::vector<Cell>{{e, 30, value}})) << to_string(realization);
    EXPECT_EQ(nonzero(h[View::kElevationDoppler]), (std::vector<Cell>{{e, 132, value}})) << to_string(realization);
    EXPECT_EQ(nonzero(h[View::kRangeAzimuth]), (std::vector<Cell>{{30, a, value}})) << to_string(realization);
    EXPECT_EQ(nonzero(h[View::kDopplerAzimuth]), (std::vector<Cell>{{132, a, value}})) << to_string(realization);
  }
}

TEST(BinPoints, RcsRealizationUsesRcsMinusItsMinimum) {
  PointStatistics s = exact_stats();
  // Power below its minimum does not matter for RCS; RCS below its minimum skips.
  const std::vector<ProjectedPoint> pts = {point(0, 0, 1, 0, 0, -25), point(0, 0, 2, 50, 0, -31)};
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kMaxRcs)[View::kElevationRange]), (std::vector<Cell>{{0, 1, 5}}));
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kMaxPower)[View::kElevationRange]), (std::vector<Cell>{{0, 2, 40}}));
}

TEST(BinPoints, ShapesAndEmptyFrame) {
  const HeatmapSet h = bin_points({}, exact_stats(), Realization::kMeanPower);
  for (View view : kViews) {
    EXPECT_EQ(h[view].rows, raw_shape(view).rows);
    EXPECT_EQ(h[view].cols, raw_shape(view).cols);
    EXPECT_EQ(h[view].values.size(), static_cast<std::size_t>(h[view].rows * h[view].cols));
    EXPECT_TRUE(nonzero(h[view]).empty());
  }
}

TEST(BinPoints, DegenerateSpansGoToBinZero) {
  PointStatistics s = exact_stats();
  s.range_m = {5, 5};
  s.doppler_mps = {1, 1};
  const std::vector<ProjectedPoint> pts = {point(0, 0, 5, 11, 1), point(0, 0, 9, 12, -3), point(0, 0, 4, 14, 7)};
  const HeatmapSet h = bin_points(pts, s, Realization::kSumPower);
  EXPECT_EQ(nonzero(h[View::kElevationRange]), (std::vector<Cell>{{0, 0, 3}}));  // range 4 < min: skipped
  EXPECT_EQ(nonzero(h[View::kElevationDoppler]), (std::vector<Cell>{{0, 0, 3}}));
  const HeatmapSet net = project_heatmaps(pts, s, Realization::kMeanPower);
  for (View view : kViews)
    for (double x : net[view].values) ASSERT_TRUE(std::isfinite(x));
}

TEST(BinPoints, NanPointsSkippedInvalidStatsRejected) {
  const PointStatistics s = exact_stats();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<ProjectedPoint> pts = {point(nan, 0, 1, 11), point(0, nan, 1, 11), point(0, 0, nan, 11),
                                           point(0, 0, 1, nan),  point(0, 0, 1, 11, nan), point(0, 0, 1, 12)};
  EXPECT_EQ(nonzero(bin_points(pts, s, Realization::kSumPower)[View::kElevationRange]), (std::vector<Cell>{{0, 1, 2}}));
  PointStatistics bad = s;
  bad.range_m = {10, 5};
  EXPECT_THROW(bin_points(pts, bad, Realization::kSumPower), std::invalid_argument);
  bad = s;
  bad.doppler_mps.max = kInf;
  EXPECT_THROW(bin_points(pts, bad, Realization::kSumPower), std::invalid_argument);
  bad = s;
  bad.rcs_dbsm.min = std::nan("");
  EXPECT_THROW(bin_points(pts, bad, Realization::kSumRcs), std::invalid_argument);
  EXPECT_NO_THROW(bin_points(pts, bad, Realization::kSumPower));
  EXPECT_THROW(bin_points(pts, s, Realization::kSumPower, ImageSize{1, 512}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Resize: bit-identical to cv::resize(INTER_LINEAR) on CV_64F

Grid cv_resize(const Grid& src, GridShape dst) {
  cv::Mat in(src.rows, src.cols, CV_64F, const_cast<double*>(src.values.data()));
  cv::Mat out;
  cv::resize(in, out, cv::Size(dst.cols, dst.rows), 0, 0, cv::INTER_LINEAR);
  Grid g(dst.rows, dst.cols);
  for (int r = 0; r < dst.rows; ++r) std::memcpy(&g.at(r, 0), out.ptr<double>(r), sizeof(double) * dst.cols);
  return g;
}

// Bitwise equality (distinguishes −0 from 0; NaN equal to NaN of the same bits).
::testing::AssertionResult same_bits(const Grid& ours, const Grid& theirs) {
  if (ours.rows != theirs.rows || ours.cols != theirs.cols || ours.values.size() != theirs.values.size())
    return ::testing::AssertionFailure() << "shape " << ours.rows << "x" << ours.cols << " vs " << theirs.rows << "x"
                                         << theirs.cols;
  for (std::size_t i = 0; i < ours.values.size(); ++i) {
    if (std::memcmp(&ours.values[i], &theirs.values[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "first difference at row " << i / ours.cols << " col " << i % ours.cols
                                           << ": " << std::hexfloat << ours.values[i] << " vs " << theirs.values[i];
  }
  return ::testing::AssertionSuccess();
}

Grid random_grid(GridShape shape, std::mt19937& rng, double zero_fraction) {
  Grid g(shape.rows, shape.cols);
  std::uniform_real_distribution<double> value(0, 80), unit(0, 1);
  for (double& x : g.values) x = unit(rng) < zero_fraction ? 0.0 : value(rng);
  return g;
}

TEST(ResizeToNetwork, BitIdenticalToCvResize) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    HeatmapSet raw;
    for (View view : kViews) raw[view] = random_grid(raw_shape(view), rng, trial % 4 * 0.3);
    const HeatmapSet ours = resize_to_network(raw);
    for (View view : kViews) {
      ASSERT_TRUE(same_bits(ours[view], cv_resize(raw[view], network_shape(view))))
          << "view " << short_name(view) << " trial " << trial;
    }
  }
}

TEST(ResizeToNetwork, BitIdenticalWithNonFiniteCells) {
  std::mt19937 rng(12);
  HeatmapSet raw;
  for (View view : kViews) {
    raw[view] = random_grid(raw_shape(view), rng, 0.5);
    raw[view].at(raw_shape(view).rows - 1, raw_shape(view).cols - 1) = kInf;
    raw[view].at(3, 5) = kInf;
  }
  const HeatmapSet ours = resize_to_network(raw);
  for (View view : kViews)
    EXPECT_TRUE(same_bits(ours[view], cv_resize(raw[view], network_shape(view)))) << "view " << short_name(view);
}

TEST(ResizeToNetwork, RejectsWrongShapes) {
  HeatmapSet raw = bin_points({}, exact_stats(), Realization::kMaxPower);
  raw[View::kRangeAzimuth] = Grid(44, 256);
  EXPECT_THROW(resize_to_network(raw), std::invalid_argument);
}

TEST(ResizeLinear, BitIdenticalToCvResizeOnOtherShapes) {
  // Not the exact 2× downscale in both axes, where OpenCV switches to INTER_AREA.
  const std::pair<GridShape, GridShape> cases[] = {
      {{28, 44}, {128, 128}}, {{7, 9}, {13, 31}},  {{50, 40}, {17, 23}}, {{1, 5}, {4, 9}},   {{5, 1}, {9, 4}},
      {{3, 3}, {3, 7}},       {{10, 10}, {10, 10}}, {{64, 32}, {48, 32}}, {{2, 2}, {100, 3}}, {{33, 17}, {11, 90}},
  };
  std::mt19937 rng(13);
  for (const auto& [from, to] : cases) {
    const Grid src = random_grid(from, rng, 0.2);
    EXPECT_TRUE(same_bits(resize_linear(src, to), cv_resize(src, to)))
        << from.rows << "x" << from.cols << " -> " << to.rows << "x" << to.cols;
  }
  // 2× in both axes: OpenCV takes INTER_AREA there, which resize_linear refuses to imitate.
  EXPECT_THROW(resize_linear(Grid(8, 8), {4, 4}), std::invalid_argument);
  EXPECT_NO_THROW(resize_linear(Grid(8, 8), {4, 5}));
}

TEST(ProjectHeatmaps, IsBinThenResize) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(0, 639), v(0, 511), r(0, 255), p(10, 90), d(-128, 127);
  std::vector<ProjectedPoint> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(point(u(rng), v(rng), r(rng), p(rng), d(rng), p(rng) - 60));
  for (const std::string& name : realization_names()) {
    const Realization realization = *realization_from_string(name);
    const HeatmapSet ours = project_heatmaps(pts, exact_stats(), realization);
    const HeatmapSet raw = bin_points(pts, exact_stats(), realization);
    for (View view : kViews) {
      EXPECT_TRUE(same_bits(ours[view], resize_to_network(raw)[view])) << name << " " << short_name(view);
      EXPECT_TRUE(same_bits(ours[view], cv_resize(raw[view], network_shape(view)))) << name << " " << short_name(view);
    }
  }
}

// The one- and two-thread paths and the AVX2 and baseline (SSE2) binning kernels give the same
// bits, on frames with skips, exact ties (range = k + 0.5 under exact_stats), an infinite value
// (the non-finite resize path), degenerate spans (the scalar binning) and odd point counts (the
// kernels' scalar tails), with one output set reused across frames.
TEST(ProjectHeatmaps, ThreadsAndKernelsGiveTheSameBits) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> u(-20, 660), v(-20, 530), r(-5, 260), p(0, 95), d(-140, 140);
  auto frame = [&](int n) {
    std::vector<ProjectedPoint> pts;
    for (int i = 0; i < n; ++i) {
      ProjectedPoint q = point(u(rng), v(rng), r(rng), p(rng), d(rng), p(rng) - 60);
      if (i % 7 == 3) q.range_m = std::floor(q.range_m) + 0.5f;  // a tie in range
      if (i % 11 == 5) q.doppler_mps = std::floor(q.doppler_mps) + 0.5f;  // a tie in Doppler
      pts.push_back(q);
    }
    return pts;
  };
  PointStatistics degenerate = exact_stats();
  degenerate.range_m = {3, 3};
  std::vector<std::pair<std::vector<ProjectedPoint>, PointStatistics>> frames;
  for (int n : {0, 1, 3, 5, 8, 13, 17, 2000, 5001}) frames.emplace_back(frame(n), exact_stats());
  frames.emplace_back(frame(999), degenerate);
  std::vector<ProjectedPoint> with_inf = frame(300);
  with_inf[100].power_db = std::numeric_limits<float>::infinity();
  with_inf[100].u_px = 320;
  with_inf[100].v_px = 256;
  with_inf[100].range_m = 50;
  frames.emplace_back(with_inf, exact_stats());

  HeatmapSet one, two, one_baseline, two_baseline;
  for (const auto& [pts, stats] : frames) {
    for (const std::string& name : realization_names()) {
      const Realization realization = *realization_from_string(name);
      const HeatmapSet expected = resize_to_network(bin_points(pts, stats, realization));
      project_heatmaps_into(pts, stats, realization, one, {}, HeatmapThreads::kOne);
      project_heatmaps_into(pts, stats, realization, two, {}, HeatmapThreads::kTwo);
      use_baseline_kernels_for_testing(true);
      project_heatmaps_into(pts, stats, realization, one_baseline, {}, HeatmapThreads::kOne);
      project_heatmaps_into(pts, stats, realization, two_baseline, {}, HeatmapThreads::kTwo);
      const HeatmapSet raw_baseline = bin_points(pts, stats, realization);
      use_baseline_kernels_for_testing(false);
      const HeatmapSet raw = bin_points(pts, stats, realization);
      // Both starting outputs of the AVX2 horizontal pass's groups, whatever the grids' alignment.
      std::array<HeatmapSet, 2> by_phase;
      for (int phase : {0, 1}) {
        use_horizontal_phase_for_testing(phase);
        project_heatmaps_into(pts, stats, realization, by_phase[phase], {}, HeatmapThreads::kOne);
      }
      use_horizontal_phase_for_testing(-1);
      for (View view : kViews) {
        const std::string what = name + " " + std::string(short_name(view)) + " n=" + std::to_string(pts.size());
        EXPECT_TRUE(same_bits(by_phase[0][view], one_baseline[view])) << what << " phase 0";
        EXPECT_TRUE(same_bits(by_phase[1][view], one_baseline[view])) << what << " phase 1";
        EXPECT_TRUE(same_bits(raw[view], raw_baseline[view])) << what;
        EXPECT_TRUE(same_bits(one[view], expected[view])) << what;
        EXPECT_TRUE(same_bits(two[view], expected[view])) << what;
        EXPECT_TRUE(same_bits(one_baseline[view], expected[view])) << what;
        EXPECT_TRUE(same_bits(two_baseline[view], expected[view])) << what;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The acceptance test: against reference_projection.py

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<double> values;
};

// A version 1.0 little-endian <f8 C-order .npy file.
NpyArray read_npy(const fs::path& file) {
  const std::string bytes = radar4d::testing::read_text(file);
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw std::runtime_error(file.string() + ": not .npy");
  if (bytes[6] != 1) throw std::runtime_error(file.string() + ": not version 1");
  const std::size_t header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  const std::string header = bytes.substr(10, header_len);
  if (header.find("'descr': '<f8'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
    throw std::runtime_error(file.string() + ": unexpected header " + header);
  NpyArray a;
  const std::size_t open = header.find("'shape': (") + 10, close = header.find(')', open);
  std::stringstream shape(header.substr(open, close - open));
  std::string item;
  std::size_t count = 1;
  while (std::getline(shape, item, ','))
    if (item.find_first_not_of(' ') != std::string::npos) {
      a.shape.push_back(std::stoul(item));
      count *= a.shape.back();
    }
  const std::size_t data = 10 + header_len;
  if (bytes.size() != data + count * 8) throw std::runtime_error(file.string() + ": size does not match the shape");
  a.values.resize(count);
  std::memcpy(a.values.data(), bytes.data() + data, count * 8);
  return a;
}

struct Frame {
  std::string name;
  std::vector<ProjectedPoint> points;
  PointStatistics stats;
  ImageSize image;
};

// Floats x near (k + 0.5)·span/bins whose binning expression (x · bins) / span (or
// ((x − min) · 255) / span) is exactly k + 0.5 in double: the ties the rounding must break.
std::vector<float> exact_ties(int last_bin, double scale_num, double offset, double span) {
  std::vector<float> out;
  for (int k = -1; k <= last_bin; ++k) {
    const double target = k + 0.5;
    const float x0 = static_cast<float>(offset + target * span / scale_num);
    float x = x0;
    constexpr float kInfF = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 8; ++i) x = std::nextafter(x, -kInfF);
    for (int i = 0; i < 17; ++i, x = std::nextafter(x, kInfF))
      if (((static_cast<double>(x) - offset) * scale_num) / span == target) out.push_back(x);
  }
  return out;
}

PointStatistics stats_variant(int variant) {
  PointStatistics s;
  switch (variant % 4) {
    case 0: return exact_stats();
    case 3:  // spans where x · (1 / span) and x / span round to different bins at some ties
      s.range_m = {1.869, 94.179};
      s.doppler_mps = {1.743, 115.83};
      s.power_db = {3.1, 71.9};
      s.rcs_dbsm = {-41.2, 22.5};
      return s;
    case 1:  // span 127.5 = 255 / 2 and 63.75 = 255 / 4: ties at quarter and eighth values
      s.range_m = {2, 129.5};
      s.doppler_mps = {-20, 43.75};
      s.power_db = {5.5, 70};
      s.rcs_dbsm = {-40, 20};
      return s;
    default:  // realistic, inexact values
      s.range_m = {0.4123, 83.7};
      s.doppler_mps = {-13.31, 13.3};
      s.power_db = {3.1, 71.9};
      s.rcs_dbsm = {-41.2, 22.5};
      return s;
  }
}

std::vector<Frame> acceptance_frames() {
  std::vector<Frame> frames;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0, 1);
  const int sizes[] = {5000, 0, 1, 4000, 2500, 1200, 5000, 300, 1, 3000, 17, 5000,
                       800,  2000, 4999, 1, 0, 2222, 3333, 640, 128, 5000, 4500, 1000};
  for (int f = 0; f < static_cast<int>(std::size(sizes)); ++f) {
    Frame frame;
    frame.name = "frame_" + std::to_string(f);
    frame.stats = stats_variant(f);
    frame.image = f == 3 ? ImageSize{44, 28} : (f == 9 ? ImageSize{320, 256} : ImageSize{640, 512});
    const PointStatistics& s = frame.stats;
    const double w1 = frame.image.width_px - 1, h1 = frame.image.height_px - 1;
    const std::vector<float> u_ties = exact_ties(43, 43, 0, w1), v_ties = exact_ties(27, 27, 0, h1);
    const std::vector<float> r_ties = exact_ties(255, 255, s.range_m.min, s.range_m.max - s.range_m.min);
    const std::vector<float> d_ties = exact_ties(255, 255, s.doppler_mps.min, s.doppler_mps.max - s.doppler_mps.min);
    auto pick = [&](const std::vector<float>& ties, double lo, double hi) {
      if (!ties.empty() && unit(rng) < 0.3) return ties[static_cast<std::size_t>(unit(rng) * ties.size()) % ties.size()];
      return static_cast<float>(lo + (hi - lo) * unit(rng));
    };
    const double r_lo = s.range_m.min, r_span = s.range_m.max - s.range_m.min;
    const double d_lo = s.doppler_mps.min, d_span = s.doppler_mps.max - s.doppler_mps.min;
    for (int i = 0; i < sizes[f]; ++i) {
      ProjectedPoint p;
      p.u_px = pick(u_ties, -0.05 * w1, 1.05 * w1);   // some outside the frame
      p.v_px = pick(v_ties, -0.05 * h1, 1.05 * h1);
      p.range_m = pick(r_ties, r_lo - 0.03 * r_span, r_lo + 1.1 * r_span);  // some below min, some clamped
      if (unit(rng) < 0.03) p.range_m = 0;                                    // invalid points
      p.doppler_mps = pick(d_ties, d_lo - 0.1 * d_span, d_lo + 1.1 * d_span);
      p.power_db = static_cast<float>(s.power_db.min - 3 + (s.power_db.max - s.power_db.min + 3) * unit(rng));
      p.rcs_dbsm = static_cast<float>(s.rcs_dbsm.min - 2 + (s.rcs_dbsm.max - s.rcs_dbsm.min + 2) * unit(rng));
      if (unit(rng) < 0.02) p.power_db = static_cast<float>(s.power_db.min);  // value exactly 0
      frame.points.push_back(p);
      // Clusters: repeat the point nearby, so cells collect several values.
      if (unit(rng) < 0.2 && i + 1 < sizes[f]) {
        ProjectedPoint q = p;
        q.power_db += static_cast<float>(unit(rng));
        q.rcs_dbsm -= static_cast<float>(unit(rng));
        frame.points.push_back(q);
        ++i;
      }
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

nlohmann::json stats_json(const PointStatistics& s) {
  auto interval = [](const ValueInterval& v) { return nlohmann::json{{"min", v.min}, {"max", v.max}}; };
  return {{"range", interval(s.range_m)},
          {"power", interval(s.power_db)},
          {"doppler", interval(s.doppler_mps)},
          {"rcs", interval(s.rcs_dbsm)}};
}

void write_points(const fs::path& file, const std::vector<ProjectedPoint>& points) {
  std::ofstream out(file, std::ios::binary);
  for (const ProjectedPoint& p : points) {
    const float record[6] = {p.u_px, p.v_px, p.range_m, p.power_db, p.doppler_mps, p.rcs_dbsm};
    out.write(reinterpret_cast<const char*>(record), sizeof(record));
  }
}

::testing::AssertionResult same_bits(const Grid& ours, const NpyArray& theirs) {
  if (theirs.shape != std::vector<std::size_t>{static_cast<std::size_t>(ours.rows), static_cast<std::size_t>(ours.cols)})
    return ::testing::AssertionFailure() << "shape differs";
  Grid g(ours.rows, ours.cols);
  g.values = theirs.values;
  return same_bits(ours, g);
}

TEST(Acceptance, MatchesNumpyReferenceExactly) {
  const std::vector<Frame> frames = acceptance_frames();
  TempDir dir;
  nlohmann::json manifest;
  manifest["realizations"] = realization_names();
  manifest["frames"] = nlohmann::json::array();
  std::size_t ties = 0, skipped = 0, points = 0;
  for (const Frame& f : frames) {
    write_points(dir / (f.name + ".f32"), f.points);
    manifest["frames"].push_back(
        {{"name", f.name}, {"points", f.name + ".f32"}, {"stats", stats_json(f.stats)}, {"image", {f.image.width_px, f.image.height_px}}});
    for (const ProjectedPoint& p : f.points) {
      const double a = (static_cast<double>(p.u_px) * 43) / (f.image.width_px - 1);
      ties += a - std::floor(a) == 0.5;
      skipped += a < -0.5 || a > 43.5 || p.power_db < f.stats.power_db.min;
    }
    points += f.points.size();
  }
  // The frames really exercise the ties and the skips.
  EXPECT_GT(ties, 1000u);
  EXPECT_GT(skipped, 1000u);
  radar4d::testing::write_text(dir / "manifest.json", manifest.dump());

  const std::string script = std::string(RADAR4D_SOURCE_DIR) + "/tests/infer/heatmap/reference_projection.py";
  const auto result = radar4d::testing::run_command(std::string(RADAR4D_PYTHON) + " " + radar4d::testing::quote(script) +
                                                    " project " + radar4d::testing::quote(dir / "manifest.json") + " " +
                                                    radar4d::testing::quote(dir / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.err;

  int compared = 0;
  for (const Frame& f : frames) {
    for (const std::string& name : realization_names()) {
      const Realization realization = *realization_from_string(name);
      const HeatmapSet raw = bin_points(f.points, f.stats, realization, f.image);
      const HeatmapSet net = project_heatmaps(f.points, f.stats, realization, f.image);
      // Both thread paths explicitly (project_heatmaps takes the two-thread one where the TBB
      // arena has two threads).
      HeatmapSet one, two;
      project_heatmaps_into(f.points, f.stats, realization, one, f.image, HeatmapThreads::kOne);
      project_heatmaps_into(f.points, f.stats, realization, two, f.image, HeatmapThreads::kTwo);
      const fs::path folder = dir / "out" / f.name / name;
      for (View view : kViews) {
        const std::string v(short_name(view));
        ASSERT_TRUE(same_bits(raw[view], read_npy(folder / ("raw_" + v + ".npy")))) << f.name << " " << name << " raw " << v;
        const NpyArray expected = read_npy(folder / (v + ".npy"));
        ASSERT_TRUE(same_bits(net[view], expected)) << f.name << " " << name << " " << v;
        ASSERT_TRUE(same_bits(one[view], expected)) << f.name << " " << name << " " << v << " (one thread)";
        ASSERT_TRUE(same_bits(two[view], expected)) << f.name << " " << name << " " << v << " (two threads)";
        compared += 2;
      }
    }
  }
  EXPECT_EQ(compared, static_cast<int>(frames.size()) * 6 * 5 * 2);
  RecordProperty("points", static_cast<int>(points));
}

// ---------------------------------------------------------------------------------------------
// Projection into the image and the dataset statistics

TEST(ProjectToImage, OpticalAxisLandsOnPrincipalPointBehindIsDropped) {
  const PinholeIntrinsics k = PinholeIntrinsics::from_hfov(640, 512, 0.8);
  Eigen::Isometry3d thermal_from_radar = Eigen::Isometry3d::Identity();
  thermal_from_radar.linear() = optical_from_body_axes();  // radar x forward = optical z
  RadarPoint ahead;
  ahead.x_m = 10;
  ahead.range_m = 10;
  ahead.power_db = 33;
  ahead.doppler_mps = -1.5f;
  ahead.rcs_dbsm = 2.5f;
  RadarPoint right = ahead;
  right.y_m = -1;  // radar y left: optical x = +1
  RadarPoint behind = ahead;
  behind.x_m = -10;
  RadarPoint at_camera = ahead;
  at_camera.x_m = 0;
  const std::vector<RadarPoint> in = {ahead, behind, right, at_camera};
  const std::vector<ProjectedPoint> out = project_to_image(in, thermal_from_radar, k);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].u_px, static_cast<float>(k.cx_px));
  EXPECT_EQ(out[0].v_px, static_cast<float>(k.cy_px));
  EXPECT_EQ(out[0].range_m, 10);
  EXPECT_EQ(out[0].power_db, 33);
  EXPECT_EQ(out[0].doppler_mps, -1.5f);
  EXPECT_EQ(out[0].rcs_dbsm, 2.5f);
  EXPECT_EQ(out[1].u_px, static_cast<float>(k.fx_px * 1 / 10 + k.cx_px));
  EXPECT_EQ(out[1].v_px, static_cast<float>(k.cy_px));
}

TEST(PointStatisticsAccumulator, IgnoresZeroRangeAndZeroPower) {
  PointStatisticsAccumulator acc;
  EXPECT_FALSE(acc.result().has_value());
  const std::vector<ProjectedPoint> a = {point(0, 0, 0, 40, -9, 100), point(0, 0, 5, 0, 3, -100), point(0, 0, 7, 20, 1, 4)};
  acc.add(a);
  auto s = acc.result();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->range_m, (ValueInterval{5, 7}));        // range 0 ignored
  EXPECT_EQ(s->power_db, (ValueInterval{20, 40}));     // power 0 ignored
  EXPECT_EQ(s->doppler_mps, (ValueInterval{-9, 3}));   // all points
  EXPECT_EQ(s->rcs_dbsm, (ValueInterval{4, 100}));     // points with power ≠ 0
  // Order and split do not matter.
  PointStatisticsAccumulator x, y;
  x.add(std::span(a).subspan(2));
  y.add(std::span(a).subspan(0, 2));
  x.merge(y);
  EXPECT_EQ(x.result(), s);
  // Only invalid ranges, or only zero power: no statistics yet.
  PointStatisticsAccumulator only_zero_range, only_zero_power;
  only_zero_range.add(std::vector<ProjectedPoint>{point(0, 0, 0, 40)});
  only_zero_power.add(std::vector<ProjectedPoint>{point(0, 0, 3, 0)});
  EXPECT_FALSE(only_zero_range.result().has_value());
  EXPECT_FALSE(only_zero_power.result().has_value());
}

}  // namespace
}  // namespace radar4d::infer
