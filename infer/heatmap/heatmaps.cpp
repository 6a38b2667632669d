#include "infer/heatmap/heatmaps.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace radar4d::infer {
namespace {

constexpr std::array<std::string_view, 6> kRealizationNames = {"max-power", "mean-power", "sum-power",
                                                                "max-rcs",   "mean-rcs",   "sum-rcs"};

// Round half to even (Python's round), exact for every double: adding and removing 2^52 leaves
// an integer in [2^52, 2^53), where the spacing of doubles is 1, so the addition itself rounds,
// and it does so to nearest-even in the default rounding mode. Used instead of std::nearbyint,
// which glibc implements with a floating-point environment save and restore (several times
// slower, and this runs four times per point).
inline double round_half_even(double x) {
  constexpr double kTwoPow52 = 4503599627370496.0;
  const double magnitude = std::fabs(x);
  if (!(magnitude < kTwoPow52)) return x;  // already integral, or inf / NaN
  return std::copysign((magnitude + kTwoPow52) - kTwoPow52, x);
}

// round_half_even(x / divisor) with the quotient exactly as a division rounds it, usually
// without dividing. q' = x · fl(1 / divisor) and the division's q are both within (3·2^-53 +
// 2^-106)·|x / divisor| of each other, i.e. below 3.5e-10 for |q'| < 2^20; they can round
// differently only if a half-integer lies between them, so when q' is at least 2^-30 (9.3e-10)
// away from every half-integer, round(q') is round(q). Other cases (NaN, |q'| ≥ 2^20, and the
// ties the tests craft) divide.
struct QuotientRounder {
  double divisor = 1;
  double inverse = 1;
  bool fast = false;

  explicit QuotientRounder(double d) : divisor(d), inverse(1.0 / d), fast(std::isnormal(1.0 / d)) {}

  double operator()(double x) const {
    if (fast) {
      const double q = x * inverse;
      const double n = round_half_even(q);
      const double from_tie = std::fabs(std::fabs(q - n) - 0.5);
      if (std::fabs(q) < 0x1p20 && from_tie > 0x1p-30) return n;  // NaN goes on to divide
    }
    return round_half_even(x / divisor);
  }
};

// ---------------------------------------------------------------------------------------------
// Binning

struct Bins {
  int e, a, r, d;
  double value;
};

// The per-frame constants of the binning, checked once.
struct Binner {
  double width_m1, height_m1;
  double range_min, range_span;
  double doppler_min, doppler_span;
  QuotientRounder azimuth{1}, elevation{1}, range{1}, doppler{1};
  double value_min;
  bool rcs;

  Binner(const PointStatistics& stats, Realization realization, ImageSize image) {
    if (image.width_px < 2 || image.height_px < 2)
      throw std::invalid_argument("bin_points: image size " + std::to_string(image.width_px) + " x " +
                                  std::to_string(image.height_px) + " must be at least 2 x 2");
    auto check_interval = [](const ValueInterval& v, const char* name) {
      if (!std::isfinite(v.min) || !std::isfinite(v.max) || !std::isfinite(v.max - v.min) || v.max < v.min)
        throw std::invalid_argument(std::string("bin_points: stats.") + name + " [" + std::to_string(v.min) + ", " +
                                    std::to_string(v.max) + "] is not a finite interval with min <= max");
    };
    check_interval(stats.range_m, "range_m");
    check_interval(stats.doppler_mps, "doppler_mps");
    rcs = realization == Realization::kMaxRcs || realization == Realization::kMeanRcs ||
          realization == Realization::kSumRcs;
    value_min = rcs ? stats.rcs_dbsm.min : stats.power_db.min;
    if (!std::isfinite(value_min))
      throw std::invalid_argument(std::string("bin_points: stats.") + (rcs ? "rcs_dbsm" : "power_db") +
                                  ".min is not finite");
    width_m1 = image.width_px - 1;
    height_m1 = image.height_px - 1;
    range_min = stats.range_m.min;
    range_span = stats.range_m.max - stats.range_m.min;
    doppler_min = stats.doppler_mps.min;
    doppler_span = stats.doppler_mps.max - stats.doppler_mps.min;
    azimuth = QuotientRounder(width_m1);
    elevation = QuotientRounder(height_m1);
    if (range_span > 0) range = QuotientRounder(range_span);
    if (doppler_span > 0) doppler = QuotientRounder(doppler_span);
  }

  // false: the point is skipped. The expressions are evaluated in the spec's order, in double,
  // like Python's `round(u * 43 / 639)`.
  bool bin(const ProjectedPoint& p, Bins& out) const {
    const double a = azimuth(static_cast<double>(p.u_px) * (kAzimuthBins - 1));
    if (!(a >= 0 && a <= kAzimuthBins - 1)) return false;
    const double e = elevation(static_cast<double>(p.v_px) * (kElevationBins - 1));
    if (!(e >= 0 && e <= kElevationBins - 1)) return false;
    const double value = static_cast<double>(rcs ? p.rcs_dbsm : p.power_db) - value_min;
    if (!(value >= 0)) return false;

    const double range_offset = static_cast<double>(p.range_m) - range_min;
    double r;
    if (range_span > 0) {
      r = range(range_offset * (kRangeBins - 1));
    } else {
      r = range_offset >= 0 ? 0.0 : range_offset;  // degenerate span: bin 0, below the minimum skipped
    }
    if (!(r >= 0)) return false;
    if (r > kRangeBins - 1) r = kRangeBins - 1;

    const double doppler_offset = static_cast<double>(p.doppler_mps) - doppler_min;
    double d;
    if (doppler_span > 0) {
      d = doppler(doppler_offset * (kDopplerBins - 1));
    } else {
      d = doppler_offset == doppler_offset ? 0.0 : doppler_offset;  // degenerate span: bin 0
    }
    if (d != d) return false;  // NaN Doppler
    if (d < 0) d = 0;
    if (d > kDopplerBins - 1) d = kDopplerBins - 1;

    out = {static_cast<int>(e), static_cast<int>(a), static_cast<int>(r), static_cast<int>(d), value};
    return true;
  }

  // bin() for n points at once, branch-free, two points per vector operation; possible when
  // both spans are > 0 and every QuotientRounder has its fast path. code[i]: 0 skip, 1 use the
  // bins, 2 (or 3) near a tie: call bin() for this point.
  bool vectorizable() const {
    return range_span > 0 && doppler_span > 0 && azimuth.fast && elevation.fast && range.fast && doppler.fast;
  }
  void bin_many(const ProjectedPoint* __restrict p, int n, std::int32_t* __restrict e_out,
                std::int32_t* __restrict a_out, std::int32_t* __restrict r_out, std::int32_t* __restrict d_out,
                double* __restrict value_out, std::int32_t* __restrict code) const {
    // GCC vector types: GCC 12's auto-vectorizer gives up on this loop.
    using D2 = double __attribute__((vector_size(16)));
    using L2 = decltype(D2{} < D2{});  // the mask type of a comparison
    const L2 sign = L2{} | static_cast<std::int64_t>(0x8000000000000000ULL);
    const D2 two52 = {4503599627370496.0, 4503599627370496.0};
    auto fabs2 = [&](D2 x) { return reinterpret_cast<D2>(reinterpret_cast<L2>(x) & ~sign); };
    auto nearest = [&](D2 q) {  // round_half_even for |q| < 2^52
      const D2 m = (fabs2(q) + two52) - two52;
      return reinterpret_cast<D2>(reinterpret_cast<L2>(m) | (reinterpret_cast<L2>(q) & sign));
    };
    // Near a tie: |q − n| ≥ 0.5 − 2^-30. Unlike the scalar QuotientRounder, |q| ≥ 2^20 is not sent
    // to the division: such a point is outside the azimuth and elevation grids, or clamped (range
    // above, Doppler) or skipped (range below) the same whichever integer it rounds to. NaN
    // fails every comparison of `keep` below (nd's own test included).
    auto unsafe = [&](D2 q, D2 nq) { return fabs2(q - nq) >= 0.5 - 0x1p-30; };
    auto pick = [](L2 mask, D2 a, D2 b) {
      return reinterpret_cast<D2>((mask & reinterpret_cast<L2>(a)) | (~mask & reinterpret_cast<L2>(b)));
    };
    const double ia = azimuth.inverse, ie = elevation.inverse, ir = range.inverse, id = doppler.inverse;
    const D2 zero = {0.0, 0.0};
    int i = 0;
    for (; i + 1 < n; i += 2) {
      const ProjectedPoint& p0 = p[i];
      const ProjectedPoint& p1 = p[i + 1];
      const D2 u = {p0.u_px, p1.u_px}, v = {p0.v_px, p1.v_px};
      const D2 range_m = {p0.range_m, p1.range_m}, doppler_mps = {p0.doppler_mps, p1.doppler_mps};
      const D2 val = rcs ? D2{p0.rcs_dbsm, p1.rcs_dbsm} : D2{p0.power_db, p1.power_db};
      const D2 qa = (u * static_cast<double>(kAzimuthBins - 1)) * ia;
      const D2 qe = (v * static_cast<double>(kElevationBins - 1)) * ie;
      const D2 qr = ((range_m - range_min) * static_cast<double>(kRangeBins - 1)) * ir;
      const D2 qd = ((doppler_mps - doppler_min) * static_cast<double>(kDopplerBins - 1)) * id;
      const D2 value = val - value_min;
      const D2 na = nearest(qa), ne = nearest(qe), nr = nearest(qr), nd = nearest(qd);
      const L2 exact = unsafe(qa, na) | unsafe(qe, ne) | unsafe(qr, nr) | unsafe(qd, nd);
      const L2 keep = (na >= 0.0) & (na <= kAzimuthBins - 1.0) & (ne >= 0.0) & (ne <= kElevationBins - 1.0) &
                      (nr >= 0.0) & (nd == nd) & (value >= 0.0) & ~exact;
      const D2 r = pick(nr > kRangeBins - 1.0, D2{kRangeBins - 1.0, kRangeBins - 1.0}, nr);
      const D2 d = pick(nd < 0.0, zero, pick(nd > kDopplerBins - 1.0, D2{kDopplerBins - 1.0, kDopplerBins - 1.0}, nd));
      const D2 sa = pick(keep, na, zero), se = pick(keep, ne, zero), sr = pick(keep, r, zero), sd = pick(keep, d, zero);
      for (int k = 0; k < 2; ++k) {
        a_out[i + k] = static_cast<std::int32_t>(sa[k]);
        e_out[i + k] = static_cast<std::int32_t>(se[k]);
        r_out[i + k] = static_cast<std::int32_t>(sr[k]);
        d_out[i + k] = static_cast<std::int32_t>(sd[k]);
        value_out[i + k] = value[k];
        code[i + k] = static_cast<std::int32_t>((exact[k] & 2) | (keep[k] & 1));
      }
    }
    for (; i < n; ++i) code[i] = 2;  // an odd last point: the scalar path
  }
};

constexpr std::size_t kEaSize = static_cast<std::size_t>(kElevationBins) * kAzimuthBins;
constexpr std::size_t kErSize = static_cast<std::size_t>(kElevationBins) * kRangeBins;
constexpr std::size_t kEdSize = static_cast<std::size_t>(kElevationBins) * kDopplerBins;
constexpr std::size_t kRaSize = static_cast<std::size_t>(kRangeBins) * kAzimuthBins;
constexpr std::size_t kDaSize = static_cast<std::size_t>(kDopplerBins) * kAzimuthBins;
constexpr std::array<std::size_t, 5> kRawSizes = {kEaSize, kErSize, kEdSize, kRaSize, kDaSize};
// The views whose columns (azimuth) change size are stored with row pairs interleaved
// (element (y, x) at ((y / 2) · cols + x) · 2 + y % 2), so the horizontal pass computes two
// rows per vector operation; ER and ED are row-major.
constexpr std::array<bool, 5> kInterleaved = {true, false, false, true, true};
static_assert(kElevationBins % 2 == 0 && kRangeBins % 2 == 0 && kDopplerBins % 2 == 0);

inline std::size_t interleaved_index(std::size_t row, std::size_t col, std::size_t cols) {
  return ((row >> 1) * cols + col) * 2 + (row & 1);
}

// The five raw views in one block (View order), plus per-cell counts for the mean.
struct RawViews {
  std::vector<double> cells;
  std::vector<std::uint32_t> counts;
  std::array<double*, 5> view{};
  std::array<std::uint32_t*, 5> count{};
  bool finite = true;  // every cell is finite (else the resize takes the full exact path)

  RawViews() {
    std::size_t total = 0;
    for (std::size_t s : kRawSizes) total += s;
    cells.assign(total, 0.0);
    counts.assign(total, 0);
    std::size_t at = 0;
    for (std::size_t i = 0; i < 5; ++i) {
      view[i] = cells.data() + at;
      count[i] = counts.data() + at;
      at += kRawSizes[i];
    }
  }

  // View i as a row-major grid.
  void copy_out(std::size_t i, Grid& g) const {
    const GridShape shape = raw_shape(kViews[i]);
    if (g.rows != shape.rows || g.cols != shape.cols || g.values.size() != kRawSizes[i]) g = Grid(shape.rows, shape.cols);
    if (!kInterleaved[i]) {
      std::memcpy(g.values.data(), view[i], sizeof(double) * kRawSizes[i]);
      return;
    }
    for (int r = 0; r < shape.rows; ++r)
      for (int c = 0; c < shape.cols; ++c) g.at(r, c) = view[i][interleaved_index(r, c, shape.cols)];
  }

  // A row-major grid (of raw_shape) into view i.
  void copy_in(std::size_t i, const Grid& g) {
    if (!kInterleaved[i]) {
      std::memcpy(view[i], g.values.data(), sizeof(double) * kRawSizes[i]);
      return;
    }
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) view[i][interleaved_index(r, c, g.cols)] = g.at(r, c);
  }
};

// One point into the five views; mode 0 max, 1 sum, 2 sum and count (for the mean).
inline void update_cells(int mode, double* __restrict ea, double* __restrict er, double* __restrict ed,
                         double* __restrict ra, double* __restrict da, const std::array<std::uint32_t*, 5>& count,
                         const Bins& b) {
  const std::size_t i_ea = interleaved_index(b.e, b.a, kAzimuthBins);
  const std::size_t i_er = static_cast<std::size_t>(b.e) * kRangeBins + b.r;
  const std::size_t i_ed = static_cast<std::size_t>(b.e) * kDopplerBins + b.d;
  const std::size_t i_ra = interleaved_index(b.r, b.a, kAzimuthBins);
  const std::size_t i_da = interleaved_index(b.d, b.a, kAzimuthBins);
  const double v = b.value;
  if (mode == 0) {
    // cell = max(cell, value): the cell is kept when they compare equal, as Python's max does.
    ea[i_ea] = ea[i_ea] < v ? v : ea[i_ea];
    er[i_er] = er[i_er] < v ? v : er[i_er];
    ed[i_ed] = ed[i_ed] < v ? v : ed[i_ed];
    ra[i_ra] = ra[i_ra] < v ? v : ra[i_ra];
    da[i_da] = da[i_da] < v ? v : da[i_da];
    return;
  }
  ea[i_ea] += v;
  er[i_er] += v;
  ed[i_ed] += v;
  ra[i_ra] += v;
  da[i_da] += v;
  if (mode == 2) {
    ++count[0][i_ea];
    ++count[1][i_er];
    ++count[2][i_ed];
    ++count[3][i_ra];
    ++count[4][i_da];
  }
}

// Bins the frame into `raw` (which it clears first).
void bin_into(std::span<const ProjectedPoint> points, const PointStatistics& stats, Realization realization,
              ImageSize image, RawViews& raw) {
  const Binner binner(stats, realization, image);
  std::memset(raw.cells.data(), 0, sizeof(double) * raw.cells.size());
  double* const ea = raw.view[0];
  double* const er = raw.view[1];
  double* const ed = raw.view[2];
  double* const ra = raw.view[3];
  double* const da = raw.view[4];
  const bool is_max = realization == Realization::kMaxPower || realization == Realization::kMaxRcs;
  const bool is_mean = realization == Realization::kMeanPower || realization == Realization::kMeanRcs;
  if (is_mean) std::memset(raw.counts.data(), 0, sizeof(std::uint32_t) * raw.counts.size());

  double largest = 0;
  const int mode = is_max ? 0 : (is_mean ? 2 : 1);
  Bins b{};
  if (!binner.vectorizable()) {
    for (const ProjectedPoint& p : points)
      if (binner.bin(p, b)) {
        update_cells(mode, ea, er, ed, ra, da, raw.count, b);
        largest = largest < b.value ? b.value : largest;
      }
  } else {
    // In blocks: the bins of a block at once (vectorized), then the cell updates in point order.
    constexpr int kBlock = 256;
    alignas(16) std::int32_t e[kBlock], a[kBlock], r[kBlock], d[kBlock], code[kBlock];
    alignas(16) double value[kBlock];
    for (std::size_t start = 0; start < points.size(); start += kBlock) {
      const int n = static_cast<int>(std::min<std::size_t>(kBlock, points.size() - start));
      binner.bin_many(points.data() + start, n, e, a, r, d, value, code);
      for (int i = 0; i < n; ++i)
        if (code[i] == 1) largest = largest < value[i] ? value[i] : largest;
      for (int i = 0; i < n; ++i) {
        if (code[i] == 1) {
          update_cells(mode, ea, er, ed, ra, da, raw.count, Bins{e[i], a[i], r[i], d[i], value[i]});
        } else if (code[i] >= 2 && binner.bin(points[start + static_cast<std::size_t>(i)], b)) {
          update_cells(mode, ea, er, ed, ra, da, raw.count, b);
          largest = largest < b.value ? b.value : largest;
        }
      }
    }
  }
  if (is_mean) {
    for (std::size_t i = 0; i < raw.cells.size(); ++i)
      if (raw.counts[i] != 0) raw.cells[i] /= static_cast<double>(raw.counts[i]);
  }
  // Values are >= 0, so the cells are finite when no sum can reach the largest double.
  raw.finite = largest <= 1e300 && points.size() < 10'000'000;
}

// ---------------------------------------------------------------------------------------------
// Resize: cv::resize(INTER_LINEAR) for CV_64F, one channel, reproduced operation by operation
// (OpenCV 4.6, imgproc/src/resize.cpp: the coefficient tables of cv::hal::resize, then
// resizeGeneric_ with HResizeLinear<double, double, float> and VResizeLinear<double, double,
// float>). Per destination index i, with scale = 1 / ((double)dst / src):
//   f = (float)((i + 0.5) * scale - 0.5), s = floor(f), f -= s (in float), weights (1.f - f, f)
//   stored as float and widened to double when used.
// Horizontally, s < 0 becomes (s = 0, f = 0) and s >= src − 1 becomes (s = src − 1, f = 0), and
// from the first index whose s + 1 reaches the edge on (xmax) the value is a plain copy of S[s];
// before that it is S[s]·w0 + S[s+1]·w1. Vertically the weights are NOT clamped: the two source
// rows are s and s + 1, each clipped to [0, rows − 1], always combined as R0·w0 + R1·w1. The
// horizontal pass runs first, the vertical pass on its double results.
//
// An axis whose size does not change has s = i and f = 0, so its pass is x·1 + y·0 = x for
// finite values: that pass is skipped (the fast path for ER, ED, RA and DA). Grids with a
// non-finite value (inf · 0 is NaN) take the full two passes, so they match too.

struct AxisTable {
  int src = 0;
  int dst = 0;
  std::vector<int> offset;   // s, clamped as above (horizontal) or raw (vertical)
  std::vector<double> w0;    // (double)(1.f - f)
  std::vector<double> w1;    // (double)f
  std::vector<int> row0;     // vertical: clip(s), clip(s + 1)
  std::vector<int> row1;
  int copy_from = 0;         // horizontal: xmax, the first index that copies S[s]
};

AxisTable horizontal_table(int src, int dst) {
  AxisTable t;
  t.src = src;
  t.dst = dst;
  t.offset.resize(dst);
  t.w0.resize(dst);
  t.w1.resize(dst);
  t.copy_from = dst;
  const double scale = 1. / (static_cast<double>(dst) / src);
  for (int dx = 0; dx < dst; ++dx) {
    float fx = static_cast<float>((dx + 0.5) * scale - 0.5);
    int sx = static_cast<int>(std::floor(fx));
    fx -= static_cast<float>(sx);
    if (sx < 0) {
      fx = 0.f;
      sx = 0;
    }
    if (sx + 1 >= src) {
      t.copy_from = std::min(t.copy_from, dx);
      if (sx >= src - 1) {
        fx = 0.f;
        sx = src - 1;
      }
    }
    t.offset[dx] = sx;
    t.w0[dx] = static_cast<double>(1.f - fx);
    t.w1[dx] = static_cast<double>(fx);
  }
  return t;
}

AxisTable vertical_table(int src, int dst) {
  AxisTable t;
  t.src = src;
  t.dst = dst;
  t.offset.resize(dst);
  t.w0.resize(dst);
  t.w1.resize(dst);
  t.row0.resize(dst);
  t.row1.resize(dst);
  const double scale = 1. / (static_cast<double>(dst) / src);
  auto clip = [src](int s) { return s < 0 ? 0 : (s < src ? s : src - 1); };
  for (int dy = 0; dy < dst; ++dy) {
    float fy = static_cast<float>((dy + 0.5) * scale - 0.5);
    const int sy = static_cast<int>(std::floor(fy));
    fy -= static_cast<float>(sy);
    t.offset[dy] = sy;
    t.w0[dy] = static_cast<double>(1.f - fy);
    t.w1[dy] = static_cast<double>(fy);
    t.row0[dy] = clip(sy);
    t.row1[dy] = clip(sy + 1);
  }
  return t;
}

// One row through the horizontal table.
inline void horizontal_row(const double* __restrict s, double* __restrict d, const AxisTable& t) {
  const int* const offset = t.offset.data();
  const double* const w0 = t.w0.data();
  const double* const w1 = t.w1.data();
  int dx = 0;
  for (; dx < t.copy_from; ++dx) {
    const int sx = offset[dx];
    d[dx] = s[sx] * w0[dx] + s[sx + 1] * w1[dx];
  }
  for (; dx < t.dst; ++dx) d[dx] = s[offset[dx]];
}

// One output row from two input rows.
inline void vertical_row(const double* __restrict s0, const double* __restrict s1, double b0, double b1,
                         double* __restrict d, int cols) {
  for (int x = 0; x < cols; ++x) d[x] = s0[x] * b0 + s1[x] * b1;
}

// Two rows at once, from row-pair-interleaved input (P[x] = {S[y][x], S[y + 1][x]}), through the
// horizontal table; the same operations as horizontal_row, in both lanes of a vector.
using Double2 = double __attribute__((vector_size(16)));

inline Double2 load2(const double* p) {
  Double2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, Double2 v) { std::memcpy(p, &v, sizeof v); }

void horizontal_row_pairs(const double* __restrict interleaved, int pairs, const AxisTable& t,
                          double* __restrict out, int out_stride) {
  const int* const offset = t.offset.data();
  const double* const w0 = t.w0.data();
  const double* const w1 = t.w1.data();
  const int copy_from = t.copy_from, dst = t.dst, src = t.src;
  int pair = 0;
  // Two row pairs (four rows) per step share the offset and weight loads.
  for (; pair + 1 < pairs; pair += 2) {
    const double* const p = interleaved + static_cast<std::size_t>(pair) * src * 2;
    const double* const q = p + static_cast<std::size_t>(src) * 2;
    double* const o0 = out + static_cast<std::size_t>(2 * pair) * out_stride;
    double* const o1 = o0 + out_stride;
    double* const o2 = o1 + out_stride;
    double* const o3 = o2 + out_stride;
    int dx = 0;
    for (; dx + 1 < copy_from; dx += 2) {
      const int s0 = 2 * offset[dx], s1 = 2 * offset[dx + 1];
      const double a0 = w0[dx], a1 = w1[dx], b0 = w0[dx + 1], b1 = w1[dx + 1];
      const Double2 pa = load2(p + s0) * a0 + load2(p + s0 + 2) * a1;
      const Double2 pb = load2(p + s1) * b0 + load2(p + s1 + 2) * b1;
      const Double2 qa = load2(q + s0) * a0 + load2(q + s0 + 2) * a1;
      const Double2 qb = load2(q + s1) * b0 + load2(q + s1 + 2) * b1;
      store2(o0 + dx, Double2{pa[0], pb[0]});
      store2(o1 + dx, Double2{pa[1], pb[1]});
      store2(o2 + dx, Double2{qa[0], qb[0]});
      store2(o3 + dx, Double2{qa[1], qb[1]});
    }
    for (; dx < copy_from; ++dx) {
      const int s0 = 2 * offset[dx];
      const Double2 pa = load2(p + s0) * w0[dx] + load2(p + s0 + 2) * w1[dx];
      const Double2 qa = load2(q + s0) * w0[dx] + load2(q + s0 + 2) * w1[dx];
      o0[dx] = pa[0];
      o1[dx] = pa[1];
      o2[dx] = qa[0];
      o3[dx] = qa[1];
    }
    for (; dx < dst; ++dx) {
      const int s0 = 2 * offset[dx];
      o0[dx] = p[s0];
      o1[dx] = p[s0 + 1];
      o2[dx] = q[s0];
      o3[dx] = q[s0 + 1];
    }
  }
  for (; pair < pairs; ++pair) {
    const double* const p = interleaved + static_cast<std::size_t>(pair) * src * 2;
    double* const o0 = out + static_cast<std::size_t>(2 * pair) * out_stride;
    double* const o1 = o0 + out_stride;
    int dx = 0;
    for (; dx + 1 < copy_from; dx += 2) {
      const int s0 = offset[dx], s1 = offset[dx + 1];
      const Double2 a = load2(p + 2 * s0) * w0[dx] + load2(p + 2 * s0 + 2) * w1[dx];
      const Double2 b = load2(p + 2 * s1) * w0[dx + 1] + load2(p + 2 * s1 + 2) * w1[dx + 1];
      store2(o0 + dx, Double2{a[0], b[0]});
      store2(o1 + dx, Double2{a[1], b[1]});
    }
    for (; dx < copy_from; ++dx) {
      const int s0 = offset[dx];
      const Double2 a = load2(p + 2 * s0) * w0[dx] + load2(p + 2 * s0 + 2) * w1[dx];
      o0[dx] = a[0];
      o1[dx] = a[1];
    }
    for (; dx < dst; ++dx) {
      o0[dx] = p[2 * offset[dx]];
      o1[dx] = p[2 * offset[dx] + 1];
    }
  }
}

// The tables of the network's sizes, computed once per process.
const AxisTable& cached_horizontal(int src, int dst) {
  static const AxisTable t44 = horizontal_table(kAzimuthBins, 128);
  static const AxisTable t256 = horizontal_table(kRangeBins, 256);
  if (src == kAzimuthBins && dst == 128) return t44;
  if (src == kRangeBins && dst == 256) return t256;
  throw std::logic_error("cached_horizontal: no table for " + std::to_string(src) + " -> " + std::to_string(dst));
}

const AxisTable& cached_vertical(int src, int dst) {
  static const AxisTable t28 = vertical_table(kElevationBins, 128);
  static const AxisTable t256 = vertical_table(kRangeBins, 256);
  if (src == kElevationBins && dst == 128) return t28;
  if (src == kRangeBins && dst == 256) return t256;
  throw std::logic_error("cached_vertical: no table for " + std::to_string(src) + " -> " + std::to_string(dst));
}

bool all_finite(const double* v, std::size_t n) {
  // Sums of finite values can overflow to inf, so test each value (branch-free, vectorizes).
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) ok &= std::fabs(v[i]) <= 1.7976931348623157e308;
  return ok;
}

// src (sr × sc, row-major) → dst (dr × dc), exactly as cv::resize INTER_LINEAR on CV_64F.
// `finite`: every value of src is known to be finite (false: check).
void resize_exact(const double* src, int sr, int sc, double* dst, int dr, int dc, const AxisTable& h,
                  const AxisTable& v, std::vector<double>& scratch, bool finite) {
  if (sr == dr && sc == dc) {  // cv::resize copies when the size does not change
    std::memcpy(dst, src, sizeof(double) * static_cast<std::size_t>(sr) * sc);
    return;
  }
  finite = finite || all_finite(src, static_cast<std::size_t>(sr) * sc);
  const bool skip_horizontal = finite && sc == dc;
  const bool skip_vertical = finite && sr == dr;
  if (skip_vertical) {  // rows of dst are the horizontal pass of the rows of src
    for (int y = 0; y < sr; ++y) horizontal_row(src + static_cast<std::size_t>(y) * sc, dst + static_cast<std::size_t>(y) * dc, h);
    return;
  }
  const double* rows = src;
  if (!skip_horizontal) {
    scratch.resize(static_cast<std::size_t>(sr) * dc);
    for (int y = 0; y < sr; ++y)
      horizontal_row(src + static_cast<std::size_t>(y) * sc, scratch.data() + static_cast<std::size_t>(y) * dc, h);
    rows = scratch.data();
  }
  for (int dy = 0; dy < dr; ++dy) {
    vertical_row(rows + static_cast<std::size_t>(v.row0[dy]) * dc, rows + static_cast<std::size_t>(v.row1[dy]) * dc,
                 v.w0[dy], v.w1[dy], dst + static_cast<std::size_t>(dy) * dc, dc);
  }
}

// A grid of the right shape in `g`, reusing its storage.
void prepare(Grid& g, GridShape shape) {
  if (g.rows != shape.rows || g.cols != shape.cols || g.values.size() != static_cast<std::size_t>(shape.rows) * shape.cols)
    g = Grid(shape.rows, shape.cols);
}

// All five raw views to the network's sizes. Finite grids take the fast path (the skipped
// identity passes and the two-row horizontal kernel); others are de-interleaved and go through
// resize_exact with both passes.
void resize_raw(const RawViews& raw, HeatmapSet& out, std::vector<double>& scratch) {
  for (std::size_t i = 0; i < kViews.size(); ++i) {
    const View view = kViews[i];
    const GridShape from = raw_shape(view);
    const GridShape to = network_shape(view);
    prepare(out.views[i], to);
    double* const dst = out.views[i].values.data();
    const AxisTable& h = cached_horizontal(from.cols, to.cols);
    const AxisTable& v = cached_vertical(from.rows, to.rows);
    if (!raw.finite) {
      Grid row_major;
      raw.copy_out(i, row_major);
      resize_exact(row_major.values.data(), from.rows, from.cols, dst, to.rows, to.cols, h, v, scratch, false);
      continue;
    }
    if (kInterleaved[i] && from.rows == to.rows) {  // RA, DA: the horizontal pass only
      horizontal_row_pairs(raw.view[i], from.rows / 2, h, dst, to.cols);
    } else if (kInterleaved[i]) {  // EA: both passes
      scratch.resize(static_cast<std::size_t>(from.rows) * to.cols);
      horizontal_row_pairs(raw.view[i], from.rows / 2, h, scratch.data(), to.cols);
      for (int dy = 0; dy < to.rows; ++dy)
        vertical_row(scratch.data() + static_cast<std::size_t>(v.row0[dy]) * to.cols,
                     scratch.data() + static_cast<std::size_t>(v.row1[dy]) * to.cols, v.w0[dy], v.w1[dy],
                     dst + static_cast<std::size_t>(dy) * to.cols, to.cols);
    } else {  // ER, ED: the vertical pass only
      resize_exact(raw.view[i], from.rows, from.cols, dst, to.rows, to.cols, h, v, scratch, true);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void PointStatisticsAccumulator::add(std::span<const ProjectedPoint> points) {
  auto widen = [](ValueInterval& v, double x) {
    if (x < v.min) v.min = x;  // NaN compares false: ignored
    if (x > v.max) v.max = x;
  };
  for (const ProjectedPoint& p : points) {
    if (p.range_m != 0 && p.range_m == p.range_m) {
      widen(range_m_, p.range_m);
      any_range_ = true;
    }
    if (p.power_db != 0 && p.power_db == p.power_db) {
      widen(power_db_, p.power_db);
      widen(rcs_dbsm_, p.rcs_dbsm);
      any_power_ = true;
    }
    if (p.doppler_mps == p.doppler_mps) {
      widen(doppler_mps_, p.doppler_mps);
      any_doppler_ = true;
    }
  }
}

void PointStatisticsAccumulator::merge(const PointStatisticsAccumulator& other) {
  auto join = [](ValueInterval& v, const ValueInterval& o) {
    v.min = std::min(v.min, o.min);
    v.max = std::max(v.max, o.max);
  };
  join(range_m_, other.range_m_);
  join(power_db_, other.power_db_);
  join(doppler_mps_, other.doppler_mps_);
  join(rcs_dbsm_, other.rcs_dbsm_);
  any_range_ = any_range_ || other.any_range_;
  any_power_ = any_power_ || other.any_power_;
  any_doppler_ = any_doppler_ || other.any_doppler_;
}

std::optional<PointStatistics> PointStatisticsAccumulator::result() const {
  if (!any_range_ || !any_power_ || !any_doppler_) return std::nullopt;
  PointStatistics s;
  s.range_m = range_m_;
  s.power_db = power_db_;
  s.doppler_mps = doppler_mps_;
  s.rcs_dbsm = rcs_dbsm_;
  return s;
}

std::string_view to_string(Realization realization) {
  return kRealizationNames[static_cast<std::size_t>(realization)];
}

std::optional<Realization> realization_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kRealizationNames.size(); ++i)
    if (kRealizationNames[i] == name) return static_cast<Realization>(i);
  return std::nullopt;
}

std::vector<std::string> realization_names() {
  return {kRealizationNames.begin(), kRealizationNames.end()};
}

std::string_view short_name(View view) {
  switch (view) {
    case View::kElevationAzimuth: return "ea";
    case View::kElevationRange: return "er";
    case View::kElevationDoppler: return "ed";
    case View::kRangeAzimuth: return "ra";
    case View::kDopplerAzimuth: return "da";
  }
  throw std::logic_error("short_name: unknown view " + std::to_string(static_cast<int>(view)));
}

std::string_view long_name(View view) {
  switch (view) {
    case View::kElevationAzimuth: return "elevation_azimuth";
    case View::kElevationRange: return "elevation_range";
    case View::kElevationDoppler: return "elevation_doppler";
    case View::kRangeAzimuth: return "range_azimuth";
    case View::kDopplerAzimuth: return "doppler_azimuth";
  }
  throw std::logic_error("long_name: unknown view " + std::to_string(static_cast<int>(view)));
}

GridShape raw_shape(View view) {
  switch (view) {
    case View::kElevationAzimuth: return {kElevationBins, kAzimuthBins};
    case View::kElevationRange: return {kElevationBins, kRangeBins};
    case View::kElevationDoppler: return {kElevationBins, kDopplerBins};
    case View::kRangeAzimuth: return {kRangeBins, kAzimuthBins};
    case View::kDopplerAzimuth: return {kDopplerBins, kAzimuthBins};
  }
  throw std::logic_error("raw_shape: unknown view " + std::to_string(static_cast<int>(view)));
}

GridShape network_shape(View view) {
  switch (view) {
    case View::kElevationAzimuth: return {128, 128};
    case View::kElevationRange: return {128, 256};
    case View::kElevationDoppler: return {128, 256};
    case View::kRangeAzimuth: return {256, 128};
    case View::kDopplerAzimuth: return {256, 128};
  }
  throw std::logic_error("network_shape: unknown view " + std::to_string(static_cast<int>(view)));
}

HeatmapSet bin_points(std::span<const ProjectedPoint> points, const PointStatistics& stats, Realization realization,
                      ImageSize image) {
  thread_local RawViews raw;
  bin_into(points, stats, realization, image, raw);
  HeatmapSet out;
  for (std::size_t i = 0; i < kViews.size(); ++i) raw.copy_out(i, out.views[i]);
  return out;
}

HeatmapSet resize_to_network(const HeatmapSet& raw) {
  thread_local RawViews views;
  thread_local std::vector<double> scratch;
  views.finite = true;
  for (std::size_t i = 0; i < kViews.size(); ++i) {
    const View view = kViews[i];
    const Grid& g = raw[view];
    const GridShape shape = raw_shape(view);
    if (g.rows != shape.rows || g.cols != shape.cols || g.values.size() != static_cast<std::size_t>(g.rows) * g.cols)
      throw std::invalid_argument("resize_to_network: view " + std::string(short_name(view)) + " is " +
                                  std::to_string(g.rows) + " x " + std::to_string(g.cols) + " (" +
                                  std::to_string(g.values.size()) + " values), expected " +
                                  std::to_string(shape.rows) + " x " + std::to_string(shape.cols));
    views.copy_in(i, g);
    views.finite = views.finite && all_finite(g.values.data(), g.values.size());
  }
  HeatmapSet out;
  resize_raw(views, out, scratch);
  return out;
}

void project_heatmaps_into(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                           Realization realization, HeatmapSet& out, ImageSize image) {
  thread_local RawViews raw;
  thread_local std::vector<double> scratch;
  bin_into(points, stats, realization, image, raw);
  resize_raw(raw, out, scratch);
}

HeatmapSet project_heatmaps(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                            Realization realization, ImageSize image) {
  HeatmapSet out;
  project_heatmaps_into(points, stats, realization, out, image);
  return out;
}

Grid resize_linear(const Grid& src, GridShape dst) {
  if (src.rows < 1 || src.cols < 1 || src.values.size() != static_cast<std::size_t>(src.rows) * src.cols)
    throw std::invalid_argument("resize_linear: source is " + std::to_string(src.rows) + " x " +
                                std::to_string(src.cols) + " with " + std::to_string(src.values.size()) + " values");
  if (dst.rows < 1 || dst.cols < 1)
    throw std::invalid_argument("resize_linear: destination " + std::to_string(dst.rows) + " x " +
                                std::to_string(dst.cols) + " is empty");
  auto halves = [](int from, int to) {
    const double scale = 1. / (static_cast<double>(to) / from);
    return std::fabs(scale - 2.0) < std::numeric_limits<double>::epsilon();
  };
  if (halves(src.cols, dst.cols) && halves(src.rows, dst.rows))
    throw std::invalid_argument("resize_linear: " + std::to_string(src.rows) + " x " + std::to_string(src.cols) +
                                " -> " + std::to_string(dst.rows) + " x " + std::to_string(dst.cols) +
                                " halves both axes, where cv::resize uses INTER_AREA instead");
  const AxisTable h = horizontal_table(src.cols, dst.cols);
  const AxisTable v = vertical_table(src.rows, dst.rows);
  std::vector<double> scratch;
  Grid out(dst.rows, dst.cols);
  resize_exact(src.values.data(), src.rows, src.cols, out.values.data(), dst.rows, dst.cols, h, v, scratch, false);
  return out;
}

std::vector<ProjectedPoint> project_to_image(std::span<const RadarPoint> points,
                                             const Eigen::Isometry3d& thermal_from_radar,
                                             const PinholeIntrinsics& intrinsics) {
  std::vector<ProjectedPoint> out;
  out.reserve(points.size());
  for (const RadarPoint& p : points) {
    const Eigen::Vector3d q = thermal_from_radar * Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
    if (!(q.z() > 0)) continue;
    ProjectedPoint o;
    o.u_px = static_cast<float>(intrinsics.fx_px * q.x() / q.z() + intrinsics.cx_px);
    o.v_px = static_cast<float>(intrinsics.fy_px * q.y() / q.z() + intrinsics.cy_px);
    o.range_m = p.range_m;
    o.power_db = p.power_db;
    o.doppler_mps = p.doppler_mps;
    o.rcs_dbsm = p.rcs_dbsm;
    out.push_back(o);
  }
  return out;
}

}  // namespace radar4d::infer
