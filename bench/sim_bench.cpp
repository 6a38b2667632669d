// radar4d_sim_bench: how fast the simulator runs on a demanding scene, and how close its ray
// stage comes to a plain Embree loop.
//
// The scene is generated at start (deterministic, never committed) and goes through the product
// path (load_scene, Simulator): a rough arched mine drift of about 1M triangles, 4.5 m wide, 4 m
// high, 60 m long along +x, the radar at its mouth looking down it (almost every ray hits); two
// humanoids stand at 9 and 24 m, a third walks back and forth between 7 and 27 m at 1.4 m/s.
//
// Measured through the public API, at the radar preset hugin-a3 on --threads cores:
//   1. frames/s of Simulator::simulate, its per-stage SimulatedFrame::timings, and the share of
//      frames whose points include the walker;
//   2. RayCaster::intersect (simulator.world().caster()) on the last frame's Simulator::last_rays,
//      against the peer: a plain rtcIntersect16 loop over blocks of 1024 rays on a flat Embree
//      scene of the same world-frame triangles, checked against it ray by ray.
// Shared machines are noisy: figures are medians over repeats, ours/peer is the median of paired
// (adjacent) samples, and the cores the process really gets are measured.
// Exit status 0 when RayCaster and the peer agree on every ray, 1 when not (the speed targets
// are reported, not enforced), 2 on a usage or setup error.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/random.hpp"
#include "sim/geometry/mesh_loader.hpp"
#include "sim/geometry/ray_caster.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/simulator.hpp"

namespace fs = std::filesystem;
using radar4d::sim::Ray;
using radar4d::sim::RayHit;
using radar4d::sim::TriangleMesh;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double min_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

std::string thousands(size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<size_t>(i), ",");
  return s;
}

const char* verdict(bool pass) { return pass ? "PASS" : "FAIL"; }

// Fixed run lengths: warm-up frames, timed repeats of kFrames frames, paired ray-stage samples of
// kCastIterations intersect() calls each. The scene's walker path is sized for kTotalFrames.
constexpr int kWarmupFrames = 5, kFrames = 100, kFpsRepeats = 5, kCastRepeats = 15, kCastIterations = 10;
constexpr int kTotalFrames = kWarmupFrames + kFpsRepeats * kFrames;

struct Options {
  int threads = 2;
  int rings = 1000;       // tunnel rings along x (1000 × 500 quads = 1M triangles)
  int around = 500;       // vertices around the profile
  bool fps_only = false;  // skip the ray-stage comparison (for profiling the frame loop)
};

[[noreturn]] void usage(const char* argv0, int code) {
  std::printf(
      "usage: %s [--threads N] [--rings N] [--around N] [--fps-only]\n"
      "  --threads N            TBB and Embree threads (default 2)\n"
      "  --rings N, --around N  tunnel tessellation: 2·N·M triangles (default 1000 × 500 = 1M)\n"
      "  --fps-only             measure the frame rate only (no peer; for profiling the frame loop)\n",
      argv0);
  std::exit(code);
}

Options parse_options(int argc, char** argv) {
  Options o;
  auto need_int = [&](int& i, int min_value) {
    if (i + 1 >= argc) usage(argv[0], 2);
    char* end = nullptr;
    const long v = std::strtol(argv[++i], &end, 10);
    if (end == argv[i] || *end != '\0' || v < min_value || v > 1'000'000) usage(argv[0], 2);
    return static_cast<int>(v);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads") o.threads = need_int(i, 1);
    else if (a == "--rings") o.rings = need_int(i, 2);
    else if (a == "--around") o.around = need_int(i, 8);
    else if (a == "--fps-only") o.fps_only = true;
    else if (a == "--help" || a == "-h") usage(argv[0], 0);
    else {
      std::fprintf(stderr, "unknown option '%s'\n", a.c_str());
      usage(argv[0], 2);
    }
  }
  return o;
}

// ---------------------------------------------------------------------------------------------
// The mine drift: a closed arched profile (flat floor, vertical walls, semicircular roof) swept
// along +x, displaced along its inward normal by deterministic multi-octave value noise.

constexpr double kWidth = 4.5;        // m, wall to wall
constexpr double kWallHeight = 1.75;  // m, then a semicircular arch of radius kWidth / 2: 4 m high
constexpr double kLength = 60.0;      // m along +x

using radar4d::mix64;  // the SplitMix64 finalizer of core/random.hpp

double lattice(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  const std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                                              static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // [-1, 1)
}

// Smooth value noise in [-1, 1], periodic in y with period `period` lattice cells.
double value_noise(double x, double y, std::int64_t period, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  auto wrap = [&](std::int64_t v) { return ((v % period) + period) % period; };
  const double a = lattice(ix, wrap(iy), seed), b = lattice(ix + 1, wrap(iy), seed);
  const double c = lattice(ix, wrap(iy + 1), seed), d = lattice(ix + 1, wrap(iy + 1), seed);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

struct ProfilePoint {
  double y, z;    // on the nominal profile
  double ny, nz;  // inward unit normal
  double floor;   // 1 on the floor, 0 on walls and roof, smooth between
};

double profile_length() { return kWidth + 2 * kWallHeight + std::numbers::pi * kWidth / 2; }

ProfilePoint profile_at(double s) {
  const double half = kWidth / 2;
  const double arch = std::numbers::pi * half;
  ProfilePoint p{};
  if (s < kWidth) {  // floor, y from -half to +half
    p = {-half + s, 0.0, 0.0, 1.0, 1.0};
  } else if (s < kWidth + kWallHeight) {  // right wall, up
    p = {half, s - kWidth, -1.0, 0.0, 0.0};
  } else if (s < kWidth + kWallHeight + arch) {  // roof arch, from +y over to -y
    const double phi = (s - kWidth - kWallHeight) / half;
    p = {half * std::cos(phi), kWallHeight + half * std::sin(phi), -std::cos(phi), -std::sin(phi), 0.0};
  } else {  // left wall, down
    p = {-half, kWallHeight - (s - kWidth - kWallHeight - arch), 1.0, 0.0, 0.0};
  }
  // Blend the floor's smaller roughness into the walls over 0.3 m so the surface stays continuous.
  const double ramp = 0.3;
  const double to_floor = s < kWidth ? 0.0 : std::min(s - kWidth, profile_length() - s);
  p.floor = s < kWidth ? 1.0 : std::max(0.0, 1.0 - to_floor / ramp);
  return p;
}

struct GeneratedMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;
};

GeneratedMesh make_mine_drift(int rings, int around) {
  GeneratedMesh mesh;
  const double perimeter = profile_length();
  struct Octave {
    double wavelength_m, amplitude_m;
  };
  static constexpr Octave kOctaves[] = {{2.5, 0.12}, {0.9, 0.06}, {0.3, 0.025}, {0.1, 0.008}};
  mesh.vertices.resize(static_cast<size_t>(rings + 1) * static_cast<size_t>(around));
  for (int i = 0; i <= rings; ++i) {
    const double x = kLength * i / rings;
    // Drill-and-blast rounds: a smooth overbreak bulge every 3.5 m.
    const double round = 0.05 * std::pow(std::sin(std::numbers::pi * x / 3.5), 2);
    for (int j = 0; j < around; ++j) {
      const double s = perimeter * j / around;
      const ProfilePoint p = profile_at(s);
      double d = 0;
      std::uint64_t seed = 0x6d696e65ULL;  // "mine"
      for (const Octave& o : kOctaves) {
        const auto period = std::max<std::int64_t>(1, std::llround(perimeter / o.wavelength_m));
        d += o.amplitude_m * value_noise(x / o.wavelength_m, s / perimeter * static_cast<double>(period), period, seed++);
      }
      d -= round;  // overbreak pushes the rock outwards
      d *= 1.0 - 0.75 * p.floor;
      mesh.vertices[static_cast<size_t>(i) * static_cast<size_t>(around) + static_cast<size_t>(j)] = {
          static_cast<float>(x), static_cast<float>(p.y + d * p.ny), static_cast<float>(p.z + d * p.nz)};
    }
  }
  mesh.triangles.reserve(2 * static_cast<size_t>(rings) * static_cast<size_t>(around));
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < around; ++j) {
      const int jn = (j + 1) % around;
      const std::int32_t a = i * around + j, b = (i + 1) * around + j, c = (i + 1) * around + jn, d = i * around + jn;
      // Counter-clockwise seen from inside: the geometric normals point into the tunnel.
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  return mesh;
}

void write_binary_ply(const fs::path& file, const GeneratedMesh& mesh) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "ply\nformat binary_little_endian 1.0\ncomment radar4d_sim_bench mine drift\n"
      << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  static_assert(std::endian::native == std::endian::little, "the PLY is written little-endian");
  out.write(reinterpret_cast<const char*>(mesh.vertices.data()),
            static_cast<std::streamsize>(mesh.vertices.size() * sizeof(mesh.vertices[0])));
  std::vector<char> faces(mesh.triangles.size() * 13);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    faces[13 * t] = 3;
    std::memcpy(&faces[13 * t + 1], mesh.triangles[t].data(), 12);
  }
  out.write(faces.data(), static_cast<std::streamsize>(faces.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}


// Frames are k / 10 Hz, so the runs simulate 0–50.4 s; the walker's path goes on to 57.2 s.
static_assert(kTotalFrames == 505, "the walker's path in kSceneYaml must outlast every frame");
constexpr const char* kSceneYaml = R"(# Generated by radar4d_sim_bench: a rough ~1M-triangle mine drift along +x, the radar at the
# tunnel mouth looking down it, two people standing in view and one walking.
version: 1
name: bench_mine_drift
seed: 11
frames: 505
frame_rate_hz: 10
tags: {environment: mine, motion: people, visibility: clear}

world:
  - mesh: mine_drift.ply
    material: rock

sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [1.0, 0, 1.6], rpy_deg: [0, 0, 0]}

people:
  - model: humanoid
    height_m: 1.78
    action: stand
    position_m: [9, 0.9, 0]
    heading_deg: 180
  - model: humanoid  # walks 1.4 m/s back and forth between 7 and 27 m, in a lane clear of the others
    height_m: 1.65
    action: walk
    path:
      - {t_s: 0.0, position_m: [7, -1.2, 0]}
      - {t_s: 14.3, position_m: [27, -1.2, 0]}
      - {t_s: 28.6, position_m: [7, -1.2, 0]}
      - {t_s: 42.9, position_m: [27, -1.2, 0]}
      - {t_s: 57.2, position_m: [7, -1.2, 0]}
  - model: humanoid
    height_m: 1.85
    action: stand
    position_m: [24, 0.4, 0]
    heading_deg: 200
)";
constexpr int kCameraRepeats = 9;
constexpr size_t kWalker = 1;  // index in people; its points carry instance kWalker + 1

// ---------------------------------------------------------------------------------------------
// The peer: every mesh in one flat Embree scene (no instances) and a plain rtcIntersect16 loop.

// The world-frame triangles the simulator's World hands to the RayCaster: the static meshes
// rebuilt with the same steps (MeshLoader, the entry transform), the people as the world posed
// them for the last frame (skinned, placed on their paths), in the same order, so peer
// geometry g is RayCaster object g.
std::vector<TriangleMesh> world_triangles(const radar4d::sim::Scene& scene, const radar4d::sim::World& world) {
  using radar4d::sim::MeshLoader;
  std::vector<TriangleMesh> meshes;
  for (const auto& entry : scene.world) {
    TriangleMesh mesh = MeshLoader::load(entry.mesh);
    const Eigen::Affine3f world_from_mesh = entry.transform.matrix().cast<float>();
    for (auto& v : mesh.vertices_m) v = world_from_mesh * v;
    meshes.push_back(std::move(mesh));
  }
  for (size_t i = 0; i < scene.people.size(); ++i) {
    TriangleMesh mesh = MeshLoader::load_animated(scene.people[i].mesh).mesh;
    const auto posed = world.person_world_vertices(i);
    mesh.vertices_m.assign(posed.begin(), posed.end());
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

class PeerCaster {
 public:
  PeerCaster(int threads, std::span<const TriangleMesh> meshes) {
    device_ = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
    if (device_ == nullptr) throw std::runtime_error("peer: cannot create an Embree device");
    scene_ = rtcNewScene(device_);
    for (const TriangleMesh& mesh : meshes) {  // geometry ids follow the attach order
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      const size_t n = mesh.vertices_m.size();
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), n + 1));  // +1: 16-byte loads
      for (size_t i = 0; i < n; ++i) std::memcpy(&v[3 * i], mesh.vertices_m[i].data(), 3 * sizeof(float));
      v[3 * n] = v[3 * n + 1] = v[3 * n + 2] = 0.0f;
      auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
      std::memcpy(t, mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene_, g);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("peer: Embree error on build");
  }
  ~PeerCaster() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  PeerCaster(const PeerCaster&) = delete;
  PeerCaster& operator=(const PeerCaster&) = delete;

  // Fills t_m and object (the geometry id) of each hit.
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
    constexpr size_t kBlock = 1024;
    constexpr unsigned kPacket = 16;
    const size_t blocks = (rays.size() + kBlock - 1) / kBlock;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, blocks, 1),
        [&](const tbb::blocked_range<size_t>& range) {
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          alignas(64) RTCRayHit16 packet;
          alignas(64) int valid[kPacket];
          for (size_t block = range.begin(); block != range.end(); ++block) {
            const size_t end = std::min(rays.size(), (block + 1) * kBlock);
            for (size_t first = block * kBlock; first < end; first += kPacket) {
              for (unsigned lane = 0; lane < kPacket; ++lane) {
                const bool active = first + lane < end;
                valid[lane] = active ? -1 : 0;
                const Ray& r = rays[active ? first + lane : first];
                packet.ray.org_x[lane] = r.origin_m.x();
                packet.ray.org_y[lane] = r.origin_m.y();
                packet.ray.org_z[lane] = r.origin_m.z();
                packet.ray.dir_x[lane] = r.direction.x();
                packet.ray.dir_y[lane] = r.direction.y();
                packet.ray.dir_z[lane] = r.direction.z();
                packet.ray.tnear[lane] = r.t_min_m;
                packet.ray.tfar[lane] = r.t_max_m;
                packet.ray.time[lane] = 0.0f;
                packet.ray.mask[lane] = 0xFFFFFFFFu;
                packet.ray.id[lane] = lane;
                packet.ray.flags[lane] = 0;
                packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
                packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
              }
              rtcIntersect16(valid, scene_, &context, &packet);
              for (unsigned lane = 0; lane < kPacket && first + lane < end; ++lane) {
                RayHit& h = hits[first + lane];
                const bool hit = packet.hit.geomID[lane] != RTC_INVALID_GEOMETRY_ID;
                h.object = hit ? packet.hit.geomID[lane] : RayHit::kNoObject;
                h.t_m = hit ? packet.ray.tfar[lane] : std::numeric_limits<float>::infinity();
              }
            }
          }
        },
        tbb::simple_partitioner());
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// Ray by ray: agreement is the same hit or miss, and on a hit the same distance within 1e-4 m.
// A hit on another object at the same distance (a person's feet on the floor) is counted only.
struct Agreement {
  size_t hits_ours = 0, hits_peer = 0, hit_miss_mismatch = 0, distance_mismatch = 0, object_mismatch = 0;
  double max_dt = 0;
  bool ok() const { return hit_miss_mismatch == 0 && distance_mismatch == 0; }
};

Agreement compare(std::span<const RayHit> ours, std::span<const RayHit> peer) {
  Agreement a;
  for (size_t i = 0; i < ours.size(); ++i) {
    a.hits_ours += ours[i].hit();
    a.hits_peer += peer[i].hit();
    if (ours[i].hit() != peer[i].hit()) {
      ++a.hit_miss_mismatch;
    } else if (ours[i].hit()) {
      const double dt = std::abs(static_cast<double>(ours[i].t_m) - static_cast<double>(peer[i].t_m));
      a.max_dt = std::max(a.max_dt, dt);
      a.distance_mismatch += !(dt <= 1e-4);
      a.object_mismatch += ours[i].object != peer[i].object;
    }
  }
  return a;
}

// How many cores this process really gets right now (other jobs share the machine): the same
// fixed integer work run on one thread, then as `threads` parallel tasks.
double effective_cores(int threads) {
  auto work = [] {
    std::uint64_t x = 0x1234567ULL;
    for (int i = 0; i < 4'000'000; ++i) x = mix64(x + static_cast<std::uint64_t>(i));
    return x;
  };
  std::vector<double> samples;
  for (int r = 0; r < 5; ++r) {
    std::vector<std::uint64_t> sink(static_cast<size_t>(threads));
    auto t0 = Clock::now();
    sink[0] = work();
    const double serial = seconds_since(t0);
    t0 = Clock::now();
    tbb::parallel_for(size_t{0}, sink.size(), [&](size_t i) { sink[i] = work(); }, tbb::simple_partitioner());
    const double parallel = seconds_since(t0);
    if (std::find(sink.begin(), sink.end(), 0u) != sink.end()) std::printf(" ");  // keep the work
    samples.push_back(threads * serial / parallel);
  }
  return median(samples);
}

int run(const Options& opt) {
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(opt.threads));

  // --- The scene ------------------------------------------------------------------------------
  const fs::path dir = fs::temp_directory_path() / ("radar4d_sim_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  struct RemoveAtExit {
    fs::path dir;
    ~RemoveAtExit() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } remove_at_exit{dir};

  auto start = Clock::now();
  write_binary_ply(dir / "mine_drift.ply", make_mine_drift(opt.rings, opt.around));
  std::ofstream(dir / "mine_drift.yaml") << kSceneYaml;
  const double generate_s = seconds_since(start);

  start = Clock::now();
  const radar4d::sim::Scene scene = radar4d::sim::load_scene((dir / "mine_drift.yaml").string());
  radar4d::sim::SimulatorOptions sim_options;
  sim_options.caster.threads = opt.threads;
  radar4d::sim::Simulator simulator(scene, sim_options);
  const double load_s = seconds_since(start);
  const radar4d::sim::RadarParams& params = scene.sensors.radar.params;
  const radar4d::sim::PathTrajectory& walk = scene.people.at(kWalker).path;
  const auto walker_instance = static_cast<std::uint16_t>(kWalker + 1);

  std::printf("radar4d_sim_bench: generated mine drift (%s)\n", dir.string().c_str());
  std::printf("  world triangles     %s (%d rings x %d around, %.0f m x %.1f m x %.1f m), generated in %.2f s\n",
              thousands(simulator.world().static_triangle_count()).c_str(), opt.rings, opt.around, kLength, kWidth,
              kWallHeight + kWidth / 2, generate_s);
  std::printf("  people              %zu humanoids: person %u walks at %.2f m/s (%zu path points), the others stand\n",
              scene.people.size(), walker_instance, walk.at(1.0).velocity_mps.norm(), walk.keys().size());
  std::printf("  radar               preset %s, %.0f x %.0f deg, ray step %.2f deg, person_rays %d, range %.1f-%.1f m\n",
              params.preset.c_str(), params.fov_az_deg, params.fov_el_deg, params.ray_step_deg, params.person_rays,
              params.range_min_m, params.range_max_m);
  std::printf("  ray caster          %s, threads %d (tbb::global_control %d)\n",
              simulator.world().caster().description().c_str(), opt.threads, opt.threads);
  std::printf("  load_scene + Simulator construction %.2f s\n\n", load_s);

  // --- 1. Frame rate ----------------------------------------------------------------------------
  const double cores_before = effective_cores(opt.threads);
  int frame = 0;
  for (; frame < kWarmupFrames; ++frame) simulator.simulate(frame);

  std::vector<double> fps, pose_ms, rays_ms, cast_ms, radar_ms, total_ms, points, rays, hits, walker_points;
  int walker_moving = 0, walker_seen = 0;
  for (int r = 0; r < kFpsRepeats; ++r) {
    const auto t0 = Clock::now();
    for (int f = 0; f < kFrames; ++f, ++frame) {
      const radar4d::sim::SimulatedFrame out = simulator.simulate(frame);
      const radar4d::sim::StageTimings& t = out.timings;
      pose_ms.push_back(1e3 * t.pose_s);
      rays_ms.push_back(1e3 * t.rays_s);
      cast_ms.push_back(1e3 * t.cast_s);
      radar_ms.push_back(1e3 * t.radar_s);
      total_ms.push_back(1e3 * (t.pose_s + t.rays_s + t.cast_s + t.radar_s));
      points.push_back(static_cast<double>(out.radar.points.size()));
      rays.push_back(static_cast<double>(out.rays));
      hits.push_back(static_cast<double>(out.hits));
      const auto on_walker = std::count_if(out.radar.points.begin(), out.radar.points.end(),
                                           [&](const auto& p) { return p.instance == walker_instance; });
      walker_points.push_back(static_cast<double>(on_walker));
      walker_seen += on_walker > 0;
      walker_moving += walk.at(scene.frame_time_s(frame)).velocity_mps.norm() > 0;
    }
    fps.push_back(kFrames / seconds_since(t0));
  }
  const double cores_after = effective_cores(opt.threads);

  const double fps_median = median(fps);
  const int timed_frames = kFpsRepeats * kFrames;
  const double walker_seen_share = static_cast<double>(walker_seen) / timed_frames;
  std::printf("Effective cores for %d threads (fixed work, parallel vs serial): %.2f before, %.2f after the frame-rate "
              "run%s\n\n",
              opt.threads, cores_before, cores_after,
              std::min(cores_before, cores_after) < 0.8 * opt.threads ? "  (the machine is busy: timings are low)" : "");
  std::printf("1. Frame rate: Simulator::simulate, %d threads, %d x %d frames after %d warm-up frames\n", opt.threads,
              kFpsRepeats, kFrames, kWarmupFrames);
  std::printf("   %-34s %10.1f frames/s   (min %.1f, max %.1f)   target >= 100   %s\n", "median of repeats", fps_median,
              min_of(fps), max_of(fps), verdict(fps_median >= 100));
  std::printf("   rays per frame %s, hits per frame %s (%.1f %%), points per frame %s (min %s, max %s)\n",
              thousands(static_cast<size_t>(median(rays))).c_str(), thousands(static_cast<size_t>(median(hits))).c_str(),
              100.0 * median(hits) / median(rays), thousands(static_cast<size_t>(median(points))).c_str(),
              thousands(static_cast<size_t>(min_of(points))).c_str(), thousands(static_cast<size_t>(max_of(points))).c_str());
  std::printf("   walker (person %u): moving in %d of %d timed frames, in the points of %d (%.1f %%), median %.0f points "
              "on it\n\n",
              walker_instance, walker_moving, timed_frames, walker_seen, 100.0 * walker_seen_share, median(walker_points));

  std::printf("   Per-frame stage times (SimulatedFrame::timings), ms over %zu frames\n", total_ms.size());
  std::printf("   %-10s %9s %9s %9s %9s\n", "stage", "median", "min", "max", "share");
  for (const auto& [name, ms] : {std::pair{"pose", &pose_ms}, {"rays", &rays_ms}, {"cast", &cast_ms},
                                 {"radar", &radar_ms}, {"sum", &total_ms}}) {
    std::printf("   %-10s %9.3f %9.3f %9.3f %8.1f%%\n", name, median(*ms), min_of(*ms), max_of(*ms),
                100.0 * median(*ms) / median(total_ms));
  }
  std::printf("   (wall time per frame at the median frame rate: %.3f ms)\n\n", 1e3 / fps_median);

  if (opt.fps_only) {
    std::printf("Summary: %.1f frames/s (target >= 100: %s); walker in %.1f %% of the frames' points; ray stage not "
                "measured (--fps-only)\n",
                fps_median, verdict(fps_median >= 100), 100.0 * walker_seen_share);
    return 0;
  }

  // --- 2. Ray stage: RayCaster vs the plain Embree loop, on the last frame's rays -------------
  const std::vector<Ray> frame_rays = simulator.last_rays();
  start = Clock::now();
  const std::vector<TriangleMesh> meshes = world_triangles(scene, simulator.world());
  const PeerCaster peer(opt.threads, meshes);
  const double peer_build_s = seconds_since(start);
  size_t peer_triangles = 0;
  for (const TriangleMesh& mesh : meshes) peer_triangles += mesh.triangle_count();

  const radar4d::sim::RayCaster& caster = simulator.world().caster();
  std::vector<RayHit> ours_hits(frame_rays.size()), peer_hits(frame_rays.size());
  caster.intersect(frame_rays, ours_hits);
  peer.intersect(frame_rays, peer_hits);
  const Agreement agreement = compare(ours_hits, peer_hits);

  std::vector<double> ours_mrays, peer_mrays, ratios;
  auto sample = [&](const auto& who, std::vector<RayHit>& out, std::vector<double>& mrays) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kCastIterations; ++i) who.intersect(frame_rays, out);
    mrays.push_back(static_cast<double>(frame_rays.size()) * kCastIterations / seconds_since(t0) / 1e6);
  };
  auto sample_ours = [&] { sample(caster, ours_hits, ours_mrays); };
  auto sample_peer = [&] { sample(peer, peer_hits, peer_mrays); };
  sample_ours();  // one untimed round each to warm both
  sample_peer();
  ours_mrays.clear();
  peer_mrays.clear();
  // Other jobs share the cores and their load drifts: a sample is compared with its neighbour
  // (paired ratios), taken within ~0.1 s of it; who goes first alternates.
  for (int r = 0; r < kCastRepeats; ++r) {
    const bool ours_first = r % 2 == 0;
    if (ours_first) sample_ours();
    sample_peer();
    if (!ours_first) sample_ours();
    ratios.push_back(ours_mrays.back() / peer_mrays.back());
  }
  const Agreement agreement_after = compare(ours_hits, peer_hits);
  const bool ok = agreement.ok() && agreement_after.ok();

  const double ours_median = median(ours_mrays);
  const double peer_median = median(peer_mrays);
  const double ratio = median(ratios);  // the verdict: the median of paired ratios
  std::printf("2. Ray stage on the last frame's %s world-frame rays, %d alternating samples of %d calls each\n",
              thousands(frame_rays.size()).c_str(), kCastRepeats, kCastIterations);
  std::printf("   %-46s %9s %9s %9s\n", "", "median", "min", "max");
  std::printf("   %-46s %9.2f %9.2f %9.2f  Mrays/s\n", "ours: RayCaster::intersect", ours_median, min_of(ours_mrays),
              max_of(ours_mrays));
  std::printf("   %-46s %9.2f %9.2f %9.2f  Mrays/s\n", "peer: plain rtcIntersect16 loop, flat scene", peer_median,
              min_of(peer_mrays), max_of(peer_mrays));
  std::printf("   %-46s %8.1f%%  (median of paired ratios; ratio of the medians %.1f %%)   target >= 70 %%   %s\n",
              "ours / peer", 100.0 * ratio, 100.0 * ours_median / peer_median, verdict(ratio >= 0.70));
  std::printf("   %-46s %9.2f  Mrays/s (rays / median cast stage time inside simulate)\n",
              "ours, cast stage in the frame loop", median(rays) / (median(cast_ms) * 1e-3) / 1e6);
  std::printf("   peer scene: %s triangles in %zu geometries, one BVH level; loaded and built in %.2f s\n\n",
              thousands(peer_triangles).c_str(), meshes.size(), peer_build_s);

  std::printf("   Agreement, RayCaster vs peer ray by ray (same hit/miss, |dt| <= 1e-4 m):\n");
  for (const auto& [when, a] : {std::pair{"first call", agreement}, {"after timing", agreement_after}}) {
    std::printf("   %-13s hits %s / %s; hit/miss mismatches %zu, |dt| > 1e-4 m %zu (max |dt| %.3g m), other object %zu"
                "  ->  %s\n",
                when, thousands(a.hits_ours).c_str(), thousands(a.hits_peer).c_str(), a.hit_miss_mismatch,
                a.distance_mismatch, a.max_dt, a.object_mismatch, a.ok() ? "AGREE" : "DISAGREE");
  }

  // --- 3. Camera images: colour camera, thermal proxy and labels of one frame ----------------
  const radar4d::sim::SimulatedFrame camera_frame = simulator.simulate(frame);
  std::vector<double> color_ms, thermal_ms, labels_ms;
  for (int r = 0; r < kCameraRepeats; ++r) {
    auto t0 = Clock::now();
    const auto color = simulator.camera_image(camera_frame);
    color_ms.push_back(1e3 * seconds_since(t0));
    t0 = Clock::now();
    const auto thermal = simulator.thermal_image(camera_frame);
    thermal_ms.push_back(1e3 * seconds_since(t0));
    t0 = Clock::now();
    const auto labels = simulator.thermal_labels(camera_frame);
    labels_ms.push_back(1e3 * seconds_since(t0));
    if (color.rgb.empty() || thermal.kelvin.empty() || labels.ids.empty()) std::printf(" ");  // keep the work
  }
  const auto& cameras = scene.sensors;
  std::printf("\n3. Camera images of one frame (ray cast, one ray per pixel; labels 4x4 in person boxes), median of %d\n",
              kCameraRepeats);
  std::printf("   colour camera %dx%d                 %7.1f ms\n", cameras.camera.width_px, cameras.camera.height_px,
              median(color_ms));
  std::printf("   thermal proxy %dx%d                 %7.1f ms\n", cameras.thermal.width_px, cameras.thermal.height_px,
              median(thermal_ms));
  std::printf("   camera + thermal per frame              %7.1f ms   (labels.png adds %.1f ms)\n",
              median(color_ms) + median(thermal_ms), median(labels_ms));

  std::printf("\nSummary: %.1f frames/s (target >= 100: %s); walker in %.1f %% of the frames' points; ray stage %.2f vs "
              "%.2f Mrays/s, %.1f %% of the plain loop (paired; target >= 70 %%: %s); agreement %s\n",
              fps_median, verdict(fps_median >= 100), 100.0 * walker_seen_share, ours_median, peer_median,
              100.0 * ratio, verdict(ratio >= 0.70), ok ? "AGREE" : "DISAGREE");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_options(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radar4d_sim_bench: %s\n", e.what());
    return 2;
  }
}
