// radar4d_heatmap_bench: how fast one frame becomes the network's five views, against the NumPy
// implementation of the tests (the peer) and a cv::resize-based path.
//
// A deterministic 5000-point frame spread over the 640 × 512 image and the dataset statistics is
// projected (bin_points + resize to the network sizes, realization max-power):
//   1. ours: project_heatmaps_into on one thread (HeatmapThreads::kOne) and on two
//      (HeatmapThreads::kTwo, TBB tasks; what kAuto picks when the arena has two threads),
//      project_heatmaps (kAuto, new grids per frame), and the one-thread halves (bin_points;
//      resize_to_network, which also allocate and copy the grids they return);
//   2. OpenCV: bin_points then cv::resize(INTER_LINEAR) of each view (cv::setNumThreads(1)),
//      checked bit for bit against ours;
//   3. the peer: tests/infer/heatmap/reference_projection.py's vectorized projection of the same
//      points, timed inside /usr/bin/python3 (its own best and median over repeats).
// Figures are per frame, best and median over repeats (shared machines are noisy); the one- and
// two-thread runs alternate in rounds, so that both see the same machine load. Targets: ours
// <= 0.2 ms and >= 100x faster than NumPy (medians), reported for both, not enforced.
// Exit status 0 when the OpenCV path agrees with ours, 1 when not, 2 on a usage or setup error.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <tbb/task_arena.h>

#include "infer/dataset/dataset4d.hpp"
#include "infer/heatmap/heatmaps.hpp"

namespace fs = std::filesystem;
using namespace radar4d::infer;

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double best_ms = 0;
  double median_ms = 0;
};

// Runs `body` `repeats` times after a few warm-up calls, timing each call.
Timing time_calls(int repeats, const std::function<void()>& body) {
  for (int i = 0; i < 20; ++i) body();
  std::vector<double> ms(static_cast<std::size_t>(repeats));
  for (double& t : ms) {
    const auto start = Clock::now();
    body();
    t = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  }
  std::sort(ms.begin(), ms.end());
  return {ms.front(), ms[ms.size() / 2]};
}

[[noreturn]] void usage(const char* argv0, int code) {
  std::printf(
      "usage: %s [--repeats N] [--points N] [--python-repeats N]\n"
      "  --repeats N         timed frames for the C++ paths (default 3000)\n"
      "  --points N          points in the frame (default 5000)\n"
      "  --python-repeats N  timed frames for the NumPy peer (default 100)\n",
      argv0);
  std::exit(code);
}

int parse_int(int argc, char** argv, int& i) {
  if (i + 1 >= argc) usage(argv[0], 2);
  char* end = nullptr;
  const long v = std::strtol(argv[++i], &end, 10);
  if (end == argv[i] || *end != '\0' || v < 1 || v > 10'000'000) usage(argv[0], 2);
  return static_cast<int>(v);
}

// The "best_ms" / "median_ms" numbers of the peer's one-line JSON.
bool json_number(const std::string& text, const std::string& key, double& out) {
  const std::size_t at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return false;
  out = std::strtod(text.c_str() + at + key.size() + 3, nullptr);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3000, n_points = 5000, python_repeats = 100;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats") repeats = parse_int(argc, argv, i);
    else if (a == "--points") n_points = parse_int(argc, argv, i);
    else if (a == "--python-repeats") python_repeats = parse_int(argc, argv, i);
    else if (a == "--help" || a == "-h") usage(argv[0], 0);
    else {
      std::fprintf(stderr, "unknown option '%s'\n", a.c_str());
      usage(argv[0], 2);
    }
  }
  cv::setNumThreads(1);

  PointStatistics stats;
  stats.range_m = {0.5, 80.0};
  stats.doppler_mps = {-15.0, 15.0};
  stats.power_db = {5.0, 75.0};
  stats.rcs_dbsm = {-40.0, 20.0};
  std::mt19937 rng(4242);
  std::uniform_real_distribution<float> u(0, 639), v(0, 511), range(0.5f, 80), doppler(-15, 15), power(5, 75),
      rcs(-40, 20);
  std::vector<ProjectedPoint> points(static_cast<std::size_t>(n_points));
  for (ProjectedPoint& p : points) {
    p.u_px = u(rng);
    p.v_px = v(rng);
    p.range_m = range(rng);
    p.doppler_mps = doppler(rng);
    p.power_db = power(rng);
    p.rcs_dbsm = rcs(rng);
  }
  const Realization realization = Realization::kMaxPower;

  // 1. Ours.
  HeatmapSet sink, reused;
  // Rounds of one-thread and two-thread frames in turn; best and median over all of each.
  auto alternate = [&](std::vector<HeatmapThreads> modes) {
    std::vector<std::vector<double>> ms(modes.size());
    for (std::size_t m = 0; m < modes.size(); ++m)
      for (int i = 0; i < 20; ++i) project_heatmaps_into(points, stats, realization, reused, {}, modes[m]);
    constexpr int kRounds = 10;
    for (int round = 0; round < kRounds; ++round)
      for (std::size_t m = 0; m < modes.size(); ++m)
        for (int i = 0; i < std::max(1, repeats / kRounds); ++i) {
          const auto start = Clock::now();
          project_heatmaps_into(points, stats, realization, reused, {}, modes[m]);
          ms[m].push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        }
    std::vector<Timing> out;
    for (auto& v : ms) {
      std::sort(v.begin(), v.end());
      out.push_back({v.front(), v[v.size() / 2]});
    }
    return out;
  };
  const std::vector<Timing> threads = alternate({HeatmapThreads::kOne, HeatmapThreads::kTwo});
  const Timing ours = threads[0], ours2 = threads[1];
  const Timing by_value = time_calls(repeats, [&] { sink = project_heatmaps(points, stats, realization); });
  const HeatmapSet raw = bin_points(points, stats, realization);
  const Timing binning = time_calls(repeats, [&] { sink = bin_points(points, stats, realization); });
  const Timing resizing = time_calls(repeats, [&] { sink = resize_to_network(raw); });
  HeatmapSet reference, reference2;
  project_heatmaps_into(points, stats, realization, reference, {}, HeatmapThreads::kOne);
  project_heatmaps_into(points, stats, realization, reference2, {}, HeatmapThreads::kTwo);

  // 2. bin_points + cv::resize.
  std::array<cv::Mat, 5> cv_out;
  const Timing with_cv = time_calls(repeats, [&] {
    const HeatmapSet r = bin_points(points, stats, realization);
    for (std::size_t i = 0; i < kViews.size(); ++i) {
      const Grid& g = r.views[i];
      const GridShape to = network_shape(kViews[i]);
      cv::resize(cv::Mat(g.rows, g.cols, CV_64F, const_cast<double*>(g.values.data())), cv_out[i],
                 cv::Size(to.cols, to.rows), 0, 0, cv::INTER_LINEAR);
    }
  });
  bool identical = true;
  for (std::size_t i = 0; i < kViews.size(); ++i) {
    identical = identical && reference.views[i].values == reference2.views[i].values &&
                std::memcmp(reference.views[i].values.data(), reference2.views[i].values.data(),
                            sizeof(double) * reference.views[i].values.size()) == 0;
    const Grid& g = reference.views[i];
    for (int r = 0; r < g.rows; ++r)
      identical = identical && std::memcmp(cv_out[i].ptr<double>(r), &g.values[static_cast<std::size_t>(r) * g.cols],
                                           sizeof(double) * g.cols) == 0;
  }

  // 3. The NumPy peer, on the same points.
  std::string dir_template = (fs::temp_directory_path() / "radar4d-heatmap-bench-XXXXXX").string();
  if (mkdtemp(dir_template.data()) == nullptr) {
    std::fprintf(stderr, "mkdtemp failed\n");
    return 2;
  }
  const fs::path dir = dir_template;
  {
    std::ofstream out(dir / "points.f32", std::ios::binary);
    for (const ProjectedPoint& p : points) {
      const float record[6] = {p.u_px, p.v_px, p.range_m, p.power_db, p.doppler_mps, p.rcs_dbsm};
      out.write(reinterpret_cast<const char*>(record), sizeof(record));
    }
    // pcd_stats.json's own writer (17 significant digits, so the peer bins with the same doubles).
    std::ofstream(dir / "stats.json") << radar4d::infer::pcd_stats_json(stats, std::nullopt).dump();
  }
  const std::string script = std::string(RADAR4D_SOURCE_DIR) + "/tests/infer/heatmap/reference_projection.py";
  const std::string command = std::string(RADAR4D_PYTHON) + " '" + script + "' bench '" + (dir / "points.f32").string() +
                              "' '" + (dir / "stats.json").string() + "' --repeats " + std::to_string(python_repeats) +
                              " --realization max-power";
  std::string peer_output;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) peer_output += buffer;
    pclose(pipe);
  }
  fs::remove_all(dir);
  Timing numpy;
  const bool have_peer = json_number(peer_output, "best_ms", numpy.best_ms) &&
                         json_number(peer_output, "median_ms", numpy.median_ms);

  std::string load = "?";
  if (std::ifstream in("/proc/loadavg"); in) std::getline(in, load);
  std::printf("radar4d_heatmap_bench: %d points, 640 x 512 image, realization max-power "
              "(load average %s, %ld cores, TBB arena %d threads)\n",
              n_points, load.substr(0, load.find(' ')).c_str(), sysconf(_SC_NPROCESSORS_ONLN),
              tbb::this_task_arena::max_concurrency());
  std::printf("  five views (binning + resize), ms per frame          best      median\n");
  std::printf("    ours: project_heatmaps_into, one thread       %9.4f   %9.4f\n", ours.best_ms, ours.median_ms);
  std::printf("    ours: project_heatmaps_into, two threads      %9.4f   %9.4f\n", ours2.best_ms, ours2.median_ms);
  std::printf("    ours: project_heatmaps (kAuto, new grids)     %9.4f   %9.4f\n", by_value.best_ms, by_value.median_ms);
  std::printf("      of which bin_points                         %9.4f   %9.4f\n", binning.best_ms, binning.median_ms);
  std::printf("      of which resize_to_network                  %9.4f   %9.4f\n", resizing.best_ms, resizing.median_ms);
  std::printf("    bin_points + cv::resize (OpenCV %s)        %9.4f   %9.4f   %s ours bit for bit\n",
              CV_VERSION, with_cv.best_ms, with_cv.median_ms, identical ? "equals" : "DIFFERS FROM");
  std::printf("    (the two-thread output %s the one-thread output)\n", identical ? "equals" : "or the cv::resize output DIFFERS FROM");
  if (have_peer) {
    std::printf("    NumPy reference_projection.py (peer)          %9.4f   %9.4f\n", numpy.best_ms, numpy.median_ms);
    std::printf("  ours / OpenCV path: %.2f (one-thread medians)\n", ours.median_ms / with_cv.median_ms);
  } else {
    std::printf("  NumPy peer did not run (%s); output: %s\n", command.c_str(), peer_output.c_str());
  }
  auto report = [&](const char* what, const Timing& t) {
    std::printf("  %-12s target <= 0.2 ms: %s (median %.4f, best %.4f ms)", what, t.median_ms <= 0.2 ? "PASS" : "FAIL",
                t.median_ms, t.best_ms);
    if (have_peer) {
      const double ratio = numpy.median_ms / t.median_ms;
      std::printf(";  target >= 100x NumPy: %s (%.0fx medians, %.0fx bests)", ratio >= 100 ? "PASS" : "FAIL", ratio,
                  numpy.best_ms / t.best_ms);
    }
    std::printf("\n");
  };
  report("one thread:", ours);
  report("two threads:", ours2);
  return identical ? 0 : 1;
}
