#include "infer/heatmap/heatmaps.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

// TBB is absent from the infer-only build (RADAR4D_INFER_ONLY): there one thread projects.
#ifdef RADAR4D_HAVE_TBB
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>
#endif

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
};

constexpr std::size_t kEaSize = static_cast<std::size_t>(kElevationBins) * kAzimuthBins;
constexpr std::size_t kErSize = static_cast<std::size_t>(kElevationBins) * kRangeBins;
constexpr std::size_t kEdSize = static_cast<std::size_t>(kElevationBins) * kDopplerBins;
constexpr std::size_t kRaSize = static_cast<std::size_t>(kRangeBins) * kAzimuthBins;
constexpr std::size_t kDaSize = static_cast<std::size_t>(kDopplerBins) * kAzimuthBins;
constexpr std::array<std::size_t, 5> kRawSizes = {kEaSize, kErSize, kEdSize, kRaSize, kDaSize};
// Where each view starts in RawViews::cells (each view row-major), and the extra "trash" cells
// after the five views that a skipped point's updates go to (so the update loop has no branch;
// nothing reads them): one per view, a cache line apart, as the two-thread path updates views
// on both threads at the same time.
constexpr std::array<std::int32_t, 5> kRawOffsets = {
    0, static_cast<std::int32_t>(kEaSize), static_cast<std::int32_t>(kEaSize + kErSize),
    static_cast<std::int32_t>(kEaSize + kErSize + kEdSize),
    static_cast<std::int32_t>(kEaSize + kErSize + kEdSize + kRaSize)};
constexpr std::int32_t kTrash = static_cast<std::int32_t>(kEaSize + kErSize + kEdSize + kRaSize + kDaSize);
constexpr std::array<std::int32_t, 5> kTrashOf = {kTrash, kTrash + 8, kTrash + 16, kTrash + 24, kTrash + 32};
constexpr std::size_t kCellCount = static_cast<std::size_t>(kTrash) + 40;
// The vector kernel computes cell indices in float: exact below 2^24.
static_assert(kCellCount < (1u << 24));

// The five raw views in one block (View order) plus the trash cells, and per-cell counts for
// the mean.
struct RawViews {
  std::vector<double> cells;
  std::vector<std::uint32_t> counts;
  std::array<double*, 5> view{};
  bool finite = true;  // every cell is finite (else the resize takes the full exact path)

  RawViews() {
    cells.assign(kCellCount, 0.0);
    counts.assign(kCellCount, 0);
    for (std::size_t i = 0; i < 5; ++i) view[i] = cells.data() + kRawOffsets[i];
  }

  // View i as a grid.
  void copy_out(std::size_t i, Grid& g) const {
    const GridShape shape = raw_shape(kViews[i]);
    if (g.rows != shape.rows || g.cols != shape.cols || g.values.size() != kRawSizes[i]) g = Grid(shape.rows, shape.cols);
    std::memcpy(g.values.data(), view[i], sizeof(double) * kRawSizes[i]);
  }

  // A grid (of raw_shape) into view i.
  void copy_in(std::size_t i, const Grid& g) { std::memcpy(view[i], g.values.data(), sizeof(double) * kRawSizes[i]); }
};

// The binning runs in two steps: first every point's five cell indices (into RawViews::cells,
// the view's trash cell for a skipped point) and its value, vectorized; then the cell updates,
// view by view, in point order (so sums add in the spec's order). The split makes the updates
// a short branch-free loop, and lets the two-thread path split both steps by views (each task
// computes and updates the cells of its own views). One view at a time because its cells then
// mostly stay in the L1 cache (measured 14 µs for the five views of 5000 points, against 21 µs
// for all five per point).
struct PointCells {
  std::array<std::vector<std::int32_t>, 5> index;  // per view
  std::vector<double> value;

  void resize(std::size_t n) {
    if (value.size() >= n) return;
    for (auto& v : index) v.resize(n);
    value.resize(n);
  }
};

// The five cell indices of one point's bins.
inline void store_cells(const Bins& b, PointCells& pc, std::size_t i) {
  pc.index[0][i] = kRawOffsets[0] + b.e * kAzimuthBins + b.a;
  pc.index[1][i] = kRawOffsets[1] + b.e * kRangeBins + b.r;
  pc.index[2][i] = kRawOffsets[2] + b.e * kDopplerBins + b.d;
  pc.index[3][i] = kRawOffsets[3] + b.r * kAzimuthBins + b.a;
  pc.index[4][i] = kRawOffsets[4] + b.d * kAzimuthBins + b.a;
  pc.value[i] = b.value;
}

// Points [begin, end) through the scalar Binner::bin.
void cells_scalar(const Binner& binner, const ProjectedPoint* p, std::size_t begin, std::size_t end, PointCells& pc,
                  double& largest) {
  Bins b{};
  for (std::size_t i = begin; i < end; ++i) {
    if (binner.bin(p[i], b)) {
      store_cells(b, pc, i);
      largest = largest < b.value ? b.value : largest;
    } else {
      for (std::size_t k = 0; k < 5; ++k) pc.index[k][i] = kTrashOf[k];
      pc.value[i] = 0;
    }
  }
}

// The vector kernel bins in single precision and proves, lane by lane, that the result is the
// bin of the spec's double expression; lanes it cannot prove go to Binner::bin.
//
// Per axis, q_f = fl32(fl32(x − min_f) · scale_f) with min_f = fl32(min) and scale_f =
// fl32(bins / span) (u and v: min = 0, bins 43 and 27, span width − 1 and height − 1), where the
// spec's value is q_d = fl64(fl64(fl64(x − min) · bins) / span). Both are close to the exact
// q = (x − min) · bins / span: |q_f − q| ≤ 2^-24 · (|min| · bins / span + 3 |q|) · (1 + 2^-20)
// (the roundings of min_f, of the difference, of scale_f and of the product), |q_d − q| ≤
// 3.01 · 2^-53 · |q|. Only |q| ≤ 320 needs an exact bin (beyond it every axis is outside its
// grid, or clamped, the same way whatever the bin), so with μ, the largest such bound at
// |q| = 320 over the four axes, |q_f − round(q_f)| ≤ 0.5 − μ implies round(q_d) = round(q_f):
// q_d lies within μ of q_f, so strictly inside the same integer's half-open interval. The
// rounding itself is exact: (q + 1.5 · 2^23) − 1.5 · 2^23 is round-half-to-even for |q| < 2^22,
// and q − round(q) is exact there (Sterbenz); beyond 2^22 the result keeps q's sign and size
// (far outside the grids), and a lane that looks like a tie there just takes the exact path.
// NaN fails every comparison below (so the point is skipped, Doppler by an explicit test);
// ±inf bins like any huge value. When min_f or scale_f would overflow or underflow, or μ is
// not small (a minimum far from zero next to a short span), the frame takes Binner::bin alone.
//
// The value test is exact too: double(x) − value_min ≥ 0 ⇔ double(x) ≥ value_min ⇔ x ≥
// value_floor, the least float not below value_min. The value itself is computed in double,
// as in bin().
struct FloatBinning {
  float azimuth_scale = 0, elevation_scale = 0, range_scale = 0, doppler_scale = 0;
  float range_min = 0, doppler_min = 0;
  float value_floor = 0;
  float tie_limit = 0;  // a lane with |q − round(q)| above this takes the exact path
  double value_min = 0;
  float azimuth_last = 0, elevation_last = 0;  // the last bin of the (extended) camera frame
  bool usable = false;

  explicit FloatBinning(const Binner& bn) {
    if (!(bn.range_span > 0 && bn.doppler_span > 0)) return;  // degenerate spans: bin() handles them
    double mu = 0;
    bool ok = true;
    auto axis = [&](double min, double bins, double span, float& min_f, float& scale_f) {
      const double scale = bins / span;
      scale_f = static_cast<float>(scale);
      min_f = static_cast<float>(min);
      // The scale stays a normal float well above 1e-30, so an overflowed difference (|x −
      // min_f| ≥ 3.4e38 − 1e30) still means |q| far above 320.
      ok = ok && std::fabs(min) <= 1e30 && scale >= 1e-30 && scale <= 1e30;
      const double bound = 0x1p-24 * (std::fabs(min) * scale + 3 * 320.0) * (1 + 0x1p-20) + 3.01 * 0x1p-53 * 320 + 0x1p-100;
      mu = std::max(mu, bound);
    };
    float unused_min = 0;
    axis(0, kAzimuthBins - 1, bn.width_m1, unused_min, azimuth_scale);
    axis(0, kElevationBins - 1, bn.height_m1, unused_min, elevation_scale);
    axis(bn.range_min, kRangeBins - 1, bn.range_span, range_min, range_scale);
    axis(bn.doppler_min, kDopplerBins - 1, bn.doppler_span, doppler_min, doppler_scale);
    if (!ok || !(mu <= 0x1p-8)) return;
    tie_limit = static_cast<float>(0.5 - mu);
    if (static_cast<double>(tie_limit) > 0.5 - mu) tie_limit = std::nextafter(tie_limit, 0.f);
    value_min = bn.value_min;
    value_floor = static_cast<float>(value_min);
    if (static_cast<double>(value_floor) < value_min)
      value_floor = std::nextafter(value_floor, std::numeric_limits<float>::infinity());
    azimuth_last = kAzimuthBins - 1;
    elevation_last = kElevationBins - 1;
    usable = true;
  }
};

// W lanes of each type (a `using` alias drops a dependent vector_size; a typedef keeps it).
template <int W>
struct Lanes {
  typedef float F __attribute__((vector_size(4 * W)));
  typedef std::int32_t I __attribute__((vector_size(4 * W)));  // the mask type of an F comparison
  typedef double D __attribute__((vector_size(8 * W)));
};
using F4 = Lanes<4>::F;
using F8 = Lanes<8>::F;

// (GCC warns that 32-byte vector values change the ABI of functions compiled without AVX; the
// 8-lane helpers are only ever inlined into the AVX2 kernel, so no such call exists.)
#pragma GCC diagnostic ignored "-Wpsabi"

// _mm_shuffle_ps(a, b, _MM_SHUFFLE(z, y, x, w)) in every 128-bit lane, as a generic vector
// operation (GCC emits shufps or vshufps for the instruction set of the function it is inlined
// into).
template <int w, int x, int y, int z>
[[gnu::always_inline]] inline F4 shuffle(F4 a, F4 b) {
  return __builtin_shufflevector(a, b, w, x, 4 + y, 4 + z);
}
template <int w, int x, int y, int z>
[[gnu::always_inline]] inline F8 shuffle(F8 a, F8 b) {
  return __builtin_shufflevector(a, b, w, x, 8 + y, 8 + z, 4 + w, 4 + x, 12 + y, 12 + z);
}

[[gnu::always_inline]] inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// Floats [k, k + 4) of a block of four points; with eight lanes, the same of the next block of
// four in the upper half.
template <class F>
[[gnu::always_inline]] inline F load_quarter(const float* block, int k);
template <>
[[gnu::always_inline]] inline F4 load_quarter<F4>(const float* block, int k) {
  return load4(block + k);
}
template <>
[[gnu::always_inline]] inline F8 load_quarter<F8>(const float* block, int k) {
  return __builtin_shufflevector(load4(block + k), load4(block + 24 + k), 0, 1, 2, 3, 4, 5, 6, 7);
}

// Whether any lane of a mask is set.
template <class I>
[[gnu::always_inline]] inline bool any_lane(I mask) {
  std::uint64_t words[sizeof(I) / 8];
  std::memcpy(words, &mask, sizeof mask);
  std::uint64_t any = 0;
  for (std::uint64_t w : words) any |= w;
  return any != 0;
}

static_assert(sizeof(ProjectedPoint) == 6 * sizeof(float) && std::is_standard_layout_v<ProjectedPoint>);

// The fields of W consecutive points, one vector per field: the records of four points are six
// loads of four floats, transposed with eleven shuffles (GCC's element-by-element gather measured
// several times slower).
template <class F>
struct PointFields {
  F u, v, range, doppler, value;
};
template <class F, bool kRcs>
[[gnu::always_inline]] inline PointFields<F> load_fields(const ProjectedPoint* p) {
  const float* const f = &p->u_px;  // u v range power doppler rcs, 24 bytes a point
  // q0 = u0 v0 r0 P0, q1 = d0 R0 u1 v1, q2 = r1 P1 d1 R1, q3 = u2 v2 r2 P2, q4 = d2 R2 u3 v3,
  // q5 = r3 P3 d3 R3 (r range, P power, d Doppler, R RCS).
  const F q0 = load_quarter<F>(f, 0), q1 = load_quarter<F>(f, 4), q2 = load_quarter<F>(f, 8);
  const F q3 = load_quarter<F>(f, 12), q4 = load_quarter<F>(f, 16), q5 = load_quarter<F>(f, 20);
  const F uv01 = shuffle<0, 1, 2, 3>(q0, q1), uv23 = shuffle<0, 1, 2, 3>(q3, q4);  // u0 v0 u1 v1
  const F rp01 = shuffle<2, 3, 0, 1>(q0, q2), rp23 = shuffle<2, 3, 0, 1>(q3, q5);  // r0 P0 r1 P1
  const F dr01 = shuffle<0, 1, 2, 3>(q1, q2), dr23 = shuffle<0, 1, 2, 3>(q4, q5);  // d0 R0 d1 R1
  PointFields<F> out;
  out.u = shuffle<0, 2, 0, 2>(uv01, uv23);
  out.v = shuffle<1, 3, 1, 3>(uv01, uv23);
  out.range = shuffle<0, 2, 0, 2>(rp01, rp23);
  out.doppler = shuffle<0, 2, 0, 2>(dr01, dr23);
  out.value = kRcs ? shuffle<1, 3, 1, 3>(dr01, dr23) : shuffle<1, 3, 1, 3>(rp01, rp23);
  return out;
}

// Which views' cell indices a binning pass stores: all five (one thread), or those of one of the
// two-thread path's view groups (EA, ER, ED; RA, DA), each computed by the thread that updates
// them.
enum class CellGroup { kAll, kElevationViews, kAzimuthViews };

struct ViewRange {
  std::size_t first = 0;
  std::size_t count = 0;
};

// The views of a group, in View order: EA, ER, ED are views 0–2, RA and DA 3–4.
constexpr ViewRange group_views(CellGroup group) {
  switch (group) {
    case CellGroup::kElevationViews: return {0, 3};
    case CellGroup::kAzimuthViews: return {3, 2};
    case CellGroup::kAll: break;
  }
  return {0, 5};
}

constexpr bool group_stores(CellGroup group, std::size_t view) {
  const ViewRange range = group_views(group);
  return view >= range.first && view < range.first + range.count;
}

// Points [begin, end) through FloatBinning, W at a time; always inlined, so that it is
// compiled for the instruction set of its caller (cells_sse2 or cells_avx2 below). Points near
// a tie and the last < W points go to cells_scalar (which stores all five views' cells).
template <int W, bool kRcs, CellGroup kGroup>
[[gnu::always_inline]] inline void cells_vector(const Binner& bn, const FloatBinning& fb,
                                                const ProjectedPoint* __restrict p, std::size_t begin,
                                                std::size_t end, PointCells& pc, double& largest) {
  using F = typename Lanes<W>::F;
  using I = typename Lanes<W>::I;
  using D4 = typename Lanes<4>::D;
  constexpr float kMagic = 12582912.0f;  // 1.5 · 2^23
  const F zero = F{};
  // The constants as locals: the stores below may alias anything, so members of `fb` would be
  // reloaded after each of them.
  const F azimuth_scale = zero + fb.azimuth_scale, elevation_scale = zero + fb.elevation_scale;
  const F range_scale = zero + fb.range_scale, doppler_scale = zero + fb.doppler_scale;
  const F range_min = zero + fb.range_min, doppler_min = zero + fb.doppler_min;
  const F value_floor = zero + fb.value_floor, tie_limit = zero + fb.tie_limit;
  const F azimuth_last = zero + fb.azimuth_last, elevation_last = zero + fb.elevation_last;
  const I magnitude_bits = I{} + 0x7fffffff;
  const double value_min = fb.value_min;
  std::int32_t* __restrict const out_ea = pc.index[0].data();
  std::int32_t* __restrict const out_er = pc.index[1].data();
  std::int32_t* __restrict const out_ed = pc.index[2].data();
  std::int32_t* __restrict const out_ra = pc.index[3].data();
  std::int32_t* __restrict const out_da = pc.index[4].data();
  double* __restrict const out_value = pc.value.data();
  F top = zero - std::numeric_limits<float>::infinity();  // lane-wise largest kept value field
  std::size_t i = begin;
  for (; i + W <= end; i += W) {
    const PointFields<F> x = load_fields<F, kRcs>(p + i);
    const F qa = x.u * azimuth_scale;
    const F qe = x.v * elevation_scale;
    const F qr = (x.range - range_min) * range_scale;
    const F qd = (x.doppler - doppler_min) * doppler_scale;
    auto nearest = [&](F q) __attribute__((always_inline)) { return (q + kMagic) - kMagic; };
    auto near_tie = [&](F q, F n) __attribute__((always_inline)) {
      const F distance = reinterpret_cast<F>(reinterpret_cast<I>(q - n) & magnitude_bits);
      return distance > tie_limit;
    };
    const F na = nearest(qa), ne = nearest(qe), nr = nearest(qr), nd = nearest(qd);
    const I exact = near_tie(qa, na) | near_tie(qe, ne) | near_tie(qr, nr) | near_tie(qd, nd);
    const I keep = (na >= zero) & (na <= azimuth_last) & (ne >= zero) & (ne <= elevation_last) & (nr >= zero) &
                   (nd == nd) & (x.value >= value_floor) & ~exact;
    const F r = nr < kRangeBins - 1.0f ? nr : kRangeBins - 1.0f;
    const F d = nd < zero ? zero : (nd < kDopplerBins - 1.0f ? nd : kDopplerBins - 1.0f);
    // Cell indices in float (exact: integers below 2^24), the trash cell for a skipped lane.
    auto cell = [&](F index, std::size_t view) __attribute__((always_inline)) {
      return __builtin_convertvector(keep ? index + static_cast<float>(kRawOffsets[view])
                                          : zero + static_cast<float>(kTrashOf[view]), I);
    };
    if constexpr (group_stores(kGroup, 0)) {
      const I c_ea = cell(ne * static_cast<float>(kAzimuthBins) + na, 0);
      const I c_er = cell(ne * static_cast<float>(kRangeBins) + r, 1);
      const I c_ed = cell(ne * static_cast<float>(kDopplerBins) + d, 2);
      std::memcpy(out_ea + i, &c_ea, sizeof c_ea);
      std::memcpy(out_er + i, &c_er, sizeof c_er);
      std::memcpy(out_ed + i, &c_ed, sizeof c_ed);
    }
    if constexpr (group_stores(kGroup, 3)) {
      const I c_ra = cell(r * static_cast<float>(kAzimuthBins) + na, 3);
      const I c_da = cell(d * static_cast<float>(kAzimuthBins) + na, 4);
      std::memcpy(out_ra + i, &c_ra, sizeof c_ra);
      std::memcpy(out_da + i, &c_da, sizeof c_da);
    }
    // The values in double as bin() computes them, four at a time (vector registers hold four).
    for (int k = 0; k < W; k += 4) {
      const F4 quarter = {x.value[k], x.value[k + 1], x.value[k + 2], x.value[k + 3]};
      const D4 value = __builtin_convertvector(quarter, D4) - value_min;
      std::memcpy(out_value + i + k, &value, sizeof value);
    }
    top = (keep & (top < x.value)) ? x.value : top;
    if (__builtin_expect(any_lane(exact), 0)) {
      for (int k = 0; k < W; ++k)
        if (exact[k] != 0) cells_scalar(bn, p, i + k, i + k + 1, pc, largest);
    }
  }
  // The largest kept value: double(x) − value_min is monotone in x.
  for (int k = 0; k < W; ++k) {
    const double v = static_cast<double>(top[k]) - value_min;
    largest = largest < v ? v : largest;
  }
  cells_scalar(bn, p, i, end, pc, largest);  // the last < W points
}

// The vector kernel compiled twice: for the baseline x86-64 instruction set (SSE2, four lanes)
// and for AVX2 (eight), chosen at run time. Both compute the same bits (IEEE add, multiply,
// compare and conversion, no FMA: the file is compiled with -ffp-contract=off and the AVX2
// variant does not enable FMA), which are those of Binner::bin.
// The kernel's six instances (power or RCS, three cell groups) for W lanes.
template <int W>
[[gnu::always_inline]] inline void cells_dispatch(const Binner& bn, const FloatBinning& fb, const ProjectedPoint* p,
                                                  std::size_t begin, std::size_t end, PointCells& pc, double& largest,
                                                  CellGroup group) {
  switch (group) {
    case CellGroup::kAll:
      if (bn.rcs) return cells_vector<W, true, CellGroup::kAll>(bn, fb, p, begin, end, pc, largest);
      return cells_vector<W, false, CellGroup::kAll>(bn, fb, p, begin, end, pc, largest);
    case CellGroup::kElevationViews:
      if (bn.rcs) return cells_vector<W, true, CellGroup::kElevationViews>(bn, fb, p, begin, end, pc, largest);
      return cells_vector<W, false, CellGroup::kElevationViews>(bn, fb, p, begin, end, pc, largest);
    case CellGroup::kAzimuthViews:
      if (bn.rcs) return cells_vector<W, true, CellGroup::kAzimuthViews>(bn, fb, p, begin, end, pc, largest);
      return cells_vector<W, false, CellGroup::kAzimuthViews>(bn, fb, p, begin, end, pc, largest);
  }
}

void cells_sse2(const Binner& bn, const FloatBinning& fb, const ProjectedPoint* p, std::size_t begin, std::size_t end,
                PointCells& pc, double& largest, CellGroup group) {
  cells_dispatch<4>(bn, fb, p, begin, end, pc, largest, group);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define RADAR4D_HEATMAP_AVX2 1
std::atomic<bool> force_baseline{false};  // use_baseline_kernels_for_testing
std::atomic<int> forced_phase{-1};         // use_horizontal_phase_for_testing

__attribute__((target("avx2"))) void cells_avx2(const Binner& bn, const FloatBinning& fb, const ProjectedPoint* p,
                                                 std::size_t begin, std::size_t end, PointCells& pc, double& largest,
                                                 CellGroup group) {
  cells_dispatch<8>(bn, fb, p, begin, end, pc, largest, group);
}

bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes && !force_baseline.load(std::memory_order_relaxed);
}
#endif

// The cells of points [begin, end) (at least those of `group`'s views); `largest` is raised to
// their largest kept value.
void compute_cells(const Binner& binner, std::span<const ProjectedPoint> points, std::size_t begin, std::size_t end,
                   PointCells& pc, double& largest, CellGroup group = CellGroup::kAll) {
  const FloatBinning fb(binner);
  if (!fb.usable) return cells_scalar(binner, points.data(), begin, end, pc, largest);
#ifdef RADAR4D_HEATMAP_AVX2
  if (have_avx2()) return cells_avx2(binner, fb, points.data(), begin, end, pc, largest, group);
#endif
  cells_sse2(binner, fb, points.data(), begin, end, pc, largest, group);
}

// The cell updates of views [first, first + count) for all points, one view at a time, in
// point order; mode 0 max, 1 sum, 2 sum and count (for the mean).
template <int kMode>
void update_view(RawViews& raw, const PointCells& pc, std::size_t view, std::size_t n) {
  double* __restrict const cells = raw.cells.data();
  std::uint32_t* __restrict const counts = raw.counts.data();
  const std::int32_t* __restrict const index = pc.index[view].data();
  const double* __restrict const value = pc.value.data();
  for (std::size_t i = 0; i < n; ++i) {
    double& c = cells[index[i]];
    if constexpr (kMode == 0) {
      c = c < value[i] ? value[i] : c;  // the cell is kept when they compare equal, as Python's max does
    } else {
      c += value[i];
      if constexpr (kMode == 2) ++counts[index[i]];
    }
  }
}

void update_views(int mode, RawViews& raw, const PointCells& pc, std::size_t first, std::size_t count, std::size_t n) {
  for (std::size_t view = first; view < first + count; ++view) {
    if (mode == 0) update_view<0>(raw, pc, view, n);
    else if (mode == 1) update_view<1>(raw, pc, view, n);
    else update_view<2>(raw, pc, view, n);
  }
}

// The mean: views [first, first + count) divided by their counts.
void divide_by_counts(RawViews& raw, int first, int count) {
  const std::size_t begin = static_cast<std::size_t>(kRawOffsets[first]);
  const std::size_t end = static_cast<std::size_t>(kRawOffsets[first + count - 1]) + kRawSizes[first + count - 1];
  for (std::size_t i = begin; i < end; ++i)
    if (raw.counts[i] != 0) raw.cells[i] /= static_cast<double>(raw.counts[i]);
}

int update_mode(Realization realization) {
  const bool is_max = realization == Realization::kMaxPower || realization == Realization::kMaxRcs;
  const bool is_mean = realization == Realization::kMeanPower || realization == Realization::kMeanRcs;
  return is_max ? 0 : (is_mean ? 2 : 1);
}

// Values are >= 0, so the cells are finite when no sum can reach the largest double.
bool sums_finite(double largest, std::size_t n) { return largest <= 1e300 && n < 10'000'000; }

// Clears cells [begin, end) of `raw` (and their counts for the mean).
void clear(RawViews& raw, int mode, std::size_t begin = 0, std::size_t end = kCellCount) {
  std::memset(raw.cells.data() + begin, 0, sizeof(double) * (end - begin));
  if (mode == 2) std::memset(raw.counts.data() + begin, 0, sizeof(std::uint32_t) * (end - begin));
}

// Bins the frame into `raw` (which it clears first), one thread.
void bin_into(std::span<const ProjectedPoint> points, const PointStatistics& stats, Realization realization,
              ImageSize image, RawViews& raw, PointCells& pc) {
  const Binner binner(stats, realization, image);
  const int mode = update_mode(realization);
  clear(raw, mode);
  pc.resize(points.size());
  double largest = 0;
  compute_cells(binner, points, 0, points.size(), pc, largest);
  update_views(mode, raw, pc, 0, 5, points.size());
  if (mode == 2) divide_by_counts(raw, 0, 5);
  raw.finite = sums_finite(largest, points.size());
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

// One output row from two input rows. The first values up to a 32-byte boundary of `d` go one by
// one, so that the vectorized loop (four doubles per AVX2 store) never splits a cache line: large
// grids come from malloc's mmap path, 16 bytes past a page boundary, where every other 32-byte
// store would (measured 30 % slower).
inline void vertical_row(const double* __restrict s0, const double* __restrict s1, double b0, double b1,
                         double* __restrict d, int cols) {
  int x = 0;
  for (; x < cols && (reinterpret_cast<std::uintptr_t>(d + x) & 31) != 0; ++x) d[x] = s0[x] * b0 + s1[x] * b1;
  for (; x < cols; ++x) d[x] = s0[x] * b0 + s1[x] * b1;
}

// The horizontal pass vectorized along a row, for upsampling (44 → 128 reads 11 inputs per 32
// outputs): where four consecutive outputs read at most four consecutive inputs, those four
// are one load, and S[s] and S[s + 1] of each output are two permutations of it (AVX2's
// vpermps, on the doubles' halves); then the same multiply and add per value as
// horizontal_row. Outputs before `first` and from first + 4 · groups on (the copied ones among
// them) take horizontal_row's arithmetic one by one.
struct PermutedGroups {
  int first = 0;                          // the first output of group 0
  int groups = 0;
  std::vector<int> load_from;             // per group: the first of the four inputs loaded
  std::vector<std::int32_t> lower, upper;  // per group, 8 float lanes: S[s] and S[s + 1] in the load
};

PermutedGroups permuted_groups(const AxisTable& t, int first) {
  PermutedGroups pg;
  pg.first = first;
  for (int dx = first; dx + 3 < t.copy_from && t.src >= 4; dx += 4) {
    const int from = std::min(t.offset[dx], t.src - 4);
    bool fits = true;
    for (int k = 0; k < 4; ++k) fits = fits && t.offset[dx + k] >= from && t.offset[dx + k] + 1 <= from + 3;
    if (!fits) break;
    pg.load_from.push_back(from);
    for (int k = 0; k < 4; ++k) {
      const int at = t.offset[dx + k] - from;
      pg.lower.insert(pg.lower.end(), {2 * at, 2 * at + 1});
      pg.upper.insert(pg.upper.end(), {2 * at + 2, 2 * at + 3});
    }
    ++pg.groups;
  }
  return pg;
}

// The outputs [from, to) of one row, as horizontal_row computes them.
inline void horizontal_outputs(const double* __restrict s, double* __restrict d, const AxisTable& t, int from, int to) {
  int dx = from;
  for (; dx < std::min(to, t.copy_from); ++dx) d[dx] = s[t.offset[dx]] * t.w0[dx] + s[t.offset[dx] + 1] * t.w1[dx];
  for (; dx < to; ++dx) d[dx] = s[t.offset[dx]];
}

#ifdef RADAR4D_HEATMAP_AVX2
// `rows` rows of `src` (t.src wide) through the table into `dst` (t.dst wide), two rows per
// step so that they share the loads of the permutations and weights. `by_phase[k]` are the
// groups that start at output 2k: a row 16 bytes past a 32-byte boundary (malloc's large blocks
// are) computes its first two outputs one by one and then takes the groups of phase 1, so that
// every group is one aligned 32-byte store, where it was two 16-byte stores so as not to split
// cache lines (see vertical_row); a few per cent faster on RA and DA (README, benchmarks).
__attribute__((target("avx2"))) void horizontal_rows_avx2(const double* __restrict src, int rows, const AxisTable& t,
                                                           const std::array<PermutedGroups, 2>& by_phase,
                                                           double* __restrict dst) {
  const std::size_t sw = static_cast<std::size_t>(t.src), dw = static_cast<std::size_t>(t.dst);
  // Every row has row 0's alignment when a row is a whole number of 32-byte blocks; then rows 16
  // bytes off take phase 1. Any other layout stores each group in 16-byte halves.
  const std::uintptr_t misalignment = reinterpret_cast<std::uintptr_t>(dst) & 31;
  const bool rows_alike = (dw & 3) == 0;
  const int forced = forced_phase.load(std::memory_order_relaxed);
  const int phase = forced >= 0 ? forced : (rows_alike && misalignment == 16 ? 1 : 0);
  const bool halves = !rows_alike || misalignment != static_cast<std::uintptr_t>(16 * phase);
  const PermutedGroups& pg = by_phase[phase];
  // The tables as local pointers: the vector stores may alias anything, so members would be
  // reloaded after every store.
  const int groups = pg.groups, first = pg.first;
  const int* __restrict const load_from = pg.load_from.data();
  const std::int32_t* __restrict const lower = pg.lower.data();
  const std::int32_t* __restrict const upper = pg.upper.data();
  const double* __restrict const w0 = t.w0.data() + first;
  const double* __restrict const w1 = t.w1.data() + first;
  // One output group of row s into d (d already advanced to the group's first output).
  auto group = [&](const double* s, double* d, int g, __m256i lo, __m256i up, __m256d a, __m256d b)
      __attribute__((always_inline, target("avx2"))) {
    const __m256 in = _mm256_castpd_ps(_mm256_loadu_pd(s + load_from[g]));
    const __m256d x0 = _mm256_castps_pd(_mm256_permutevar8x32_ps(in, lo));
    const __m256d x1 = _mm256_castps_pd(_mm256_permutevar8x32_ps(in, up));
    const __m256d out = _mm256_add_pd(_mm256_mul_pd(x0, a), _mm256_mul_pd(x1, b));
    if (halves) {
      _mm_storeu_pd(d + 4 * g, _mm256_castpd256_pd128(out));
      _mm_storeu_pd(d + 4 * g + 2, _mm256_extractf128_pd(out, 1));
    } else {
      _mm256_storeu_pd(d + 4 * g, out);
    }
  };
  int y = 0;
  for (; y + 1 < rows; y += 2) {  // two rows per step share the loads of the tables
    const double* const s0 = src + y * sw;
    double* const d0 = dst + y * dw;
    horizontal_outputs(s0, d0, t, 0, first);
    horizontal_outputs(s0 + sw, d0 + dw, t, 0, first);
    for (int g = 0; g < groups; ++g) {
      const __m256i lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lower + 8 * g));
      const __m256i up = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(upper + 8 * g));
      const __m256d a = _mm256_loadu_pd(w0 + 4 * g), b = _mm256_loadu_pd(w1 + 4 * g);
      group(s0, d0 + first, g, lo, up, a, b);
      group(s0 + sw, d0 + dw + first, g, lo, up, a, b);
    }
    horizontal_outputs(s0, d0, t, first + 4 * groups, t.dst);
    horizontal_outputs(s0 + sw, d0 + dw, t, first + 4 * groups, t.dst);
  }
  for (; y < rows; ++y) {
    const double* const s0 = src + y * sw;
    double* const d0 = dst + y * dw;
    horizontal_outputs(s0, d0, t, 0, first);
    for (int g = 0; g < groups; ++g)
      group(s0, d0 + first, g, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lower + 8 * g)),
            _mm256_loadu_si256(reinterpret_cast<const __m256i*>(upper + 8 * g)), _mm256_loadu_pd(w0 + 4 * g),
            _mm256_loadu_pd(w1 + 4 * g));
    horizontal_outputs(s0, d0, t, first + 4 * groups, t.dst);
  }
}
#endif

// The horizontal pass of `rows` rows with the kernel the CPU runs best.
void horizontal_rows(const double* src, int rows, const AxisTable& t, const std::array<PermutedGroups, 2>& by_phase,
                     double* dst) {
#ifdef RADAR4D_HEATMAP_AVX2
  if (have_avx2()) return horizontal_rows_avx2(src, rows, t, by_phase, dst);
#else
  (void)by_phase;
#endif
  for (int y = 0; y < rows; ++y)
    horizontal_row(src + static_cast<std::size_t>(y) * t.src, dst + static_cast<std::size_t>(y) * t.dst, t);
}

// The tables of the network's sizes, computed once per process.
const AxisTable& cached_horizontal(int src, int dst) {
  static const AxisTable t44 = horizontal_table(kAzimuthBins, 128);
  static const AxisTable t256 = horizontal_table(kRangeBins, 256);
  if (src == kAzimuthBins && dst == 128) return t44;
  if (src == kRangeBins && dst == 256) return t256;
  throw std::logic_error("cached_horizontal: no table for " + std::to_string(src) + " -> " + std::to_string(dst));
}

const std::array<PermutedGroups, 2>& cached_groups(int src, int dst) {
  static const std::array<PermutedGroups, 2> g44 = {permuted_groups(cached_horizontal(kAzimuthBins, 128), 0),
                                                    permuted_groups(cached_horizontal(kAzimuthBins, 128), 2)};
  if (src == kAzimuthBins && dst == 128) return g44;
  throw std::logic_error("cached_groups: no table for " + std::to_string(src) + " -> " + std::to_string(dst));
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

// Raw view i to its network size. Finite grids skip the identity passes (RA and DA are their
// horizontal pass, ER and ED their vertical pass); others go through resize_exact with both.
void resize_view(const RawViews& raw, std::size_t i, bool finite, HeatmapSet& out, std::vector<double>& scratch) {
  const View view = kViews[i];
  const GridShape from = raw_shape(view);
  const GridShape to = network_shape(view);
  prepare(out.views[i], to);
  double* const dst = out.views[i].values.data();
  const AxisTable& h = cached_horizontal(from.cols, to.cols);
  const AxisTable& v = cached_vertical(from.rows, to.rows);
  if (!finite) {
    resize_exact(raw.view[i], from.rows, from.cols, dst, to.rows, to.cols, h, v, scratch, false);
  } else if (from.rows == to.rows) {  // RA, DA: the horizontal pass only
    horizontal_rows(raw.view[i], from.rows, h, cached_groups(from.cols, to.cols), dst);
  } else if (from.cols != to.cols) {  // EA: both passes
    scratch.resize(static_cast<std::size_t>(from.rows) * to.cols);
    horizontal_rows(raw.view[i], from.rows, h, cached_groups(from.cols, to.cols), scratch.data());
    for (int dy = 0; dy < to.rows; ++dy)
      vertical_row(scratch.data() + static_cast<std::size_t>(v.row0[dy]) * to.cols,
                   scratch.data() + static_cast<std::size_t>(v.row1[dy]) * to.cols, v.w0[dy], v.w1[dy],
                   dst + static_cast<std::size_t>(dy) * to.cols, to.cols);
  } else {  // ER, ED: the vertical pass only
    resize_exact(raw.view[i], from.rows, from.cols, dst, to.rows, to.cols, h, v, scratch, true);
  }
}

#ifdef RADAR4D_HEATMAP_AVX2
// resize_view with everything it calls inlined and compiled for AVX2 (four doubles per vector
// operation in the vertical pass). IEEE multiply and add in either, never fused: the same bits.
__attribute__((target("avx2"), flatten)) void resize_view_avx2(const RawViews& raw, std::size_t i, bool finite,
                                                                HeatmapSet& out, std::vector<double>& scratch) {
  resize_view(raw, i, finite, out, scratch);
}
#endif

// resize_view with the kernels the CPU runs best.
// `finite`: every cell of the view is finite (else the resize takes the full exact path).
void resize_view_best(const RawViews& raw, std::size_t i, bool finite, HeatmapSet& out, std::vector<double>& scratch) {
#ifdef RADAR4D_HEATMAP_AVX2
  if (have_avx2()) return resize_view_avx2(raw, i, finite, out, scratch);
#endif
  resize_view(raw, i, finite, out, scratch);
}

// All five raw views to the network's sizes.
void resize_raw(const RawViews& raw, HeatmapSet& out, std::vector<double>& scratch) {
  for (std::size_t i = 0; i < kViews.size(); ++i) resize_view_best(raw, i, raw.finite, out, scratch);
}

// The per-thread storage of project_heatmaps_into (reused from frame to frame).
struct ProjectionScratch {
  RawViews raw;
  std::array<PointCells, 2> cells;            // one per view group (the one-thread path uses the first)
  std::array<std::vector<double>, 2> resize;  // one per view group
};

// bin_into then resize_raw, one thread.
void project_one_thread(std::span<const ProjectedPoint> points, const PointStatistics& stats, Realization realization,
                        HeatmapSet& out, ImageSize image, ProjectionScratch& s) {
  bin_into(points, stats, realization, image, s.raw, s.cells[0]);
  resize_raw(s.raw, out, s.resize[0]);
}

// The same on two threads, as two tasks that share nothing they write: task A bins every point
// into the cells of EA, ER and ED (81920 output values), task B into those of RA and DA (65536),
// and each then updates, divides (for the mean) and resizes its views. Every cell gets the same
// operations in the same order as on one thread, so the output is the same bits. Both tasks
// compute the bins of every point (a vector pass, under a fifth of a frame on one thread)
// rather than half of them each: handing the other half's cell indices over from the other core
// cost more than computing them (measured: README, benchmarks). Each writes its own cells, its
// own index arrays and its own grids.
// Run in an isolated region: a thread waiting here takes no unrelated TBB task (which could be
// another frame's projection using this thread's ProjectionScratch).
#ifdef RADAR4D_HAVE_TBB
// One view group of project_two_threads.
void project_view_group(const Binner& binner, int mode, std::span<const ProjectedPoint> points, CellGroup group,
                        RawViews& raw, PointCells& cells, HeatmapSet& out, std::vector<double>& scratch) {
  const auto [first, count] = group_views(group);
  const std::size_t n = points.size();
  const std::size_t cells_begin = static_cast<std::size_t>(kRawOffsets[first]);
  const std::size_t cells_end =
      first + count == kViews.size() ? kCellCount : static_cast<std::size_t>(kRawOffsets[first + count]);
  clear(raw, mode, cells_begin, cells_end);  // group B's range includes the trash cells, which nobody reads
  cells.resize(n);
  double largest = 0;
  compute_cells(binner, points, 0, n, cells, largest, group);
  const bool finite = sums_finite(largest, n);
  update_views(mode, raw, cells, first, count, n);
  if (mode == 2) divide_by_counts(raw, static_cast<int>(first), static_cast<int>(count));
  for (std::size_t i = first; i < first + count; ++i) resize_view_best(raw, i, finite, out, scratch);
}

void project_two_threads(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                         Realization realization, HeatmapSet& out, ImageSize image, ProjectionScratch& s) {
  const Binner binner(stats, realization, image);
  const int mode = update_mode(realization);
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_invoke(
        [&] {
          project_view_group(binner, mode, points, CellGroup::kElevationViews, s.raw, s.cells[0], out, s.resize[0]);
        },
        [&] {
          project_view_group(binner, mode, points, CellGroup::kAzimuthViews, s.raw, s.cells[1], out, s.resize[1]);
        });
  });
}

#endif  // RADAR4D_HAVE_TBB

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
  thread_local PointCells cells;
  bin_into(points, stats, realization, image, raw, cells);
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
  project_heatmaps_into(points, stats, realization, out, image, HeatmapThreads::kAuto);
}

void project_heatmaps_into(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                           Realization realization, HeatmapSet& out, ImageSize image, HeatmapThreads threads) {
  thread_local ProjectionScratch scratch;
#ifdef RADAR4D_HAVE_TBB
  const bool two = threads == HeatmapThreads::kTwo ||
                   (threads == HeatmapThreads::kAuto && tbb::this_task_arena::max_concurrency() > 1);
  if (two) {
    project_two_threads(points, stats, realization, out, image, scratch);
    return;
  }
#else
  (void)threads;
#endif
  project_one_thread(points, stats, realization, out, image, scratch);
}

HeatmapSet project_heatmaps(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                            Realization realization, ImageSize image) {
  HeatmapSet out;
  project_heatmaps_into(points, stats, realization, out, image);
  return out;
}

void use_horizontal_phase_for_testing(int phase) {
#ifdef RADAR4D_HEATMAP_AVX2
  if (phase < -1 || phase > 1) throw std::invalid_argument("use_horizontal_phase_for_testing: phase " + std::to_string(phase));
  forced_phase.store(phase, std::memory_order_relaxed);
#else
  (void)phase;
#endif
}

void use_baseline_kernels_for_testing(bool baseline) {
#ifdef RADAR4D_HEATMAP_AVX2
  force_baseline.store(baseline, std::memory_order_relaxed);
#else
  (void)baseline;
#endif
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
