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

  // Whether cells_vector (below) applies: both spans are > 0 and every QuotientRounder has its
  // fast path.
  bool vectorizable() const {
    return range_span > 0 && doppler_span > 0 && azimuth.fast && elevation.fast && range.fast && doppler.fast;
  }
};

constexpr std::size_t kEaSize = static_cast<std::size_t>(kElevationBins) * kAzimuthBins;
constexpr std::size_t kErSize = static_cast<std::size_t>(kElevationBins) * kRangeBins;
constexpr std::size_t kEdSize = static_cast<std::size_t>(kElevationBins) * kDopplerBins;
constexpr std::size_t kRaSize = static_cast<std::size_t>(kRangeBins) * kAzimuthBins;
constexpr std::size_t kDaSize = static_cast<std::size_t>(kDopplerBins) * kAzimuthBins;
constexpr std::array<std::size_t, 5> kRawSizes = {kEaSize, kErSize, kEdSize, kRaSize, kDaSize};
// Where each view starts in RawViews::cells, and the extra "trash" cells after the five views
// that a skipped point's updates go to (so the update loop has no branch; nothing reads them):
// one for EA, ER and ED, another, a cache line away, for RA and DA, as the two-thread path
// updates these two groups at the same time.
constexpr std::array<std::int32_t, 5> kRawOffsets = {
    0, static_cast<std::int32_t>(kEaSize), static_cast<std::int32_t>(kEaSize + kErSize),
    static_cast<std::int32_t>(kEaSize + kErSize + kEdSize),
    static_cast<std::int32_t>(kEaSize + kErSize + kEdSize + kRaSize)};
constexpr std::int32_t kTrash = static_cast<std::int32_t>(kEaSize + kErSize + kEdSize + kRaSize + kDaSize);
constexpr std::array<std::int32_t, 5> kTrashOf = {kTrash, kTrash, kTrash, kTrash + 8, kTrash + 8};
constexpr std::size_t kCellCount = static_cast<std::size_t>(kTrash) + 16;
// The views whose columns (azimuth) change size are stored with row pairs interleaved
// (element (y, x) at ((y / 2) · cols + x) · 2 + y % 2), so the horizontal pass computes two
// rows per vector operation; ER and ED are row-major.
constexpr std::array<bool, 5> kInterleaved = {true, false, false, true, true};
static_assert(kElevationBins % 2 == 0 && kRangeBins % 2 == 0 && kDopplerBins % 2 == 0);

inline std::size_t interleaved_index(std::size_t row, std::size_t col, std::size_t cols) {
  return ((row >> 1) * cols + col) * 2 + (row & 1);
}

// The five raw views in one block (View order) plus the trash cell, and per-cell counts for the
// mean.
struct RawViews {
  std::vector<double> cells;
  std::vector<std::uint32_t> counts;
  std::array<double*, 5> view{};
  std::array<std::uint32_t*, 5> count{};
  bool finite = true;  // every cell is finite (else the resize takes the full exact path)

  RawViews() {
    cells.assign(kCellCount, 0.0);
    counts.assign(kCellCount, 0);
    for (std::size_t i = 0; i < 5; ++i) {
      view[i] = cells.data() + kRawOffsets[i];
      count[i] = counts.data() + kRawOffsets[i];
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

// The binning runs in two steps: first every point's five cell indices (into RawViews::cells,
// kTrash for a skipped point) and its value, vectorized; then the cell updates, in point order
// per view (so sums add in the spec's order). The split makes the updates a short branch-free
// loop, and lets the two-thread path share the first step and split the second by views.
struct PointCells {
  std::array<std::vector<std::int32_t>, 5> index;  // per view
  std::vector<double> value;
  double largest = 0;  // the largest value of a kept point (for the finiteness test)

  void resize(std::size_t n) {
    if (value.size() >= n) return;
    for (auto& v : index) v.resize(n);
    value.resize(n);
  }
};

// The five cell indices of one point's bins.
inline void store_cells(const Bins& b, PointCells& pc, std::size_t i) {
  pc.index[0][i] = kRawOffsets[0] + static_cast<std::int32_t>(interleaved_index(b.e, b.a, kAzimuthBins));
  pc.index[1][i] = kRawOffsets[1] + b.e * kRangeBins + b.r;
  pc.index[2][i] = kRawOffsets[2] + b.e * kDopplerBins + b.d;
  pc.index[3][i] = kRawOffsets[3] + static_cast<std::int32_t>(interleaved_index(b.r, b.a, kAzimuthBins));
  pc.index[4][i] = kRawOffsets[4] + static_cast<std::int32_t>(interleaved_index(b.d, b.a, kAzimuthBins));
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

// Binner::bin for W points per step, branch-free (GCC vector types: GCC 12's auto-vectorizer
// gives up on this loop); possible when Binner::vectorizable(). The same IEEE operations as
// bin() in every lane (no FMA: the file is compiled with -ffp-contract=off and the AVX2 variant
// does not enable FMA), so the results do not depend on the vector width. Points near a tie go
// to bin(). Always inlined, so that it is compiled for the instruction set of its caller
// (cells_sse2 or cells_avx2 below).
// W lanes of each type (a `using` alias drops a dependent vector_size; a typedef keeps it).
template <int W>
struct Lanes {
  typedef double D __attribute__((vector_size(8 * W)));
  typedef std::int64_t L __attribute__((vector_size(8 * W)));  // the mask type of a D comparison
  typedef float F __attribute__((vector_size(4 * W)));
  typedef std::int32_t I __attribute__((vector_size(4 * W)));
};

// (GCC warns, at the end of the file, that 32-byte vector values change the ABI of functions
// compiled without AVX; these are only ever inlined, so no such call exists.)
#pragma GCC diagnostic ignored "-Wpsabi"
template <int W>
[[gnu::always_inline]] inline void cells_vector(const Binner& bn, const ProjectedPoint* __restrict p,
                                                std::size_t begin, std::size_t end, PointCells& pc, double& largest) {
  using D = typename Lanes<W>::D;
  using L = typename Lanes<W>::L;
  using F = typename Lanes<W>::F;
  using I = typename Lanes<W>::I;
  const L sign = L{} | static_cast<std::int64_t>(0x8000000000000000ULL);
  const D magic = D{} + 6755399441055744.0;  // 1.5 · 2^52
  const D zero = D{};
  const double ia = bn.azimuth.inverse, ie = bn.elevation.inverse, ir = bn.range.inverse, id = bn.doppler.inverse;
  const double range_min = bn.range_min, doppler_min = bn.doppler_min, value_min = bn.value_min;
  const bool rcs = bn.rcs;
  std::int32_t* __restrict const out_ea = pc.index[0].data();
  std::int32_t* __restrict const out_er = pc.index[1].data();
  std::int32_t* __restrict const out_ed = pc.index[2].data();
  std::int32_t* __restrict const out_ra = pc.index[3].data();
  std::int32_t* __restrict const out_da = pc.index[4].data();
  double* __restrict const out_value = pc.value.data();
  D top = zero;  // lane-wise largest kept value
  std::size_t i = begin;
  for (; i + W <= end; i += W) {
    // (Element by element: an AVX2 gather per field measured twice as slow here.)
    F fu, fv, fr, fd, fval;
    for (int k = 0; k < W; ++k) {
      const ProjectedPoint& q = p[i + k];
      fu[k] = q.u_px;
      fv[k] = q.v_px;
      fr[k] = q.range_m;
      fd[k] = q.doppler_mps;
      fval[k] = rcs ? q.rcs_dbsm : q.power_db;
    }
    // float → double is exact, as static_cast<double> in bin().
    const D u = __builtin_convertvector(fu, D), v = __builtin_convertvector(fv, D);
    const D range_m = __builtin_convertvector(fr, D), doppler_mps = __builtin_convertvector(fd, D);
    const D value = __builtin_convertvector(fval, D) - value_min;
    const D qa = (u * static_cast<double>(kAzimuthBins - 1)) * ia;
    const D qe = (v * static_cast<double>(kElevationBins - 1)) * ie;
    const D qr = ((range_m - range_min) * static_cast<double>(kRangeBins - 1)) * ir;
    const D qd = ((doppler_mps - doppler_min) * static_cast<double>(kDopplerBins - 1)) * id;
    auto fabs_ = [&](D x) __attribute__((always_inline)) { return reinterpret_cast<D>(reinterpret_cast<L>(x) & ~sign); };
    // round_half_even for |q| < 2^51: q + 1.5 · 2^52 lies in [2^52, 2^53), where the spacing of
    // doubles is 1. It differs from round_half_even only in giving +0 instead of −0 for
    // q ∈ [−0.5, −0], which bins, compares and converts the same. For larger |q| the result is
    // still at least 2^50 in magnitude with q's sign: out of the grids, clamped or skipped, as
    // below; or near a tie, and then bin() decides.
    auto nearest = [&](D q) __attribute__((always_inline)) { return (q + magic) - magic; };
    // Near a tie: |q − n| ≥ 0.5 − 2^-30 (QuotientRounder). Unlike the scalar QuotientRounder,
    // |q| ≥ 2^20 is not sent to the division: such a point is outside the azimuth and elevation
    // grids, or clamped (range above, Doppler) or skipped (range below) the same whichever
    // integer it rounds to. NaN fails every comparison of `keep` below (nd's own test included).
    auto unsafe = [&](D q, D nq) __attribute__((always_inline)) { return fabs_(q - nq) >= 0.5 - 0x1p-30; };
    auto pick = [](L mask, D a, D b) __attribute__((always_inline)) {
      return reinterpret_cast<D>((mask & reinterpret_cast<L>(a)) | (~mask & reinterpret_cast<L>(b)));
    };
    const D na = nearest(qa), ne = nearest(qe), nr = nearest(qr), nd = nearest(qd);
    const L exact = unsafe(qa, na) | unsafe(qe, ne) | unsafe(qr, nr) | unsafe(qd, nd);
    const L keep = (na >= 0.0) & (na <= kAzimuthBins - 1.0) & (ne >= 0.0) & (ne <= kElevationBins - 1.0) &
                   (nr >= 0.0) & (nd == nd) & (value >= 0.0) & ~exact;
    const D r = pick(nr > kRangeBins - 1.0, zero + (kRangeBins - 1.0), nr);
    const D d = pick(nd < 0.0, zero, pick(nd > kDopplerBins - 1.0, zero + (kDopplerBins - 1.0), nd));
    // Bins of skipped lanes are 0 (in range for the integer conversion), their cells the trash.
    const I a_i = __builtin_convertvector(pick(keep, na, zero), I);
    const I e_i = __builtin_convertvector(pick(keep, ne, zero), I);
    const I r_i = __builtin_convertvector(pick(keep, r, zero), I);
    const I d_i = __builtin_convertvector(pick(keep, d, zero), I);
    const I keep_i = __builtin_convertvector(keep, I);  // −1 or 0
    auto cell = [&](I index, std::size_t view) __attribute__((always_inline)) {
      return ((index + kRawOffsets[view]) & keep_i) | (kTrashOf[view] & ~keep_i);
    };
    auto interleaved = [](I row, I col) __attribute__((always_inline)) {
      return (((row >> 1) * kAzimuthBins + col) << 1) + (row & 1);
    };
    const I c_ea = cell(interleaved(e_i, a_i), 0);
    const I c_er = cell(e_i * kRangeBins + r_i, 1);
    const I c_ed = cell(e_i * kDopplerBins + d_i, 2);
    const I c_ra = cell(interleaved(r_i, a_i), 3);
    const I c_da = cell(interleaved(d_i, a_i), 4);
    std::memcpy(out_ea + i, &c_ea, sizeof c_ea);
    std::memcpy(out_er + i, &c_er, sizeof c_er);
    std::memcpy(out_ed + i, &c_ed, sizeof c_ed);
    std::memcpy(out_ra + i, &c_ra, sizeof c_ra);
    std::memcpy(out_da + i, &c_da, sizeof c_da);
    std::memcpy(out_value + i, &value, sizeof value);
    top = pick(keep & (top < value), value, top);
    bool any_exact = false;
    for (int k = 0; k < W; ++k) any_exact |= exact[k] != 0;
    if (__builtin_expect(any_exact, 0)) {
      for (int k = 0; k < W; ++k)
        if (exact[k] != 0) cells_scalar(bn, p, i + k, i + k + 1, pc, largest);
    }
  }
  for (int k = 0; k < W; ++k) largest = largest < top[k] ? top[k] : largest;
  cells_scalar(bn, p, i, end, pc, largest);  // the last < W points
}

// The vector kernel compiled twice: for the baseline x86-64 instruction set (SSE2) and for AVX2,
// chosen at run time. Both compute the same bits (IEEE add, multiply, compare and conversion,
// no FMA), so the output does not depend on the machine.
void cells_sse2(const Binner& bn, const ProjectedPoint* p, std::size_t begin, std::size_t end, PointCells& pc,
                double& largest) {
  cells_vector<4>(bn, p, begin, end, pc, largest);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define RADAR4D_HEATMAP_AVX2 1
std::atomic<bool> force_baseline{false};  // use_baseline_kernels_for_testing

__attribute__((target("avx2"))) void cells_avx2(const Binner& bn, const ProjectedPoint* p, std::size_t begin,
                                                 std::size_t end, PointCells& pc, double& largest) {
  cells_vector<4>(bn, p, begin, end, pc, largest);
}

bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes && !force_baseline.load(std::memory_order_relaxed);
}
#endif

// The cells of points [begin, end); `largest` is raised to their largest kept value.
void compute_cells(const Binner& binner, std::span<const ProjectedPoint> points, std::size_t begin, std::size_t end,
                   PointCells& pc, double& largest) {
  if (!binner.vectorizable()) return cells_scalar(binner, points.data(), begin, end, pc, largest);
#ifdef RADAR4D_HEATMAP_AVX2
  if (have_avx2()) return cells_avx2(binner, points.data(), begin, end, pc, largest);
#endif
  cells_sse2(binner, points.data(), begin, end, pc, largest);
}

// The cell updates of views [first, first + count) for all points, in point order; mode 0 max,
// 1 sum, 2 sum and count (for the mean).
template <int kMode, int kFirst, int kCount>
void update_views(RawViews& raw, const PointCells& pc, std::size_t n) {
  double* __restrict const cells = raw.cells.data();
  std::uint32_t* __restrict const counts = raw.counts.data();
  const std::int32_t* idx[kCount];
  for (int k = 0; k < kCount; ++k) idx[k] = pc.index[kFirst + k].data();
  const double* const value = pc.value.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double v = value[i];
#pragma GCC unroll 5
    for (int k = 0; k < kCount; ++k) {
      double& c = cells[idx[k][i]];
      if constexpr (kMode == 0) {
        c = c < v ? v : c;  // the cell is kept when they compare equal, as Python's max does
      } else {
        c += v;
        if constexpr (kMode == 2) ++counts[idx[k][i]];
      }
    }
  }
}

template <int kFirst, int kCount>
void update_views(int mode, RawViews& raw, const PointCells& pc, std::size_t n) {
  if (mode == 0) update_views<0, kFirst, kCount>(raw, pc, n);
  else if (mode == 1) update_views<1, kFirst, kCount>(raw, pc, n);
  else update_views<2, kFirst, kCount>(raw, pc, n);
}

// The mean: views [first, first + count) divided by their counts.
void divide_by_counts(RawViews& raw, int first, int count) {
  const std::size_t begin = static_cast<std::size_t>(kRawOffsets[first]);
  const std::size_t end = first + count < 5 ? static_cast<std::size_t>(kRawOffsets[first + count]) : kRawSizes[4] + kRawOffsets[4];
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
  update_views<0, 5>(mode, raw, pc, points.size());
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

#ifdef RADAR4D_HEATMAP_AVX2
// horizontal_row_pairs for AVX2, four rows (two pairs) per step: each vector holds the four rows
// at one source column, S[s]·w0 + S[s+1]·w1 gives the four rows at one destination column (the
// same multiply and add per value as the scalar pass), and a 4 × 4 transpose turns four such
// columns into four row stores. Columns from copy_from on and any odd last pair take
// horizontal_row_pairs.
__attribute__((target("avx2"))) void horizontal_row_pairs_avx2(const double* __restrict interleaved, int pairs,
                                                                const AxisTable& t, double* __restrict out,
                                                                int out_stride) {
  const int* const offset = t.offset.data();
  const double* const w0 = t.w0.data();
  const double* const w1 = t.w1.data();
  const int copy_from = t.copy_from, dst = t.dst, src = t.src;
  const int vector_end = copy_from & ~3;
  int pair = 0;
  for (; pair + 1 < pairs; pair += 2) {
    const double* const p = interleaved + static_cast<std::size_t>(pair) * src * 2;
    const double* const q = p + static_cast<std::size_t>(src) * 2;
    double* const o0 = out + static_cast<std::size_t>(2 * pair) * out_stride;
    double* const o1 = o0 + out_stride;
    double* const o2 = o1 + out_stride;
    double* const o3 = o2 + out_stride;
    // The four rows at dx (a macro: a lambda would not be compiled for AVX2).
#define RADAR4D_COLUMN(dx)                                                                             \
  _mm256_add_pd(_mm256_mul_pd(_mm256_loadu2_m128d(q + 2 * offset[dx], p + 2 * offset[dx]), _mm256_set1_pd(w0[dx])), \
                _mm256_mul_pd(_mm256_loadu2_m128d(q + 2 * offset[dx] + 2, p + 2 * offset[dx] + 2),         \
                              _mm256_set1_pd(w1[dx])))
    int dx = 0;
    for (; dx < vector_end; dx += 4) {
      const __m256d r0 = RADAR4D_COLUMN(dx), r1 = RADAR4D_COLUMN(dx + 1);
      const __m256d r2 = RADAR4D_COLUMN(dx + 2), r3 = RADAR4D_COLUMN(dx + 3);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      _mm256_storeu_pd(o0 + dx, _mm256_permute2f128_pd(t0, t2, 0x20));
      _mm256_storeu_pd(o1 + dx, _mm256_permute2f128_pd(t1, t3, 0x20));
      _mm256_storeu_pd(o2 + dx, _mm256_permute2f128_pd(t0, t2, 0x31));
      _mm256_storeu_pd(o3 + dx, _mm256_permute2f128_pd(t1, t3, 0x31));
    }
    for (; dx < copy_from; ++dx) {
      alignas(32) double r[4];
      _mm256_store_pd(r, RADAR4D_COLUMN(dx));
      o0[dx] = r[0];
      o1[dx] = r[1];
      o2[dx] = r[2];
      o3[dx] = r[3];
    }
    for (; dx < dst; ++dx) {
      const int s0 = 2 * offset[dx];
      o0[dx] = p[s0];
      o1[dx] = p[s0 + 1];
      o2[dx] = q[s0];
      o3[dx] = q[s0 + 1];
    }
  }
#undef RADAR4D_COLUMN
  if (pair < pairs)
    horizontal_row_pairs(interleaved + static_cast<std::size_t>(pair) * src * 2, pairs - pair, t,
                         out + static_cast<std::size_t>(2 * pair) * out_stride, out_stride);
}
#endif

// The horizontal pass of row pairs with the kernel the CPU runs best.
void horizontal_row_pairs_best(const double* interleaved, int pairs, const AxisTable& t, double* out, int out_stride) {
#ifdef RADAR4D_HEATMAP_AVX2
  if (have_avx2()) return horizontal_row_pairs_avx2(interleaved, pairs, t, out, out_stride);
#endif
  horizontal_row_pairs(interleaved, pairs, t, out, out_stride);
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

// Raw view i to its network size. Finite grids take the fast path (the skipped identity passes
// and the two-row horizontal kernel); others are de-interleaved and go through resize_exact with
// both passes.
void resize_view(const RawViews& raw, std::size_t i, HeatmapSet& out, std::vector<double>& scratch) {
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
    return;
  }
  if (kInterleaved[i] && from.rows == to.rows) {  // RA, DA: the horizontal pass only
    horizontal_row_pairs_best(raw.view[i], from.rows / 2, h, dst, to.cols);
  } else if (kInterleaved[i]) {  // EA: both passes
    scratch.resize(static_cast<std::size_t>(from.rows) * to.cols);
    horizontal_row_pairs_best(raw.view[i], from.rows / 2, h, scratch.data(), to.cols);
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
__attribute__((target("avx2"), flatten)) void resize_view_avx2(const RawViews& raw, std::size_t i, HeatmapSet& out,
                                                                std::vector<double>& scratch) {
  resize_view(raw, i, out, scratch);
}
#endif

// resize_view with the kernels the CPU runs best.
void resize_view_best(const RawViews& raw, std::size_t i, HeatmapSet& out, std::vector<double>& scratch) {
#ifdef RADAR4D_HEATMAP_AVX2
  if (have_avx2()) return resize_view_avx2(raw, i, out, scratch);
#endif
  resize_view(raw, i, out, scratch);
}

// All five raw views to the network's sizes.
void resize_raw(const RawViews& raw, HeatmapSet& out, std::vector<double>& scratch) {
  for (std::size_t i = 0; i < kViews.size(); ++i) resize_view_best(raw, i, out, scratch);
}

// The per-thread storage of project_heatmaps_into (reused from frame to frame).
struct ProjectionScratch {
  RawViews raw;
  PointCells cells;
  std::array<std::vector<double>, 2> resize;  // one per view group
};

// bin_into then resize_raw, one thread.
void project_one_thread(std::span<const ProjectedPoint> points, const PointStatistics& stats, Realization realization,
                        HeatmapSet& out, ImageSize image, ProjectionScratch& s) {
  bin_into(points, stats, realization, image, s.raw, s.cells);
  resize_raw(s.raw, out, s.resize[0]);
}

// The same on two threads, in two steps of two tasks each (every cell gets the same operations
// in the same order as on one thread, so the output is the same bits):
//   1. the cell indices of the first and of the second half of the points (each task also
//      clears one view group's cells);
//   2. group A (EA, ER, ED: 81920 output values) and group B (RA, DA: 65536) each update their
//      cells in point order, divide for the mean, and resize. The groups write disjoint cells
//      (their trash cells too) and disjoint grids.
// Run in an isolated region: a thread waiting here takes no unrelated TBB task (which could be
// another frame's projection using this thread's ProjectionScratch).
#ifdef RADAR4D_HAVE_TBB
void project_two_threads(std::span<const ProjectedPoint> points, const PointStatistics& stats,
                         Realization realization, HeatmapSet& out, ImageSize image, ProjectionScratch& s) {
  const Binner binner(stats, realization, image);
  const int mode = update_mode(realization);
  const std::size_t n = points.size();
  s.cells.resize(n);
  const std::size_t half = (n / 2) & ~std::size_t{7};  // keep the first task's vector steps whole
  const std::size_t group_b = static_cast<std::size_t>(kRawOffsets[3]);
  double largest_a = 0, largest_b = 0;
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_invoke(
        [&] {
          clear(s.raw, mode, 0, group_b);
          compute_cells(binner, points, 0, half, s.cells, largest_a);
        },
        [&] {
          clear(s.raw, mode, group_b, kCellCount);
          compute_cells(binner, points, half, n, s.cells, largest_b);
        });
    s.raw.finite = sums_finite(std::max(largest_a, largest_b), n);
    tbb::parallel_invoke(
        [&] {
          update_views<0, 3>(mode, s.raw, s.cells, n);
          if (mode == 2) divide_by_counts(s.raw, 0, 3);
          for (std::size_t i = 0; i < 3; ++i) resize_view_best(s.raw, i, out, s.resize[0]);
        },
        [&] {
          update_views<3, 2>(mode, s.raw, s.cells, n);
          if (mode == 2) divide_by_counts(s.raw, 3, 2);
          for (std::size_t i = 3; i < 5; ++i) resize_view_best(s.raw, i, out, s.resize[1]);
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
