// The thermal label camera against an independent check: after simulate(), each vertex of a
// person's posed mesh is classed visible or hidden by casting a ray from the camera centre to
// it, projected with this file's own pinhole code (built from the scene's numbers, not from
// the product's calibration), and the rendered label image must agree with the coverage rule
// (a pixel is the person's when its visible surface covers any part of the pixel): at least
// 99 % of the visible vertices land on a pixel with the person's id (the pixel holding the
// projected point, no neighbour allowed), no label lies outside the bounding box of the
// projected mesh, a wall hides what is behind it, two people get ids 1 and 2, the person
// covering more of a shared pixel gets it, particles never hide anyone, and threads do not
// matter. A box-shaped person whose edges fall at chosen sub-pixel places pins the rule exactly.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/label_image.hpp"
#include "sim/camera/label_camera.hpp"
#include "sim/simulator.hpp"
#include "tests/sim/sim_test_scenes.hpp"

namespace radar4d::testing {
namespace {

// Where the body and the thermal camera are, as the scene file states them.
struct RigSpec {
  Eigen::Vector3d ego_position_m = Eigen::Vector3d::Zero();
  double ego_yaw_deg = 0;
  Eigen::Vector3d mount_position_m = Eigen::Vector3d(0, 0, 1.5);
  Eigen::Vector3d mount_rpy_deg = Eigen::Vector3d::Zero();
  int width_px = 640;
  int height_px = 512;
  double hfov_deg = 45;
};

std::string yaml_vector(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

// A scene with the rig, the world and people fragments, and optional particles.
std::string rig_scene_yaml(const RigSpec& rig, const std::string& world, const std::string& people,
                           const std::string& particles = "", int frames = 1) {
  const std::string ego = "  trajectory:\n    - {t_s: 0, position_m: " + yaml_vector(rig.ego_position_m) +
                          ", rpy_deg: [0, 0, " + std::to_string(rig.ego_yaw_deg) + "]}\n";
  std::string yaml = scene_yaml(world, people, kQuietRadar, ego, frames);
  const std::string thermal = "  thermal: {width_px: " + std::to_string(rig.width_px) +
                              ", height_px: " + std::to_string(rig.height_px) +
                              ", hfov_deg: " + std::to_string(rig.hfov_deg) + ", mount: {position_m: " +
                              yaml_vector(rig.mount_position_m) + ", rpy_deg: " + yaml_vector(rig.mount_rpy_deg) +
                              "}}\n";
  const auto at = yaml.find("sensors:\n");
  yaml.insert(at + std::string("sensors:\n").size(), thermal);
  if (!particles.empty()) yaml += "particles:\n" + particles;
  return yaml;
}

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// This test's own pinhole camera: REP 103 mount axes turned into the optical frame by hand
// (optical x = −mount y, y = −mount z, z = mount x), focal length from the horizontal FOV.
class IndependentCamera {
 public:
  explicit IndependentCamera(const RigSpec& rig) : width_px_(rig.width_px), height_px_(rig.height_px) {
    const Eigen::Matrix3d ego_rotation =
        Eigen::AngleAxisd(radians(rig.ego_yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d mount_rotation =
        (Eigen::AngleAxisd(radians(rig.mount_rpy_deg.z()), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(radians(rig.mount_rpy_deg.y()), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(radians(rig.mount_rpy_deg.x()), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    world_from_mount_rotation_ = ego_rotation * mount_rotation;
    centre_m_ = rig.ego_position_m + ego_rotation * rig.mount_position_m;
    focal_px_ = 0.5 * rig.width_px / std::tan(0.5 * radians(rig.hfov_deg));
    cx_px_ = 0.5 * (rig.width_px - 1);
    cy_px_ = 0.5 * (rig.height_px - 1);
  }

  const Eigen::Vector3d& centre_m() const { return centre_m_; }

  // Continuous pixel coordinates (pixel centres at integers), or nothing behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_world) const {
    const Eigen::Vector3d m = world_from_mount_rotation_.transpose() * (p_world - centre_m_);
    const double forward = m.x(), right = -m.y(), down = -m.z();
    if (forward <= 1e-6) return std::nullopt;
    return Eigen::Vector2d(cx_px_ + focal_px_ * right / forward, cy_px_ + focal_px_ * down / forward);
  }

  // The world point at `forward_m` along the optical axis that projects to pixel coordinates uv.
  Eigen::Vector3d unproject(const Eigen::Vector2d& uv, double forward_m) const {
    const double right = (uv.x() - cx_px_) / focal_px_ * forward_m, down = (uv.y() - cy_px_) / focal_px_ * forward_m;
    return centre_m_ + world_from_mount_rotation_ * Eigen::Vector3d(forward_m, -right, -down);
  }
  double forward_m(const Eigen::Vector3d& p_world) const {
    return (world_from_mount_rotation_.transpose() * (p_world - centre_m_)).x();
  }

  // The nearest pixel centre, when it lies in the image.
  std::optional<std::pair<int, int>> nearest_pixel(const Eigen::Vector3d& p_world) const {
    const auto uv = project(p_world);
    if (!uv) return std::nullopt;
    const int u = static_cast<int>(std::lround(uv->x())), v = static_cast<int>(std::lround(uv->y()));
    if (u < 0 || v < 0 || u >= width_px_ || v >= height_px_) return std::nullopt;
    return std::make_pair(u, v);
  }

 private:
  int width_px_, height_px_;
  Eigen::Matrix3d world_from_mount_rotation_;
  Eigen::Vector3d centre_m_;
  double focal_px_ = 0, cx_px_ = 0, cy_px_ = 0;
};

// A vertex is visible when nothing lies on the segment from the camera centre to it, short of
// it by more than this (the ray ends on the vertex's own triangles).
constexpr double kVisibilitySlack_m = 0.005;

enum class Seen { kVisible, kHiddenByWorld, kHiddenByPerson };

struct VertexCheck {
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<Seen> seen;
  // Visible, and the rays through the 8 image points 1 px around it (a square that holds its
  // nearest pixel centre) all hit this person too: not on a silhouette or occlusion edge.
  std::vector<bool> interior;
};

sim::Ray ray_towards(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m, double beyond_m) {
  const Eigen::Vector3d d = to_m - from_m;
  return sim::Ray{from_m.cast<float>(), (d / d.norm()).cast<float>(), 0.0f, static_cast<float>(d.norm() + beyond_m)};
}

VertexCheck classify_vertices(const sim::World& world, size_t person, const IndependentCamera& camera) {
  VertexCheck out;
  for (const auto& v : world.person_world_vertices(person)) out.vertices_m.push_back(v.cast<double>());
  const size_t n = out.vertices_m.size();
  const auto id = static_cast<std::uint16_t>(person + 1);
  const std::array<Eigen::Vector2d, 8> offsets_px = {
      Eigen::Vector2d(-1, -1), {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  std::vector<sim::Ray> rays;
  for (const auto& p : out.vertices_m) rays.push_back(ray_towards(camera.centre_m(), p, 1.0));
  for (const auto& p : out.vertices_m) {
    const auto uv = camera.project(p);
    const double forward = camera.forward_m(p);
    for (const auto& offset : offsets_px) {
      // A vertex behind the camera has no image point and is never counted: any ray will do.
      rays.push_back(uv ? ray_towards(camera.centre_m(), camera.unproject(*uv + offset, forward), 5.0)
                        : ray_towards(camera.centre_m(), p, 0.0));
    }
  }
  std::vector<sim::RayHit> hits(rays.size());
  world.caster().intersect(rays, hits);
  for (size_t i = 0; i < n; ++i) {
    const double distance_m = (out.vertices_m[i] - camera.centre_m()).norm();
    if (!hits[i].hit() || hits[i].t_m >= distance_m - kVisibilitySlack_m) {
      out.seen.push_back(Seen::kVisible);
    } else {
      out.seen.push_back(world.surface(hits[i]).instance == 0 ? Seen::kHiddenByWorld : Seen::kHiddenByPerson);
    }
    bool interior = out.seen.back() == Seen::kVisible;
    for (size_t k = 0; k < offsets_px.size() && interior; ++k) {
      const sim::RayHit& hit = hits[n + i * offsets_px.size() + k];
      interior = hit.hit() && world.surface(hit).instance == id;
    }
    out.interior.push_back(interior);
  }
  return out;
}

// The bounding box of the projected points, and the pixels that hold it: pixel u spans
// [u − 0.5, u + 0.5], so those are round(min)..round(max). A pixel outside them cannot hold any
// part of the projected mesh (its triangles lie within the hull of its vertices).
struct PixelBox {
  double min_u = 1e300, min_v = 1e300, max_u = -1e300, max_v = -1e300;
  bool contains(int u, int v) const {
    return u >= std::lround(min_u) && u <= std::lround(max_u) && v >= std::lround(min_v) && v <= std::lround(max_v);
  }
};

PixelBox projected_box(const VertexCheck& check, const IndependentCamera& camera) {
  PixelBox box;
  for (const auto& p : check.vertices_m) {
    if (const auto uv = camera.project(p)) {
      box.min_u = std::min(box.min_u, uv->x());
      box.max_u = std::max(box.max_u, uv->x());
      box.min_v = std::min(box.min_v, uv->y());
      box.max_v = std::max(box.max_v, uv->y());
    }
  }
  return box;
}

// Of the visible vertices that project into the image, how many have the person's id at the
// pixel that holds their projection (the nearest pixel centre); and the same for interior ones.
struct Coverage {
  size_t visible = 0;
  size_t on_id = 0;
  size_t interior = 0;
  size_t interior_on_id = 0;

  static double ratio(size_t part, size_t whole) { return whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0; }
  double fraction() const { return ratio(on_id, visible); }
  double interior_fraction() const { return ratio(interior_on_id, interior); }
};

// The printed figures and the thresholds: the acceptance, literally. A visible vertex's pixel
// holds visible surface of the person, so the coverage rule labels it, unless that surface
// lies entirely between the pixel's outermost sub-samples and its border: a silhouette vertex
// within 1/32 px of a pixel border, with the body on the far side (the rim of the silhouette is
// sampled 16 × 16). Pixel centres alone labelled only ~86 % of them. A vertex away from every
// edge (interior) is never missed.
void expect_coverage(const Coverage& c, const std::string& what) {
  std::printf("%s: %zu visible vertices, on the id at their pixel %.4f (%zu missed); interior %zu, on the id %.4f\n",
              what.c_str(), c.visible, c.fraction(), c.visible - c.on_id, c.interior, c.interior_fraction());
  EXPECT_GE(c.fraction(), 0.99) << what;
  EXPECT_EQ(c.interior_on_id, c.interior) << what;
  EXPECT_GT(c.interior, c.visible / 3) << what << ": too few interior vertices to judge";
}

Coverage visible_vertex_coverage(const LabelImage& labels, const VertexCheck& check, const IndependentCamera& camera,
                                 std::uint16_t id) {
  Coverage c;
  for (size_t i = 0; i < check.vertices_m.size(); ++i) {
    if (check.seen[i] != Seen::kVisible) continue;
    const auto pixel = camera.nearest_pixel(check.vertices_m[i]);
    if (!pixel) continue;
    ++c.visible;
    const auto [u, v] = *pixel;
    if (labels.at(u, v) == id) ++c.on_id;
    if (check.interior[i]) {
      ++c.interior;
      if (labels.at(u, v) == id) ++c.interior_on_id;
    }
  }
  return c;
}

// Pixels carrying `id` outside the box's pixels.
long labelled_outside(const LabelImage& labels, std::uint16_t id, const PixelBox& box, long* labelled_total = nullptr) {
  long outside = 0, total = 0;
  for (int v = 0; v < labels.height_px; ++v) {
    for (int u = 0; u < labels.width_px; ++u) {
      if (labels.at(u, v) != id) continue;
      ++total;
      if (!box.contains(u, v)) ++outside;
    }
  }
  if (labelled_total) *labelled_total = total;
  return outside;
}

std::set<std::uint16_t> ids_in(const LabelImage& labels) { return {labels.ids.begin(), labels.ids.end()}; }

const std::string kGround =
    "  - {mesh: assets/primitives/plane.obj, material: ground, transform: {position_m: [10, 0, 0], scale: [60, 60, "
    "1]}}\n";

// A rig that is neither at the world origin nor axis-aligned, so every transform is exercised.
RigSpec turned_rig() {
  RigSpec rig;
  rig.ego_position_m = {1.0, 0.5, 0.0};
  rig.ego_yaw_deg = 10;
  rig.mount_position_m = {0.5, 0.05, 1.55};
  rig.mount_rpy_deg = {2, 4, -3};  // a little roll, tilted down, turned right
  return rig;
}

const std::string kOnePerson = "  - {model: humanoid, height_m: 1.78, position_m: [9, 1.8, 0], heading_deg: 200}\n";

TEST(LabelCamera, VisibleVerticesOfAPersonLandOnItsIdAndNothingElseIsLabelled) {
  TempDir dir;
  const RigSpec rig = turned_rig();
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, kOnePerson));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const LabelImage labels = simulator.thermal_labels(frame);
  ASSERT_EQ(labels.width_px, 640);
  ASSERT_EQ(labels.height_px, 512);
  ASSERT_EQ(labels.ids.size(), 640u * 512u);
  EXPECT_EQ(ids_in(labels), (std::set<std::uint16_t>{0, 1}));

  const IndependentCamera camera(rig);
  const VertexCheck check = classify_vertices(simulator.world(), 0, camera);
  const Coverage coverage = visible_vertex_coverage(labels, check, camera, 1);
  RecordProperty("visible_vertex_coverage", std::to_string(coverage.fraction()));
  ASSERT_GT(coverage.visible, check.vertices_m.size() / 4) << "the person should face the camera";
  expect_coverage(coverage, "one person");

  long labelled = 0;
  EXPECT_EQ(labelled_outside(labels, 1, projected_box(check, camera), &labelled), 0);
  // About 1.78 m at ~8 m with a 773 px focal length: over 150 px tall, several thousand pixels.
  EXPECT_GT(labelled, 3000);
}

TEST(LabelCamera, AWallHidesThePartOfThePersonBehindIt) {
  TempDir dir;
  RigSpec rig;  // at the origin, level, 1.5 m up
  const std::string wall =
      kGround +
      "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [5, 0, 0], scale: [0.2, 8, "
      "1]}}\n";
  const sim::Scene scene = load_test_scene(
      dir, rig_scene_yaml(rig, wall, "  - {model: humanoid, height_m: 1.75, position_m: [8, 0, 0], heading_deg: 180}\n"));
  sim::Simulator simulator(scene);
  const LabelImage labels = simulator.thermal_labels(simulator.simulate(0));
  const IndependentCamera camera(rig);

  // The camera looks over the wall: its outline in the image is the back top edge (x = 5.1 m,
  // z = 1 m), a horizontal line since that edge is parallel to the image plane (at v ≈ 331.24,
  // and the wall spans the image's width). A pixel wholly below the outline (v − 0.5 ≥ edge)
  // sees only wall, so it must be background; the row the outline crosses shows the person in
  // its upper part, and under the coverage rule is the person's wherever the body reaches the
  // outline there.
  const auto edge = camera.project({5.1, 0.0, 1.0});
  ASSERT_TRUE(edge);
  const double edge_v_px = edge->y();
  const auto wholly_below_edge = [&](int v) { return v - 0.5 >= edge_v_px; };
  const int edge_row = static_cast<int>(std::lround(edge_v_px));
  ASSERT_FALSE(wholly_below_edge(edge_row));
  ASSERT_TRUE(wholly_below_edge(edge_row + 1));
  long below_edge = 0, above_edge = 0, on_edge_row = 0, above_edge_row = 0;
  for (int v = 0; v < labels.height_px; ++v) {
    for (int u = 0; u < labels.width_px; ++u) {
      if (labels.at(u, v) == 0) continue;
      (wholly_below_edge(v) ? below_edge : above_edge) += 1;
      if (v == edge_row) ++on_edge_row;
      if (v == edge_row - 1) ++above_edge_row;
    }
  }
  std::printf("behind a wall: outline at v = %.3f; person pixels on its row %ld, on the row above %ld\n", edge_v_px,
              on_edge_row, above_edge_row);
  EXPECT_EQ(below_edge, 0) << "person pixels behind the wall";
  EXPECT_GT(above_edge, 1000) << "the upper body shows above the wall";
  // The body (legs or hips) is cut off by the outline: as many person pixels on the row it
  // crosses as on the row above, give or take the body's slope over one row.
  EXPECT_GT(on_edge_row, 10);
  EXPECT_NEAR(static_cast<double>(on_edge_row), static_cast<double>(above_edge_row), 4.0);

  const VertexCheck check = classify_vertices(simulator.world(), 0, camera);
  const size_t hidden_by_wall = static_cast<size_t>(std::count(check.seen.begin(), check.seen.end(), Seen::kHiddenByWorld));
  EXPECT_GT(hidden_by_wall, check.vertices_m.size() / 5) << "the wall should hide the legs";
  // Every vertex the wall hides lands on background, but for those in the row the outline
  // crosses: that pixel also holds visible body above the outline, and is the person's.
  size_t hidden_below_edge = 0, hidden_on_person = 0;
  for (size_t i = 0; i < check.vertices_m.size(); ++i) {
    if (check.seen[i] != Seen::kHiddenByWorld) continue;
    const auto pixel = camera.nearest_pixel(check.vertices_m[i]);
    if (!pixel || !wholly_below_edge(pixel->second)) continue;
    ++hidden_below_edge;
    if (labels.at(pixel->first, pixel->second) != 0) ++hidden_on_person;
  }
  EXPECT_GT(hidden_below_edge, check.vertices_m.size() / 5);
  EXPECT_EQ(hidden_on_person, 0u);

  expect_coverage(visible_vertex_coverage(labels, check, camera, 1), "behind a wall");
  EXPECT_EQ(labelled_outside(labels, 1, projected_box(check, camera)), 0);
}

TEST(LabelCamera, TwoPeopleGetIdsOneAndTwo) {
  TempDir dir;
  const RigSpec rig = turned_rig();
  const std::string people =
      "  - {model: humanoid, height_m: 1.78, position_m: [9, 0.0, 0], heading_deg: 180}\n"
      "  - {model: humanoid, height_m: 1.60, position_m: [10, 3.2, 0], heading_deg: 160}\n";
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, people));
  sim::Simulator simulator(scene);
  const LabelImage labels = simulator.thermal_labels(simulator.simulate(0));
  EXPECT_EQ(ids_in(labels), (std::set<std::uint16_t>{0, 1, 2}));
  const IndependentCamera camera(rig);
  for (size_t person = 0; person < 2; ++person) {
    const auto id = static_cast<std::uint16_t>(person + 1);
    const VertexCheck check = classify_vertices(simulator.world(), person, camera);
    expect_coverage(visible_vertex_coverage(labels, check, camera, id), "two people, person " + std::to_string(person));
    long labelled = 0;
    EXPECT_EQ(labelled_outside(labels, id, projected_box(check, camera), &labelled), 0) << "person " << person;
    EXPECT_GT(labelled, 1000) << "person " << person;
  }
}

TEST(LabelCamera, AMovingPersonIsLabelledWhereTheFrameHasIt) {
  TempDir dir;
  const RigSpec rig = turned_rig();
  const std::string walker =
      "  - model: humanoid\n    height_m: 1.7\n    path:\n      - {t_s: 0, position_m: [9, -1, 0]}\n"
      "      - {t_s: 1, position_m: [9, 3, 0]}\n";
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, walker, "", 6));
  sim::Simulator simulator(scene);
  const IndependentCamera camera(rig);
  const sim::SimulatedFrame early = simulator.simulate(0);
  const sim::SimulatedFrame late = simulator.simulate(5);
  // The world holds the pose of frame 5 now: frame 0's labels cannot be drawn from it.
  EXPECT_THROW((void)simulator.thermal_labels(early), std::logic_error);
  const LabelImage labels = simulator.thermal_labels(late);
  const VertexCheck check = classify_vertices(simulator.world(), 0, camera);
  expect_coverage(visible_vertex_coverage(labels, check, camera, 1), "walking, frame 5");
  EXPECT_EQ(labelled_outside(labels, 1, projected_box(check, camera)), 0);
}

TEST(LabelCamera, ParticlesNeverHideAPerson) {
  TempDir clear_dir, spray_dir;
  const RigSpec rig = turned_rig();
  const sim::Scene clear = load_test_scene(clear_dir, rig_scene_yaml(rig, kGround, kOnePerson));
  const sim::Scene spray = load_test_scene(
      spray_dir, rig_scene_yaml(rig, kGround, kOnePerson,
                                "  - {type: spray, box_m: {min: [3, -4, 0], max: [7, 5, 3]}, density: 4.0}\n"));
  ASSERT_EQ(spray.particles.size(), 1u);
  sim::Simulator clear_sim(clear), spray_sim(spray);
  const LabelImage clear_labels = clear_sim.thermal_labels(clear_sim.simulate(0));
  const LabelImage spray_labels = spray_sim.thermal_labels(spray_sim.simulate(0));
  EXPECT_TRUE(clear_labels.ids == spray_labels.ids);
  EXPECT_GT(std::count(spray_labels.ids.begin(), spray_labels.ids.end(), 1), 3000);
}

TEST(LabelCamera, TheImageDoesNotDependOnTheThreadCount) {
  TempDir dir;
  const RigSpec rig = turned_rig();
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, kOnePerson));
  auto render = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    sim::SimulatorOptions options;
    options.caster.threads = threads;
    sim::Simulator simulator(scene, options);
    return simulator.thermal_labels(simulator.simulate(0));
  };
  EXPECT_TRUE(render(1).ids == render(2).ids);
}

// A subset of the pixels (what the Dataset4d mask samples, say) is labelled exactly as in the
// full image, the rim rule included, and nothing else is labelled.
TEST(LabelCamera, OnlyTheRequestedPixelsAreLabelledAndExactlyAsInTheFullImage) {
  TempDir dir;
  const RigSpec rig = turned_rig();
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, kOnePerson));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const LabelImage full = simulator.thermal_labels(frame);
  // Every 5th column of every 4th row (the mask's own sampling pattern), and every pixel of
  // three whole rows, so silhouette and rim pixels are among them.
  std::vector<std::uint32_t> wanted;
  for (int v = 0; v < full.height_px; ++v) {
    for (int u = 0; u < full.width_px; ++u) {
      if ((v % 4 == 0 && u % 5 == 0) || v == 250 || v == 300 || v == 333) wanted.push_back(static_cast<std::uint32_t>(v * 640 + u));
    }
  }
  const LabelImage subset = simulator.thermal_labels(frame, wanted);
  std::vector<std::uint8_t> is_wanted(full.ids.size(), 0);
  for (auto p : wanted) is_wanted[p] = 1;
  long person_pixels = 0, mismatches = 0, stray = 0;
  for (size_t i = 0; i < full.ids.size(); ++i) {
    if (is_wanted[i]) {
      mismatches += subset.ids[i] != full.ids[i];
      person_pixels += full.ids[i] != 0;
    } else {
      stray += subset.ids[i] != 0;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(stray, 0);
  EXPECT_GT(person_pixels, 100) << "the requested pixels must cross the person";
}

// The focal length of a rig, from its numbers (the same as IndependentCamera's).
double focal_px(const RigSpec& rig) { return 0.5 * rig.width_px / std::tan(0.5 * radians(rig.hfov_deg)); }

// A box-shaped person standing on the ground, seen by a level camera at the origin: its front
// face lies at `forward_m` and spans image columns u_left..u_right (continuous pixel
// coordinates, pixel centres at integers), and its top edge projects to row v_top.
std::string box_person_yaml(const RigSpec& rig, double forward_m, double u_left, double u_right, double v_top) {
  const double f = focal_px(rig), cx = 0.5 * (rig.width_px - 1), cy = 0.5 * (rig.height_px - 1);
  const double y_left = -(u_left - cx) / f * forward_m, y_right = -(u_right - cx) / f * forward_m;
  const double z_top = rig.mount_position_m.z() - (v_top - cy) / f * forward_m;
  constexpr double kDepth_m = 0.1;
  return "  - {model: assets/primitives/box.obj, scale: " +
         yaml_vector({kDepth_m, y_left - y_right, z_top}) + ", position_m: " +
         yaml_vector({forward_m + 0.5 * kDepth_m, 0.5 * (y_left + y_right), 0}) + ", heading_deg: 0}\n";
}

// The pixels carrying `id`, as a set of (u, v).
std::set<std::pair<int, int>> pixels_of(const LabelImage& labels, std::uint16_t id) {
  std::set<std::pair<int, int>> out;
  for (int v = 0; v < labels.height_px; ++v) {
    for (int u = 0; u < labels.width_px; ++u) {
      if (labels.at(u, v) == id) out.emplace(u, v);
    }
  }
  return out;
}

std::set<std::pair<int, int>> pixel_rect(int u0, int u1, int v0, int v1) {
  std::set<std::pair<int, int>> out;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) out.emplace(u, v);
  }
  return out;
}

TEST(LabelCamera, ABoxShapedPersonCoversExactlyThePixelsItsFaceTouches) {
  // A person whose mesh is a box, seen from a level camera below its top and between its sides,
  // so only its front face (at 9.95 m) shows. The face is placed so that its edges fall at
  // chosen places, away from every sample of both grids (4 × 4 at (k + 0.5)/4, 16 × 16 at
  // (k + 0.5)/16 of a pixel): left on the border between columns 280 and 281 (u = 280.5),
  // right 0.3 px into column 360 (u = 359.8), bottom on the border between rows 300 and 301
  // (v = 300.5: the camera height puts the foot of the box there), top 0.06 px above the
  // bottom of row 200 (v = 200.44). The pixels whose area meets the face are then columns
  // 281..360 and rows 200..300 (80 × 101); column 280 and row 301 only touch it along a border.
  TempDir dir;
  RigSpec rig;
  constexpr double kFace_m = 9.95;
  rig.mount_position_m = {0, 0, (300.5 - 255.5) / focal_px(rig) * kFace_m};
  const sim::Scene scene =
      load_test_scene(dir, rig_scene_yaml(rig, kGround, box_person_yaml(rig, kFace_m, 280.5, 359.8, 200.44)));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const LabelImage labels = simulator.thermal_labels(frame);
  // Cross-check of the design with this file's camera: the face corners project where meant.
  const IndependentCamera camera(rig);
  const sim::WorldBox& box = simulator.world().person_box(0);
  const Eigen::Vector2d top_left = *camera.project(Eigen::Vector3d(box.min_m.x(), box.max_m.y(), box.max_m.z()));
  const Eigen::Vector2d bottom_right = *camera.project(Eigen::Vector3d(box.min_m.x(), box.min_m.y(), box.min_m.z()));
  EXPECT_NEAR(top_left.x(), 280.5, 1e-4);
  EXPECT_NEAR(top_left.y(), 200.44, 1e-4);
  EXPECT_NEAR(bottom_right.x(), 359.8, 1e-4);
  EXPECT_NEAR(bottom_right.y(), 300.5, 1e-4);

  EXPECT_TRUE(pixels_of(labels, 1) == pixel_rect(281, 360, 200, 300));
  EXPECT_EQ(ids_in(labels), (std::set<std::uint16_t>{0, 1}));

  // The two grids on their own. 4 × 4 alone misses the 0.06 px sliver of row 200 (its lowest
  // samples sit 0.125 px above the border); the rim's 16 × 16 finds it. Pixel centres alone
  // also drop column 360, whose centre lies 0.2 px beyond the right edge.
  const auto render = [&](int n, int m) {
    sim::LabelCameraOptions options;
    options.supersampling = n;
    options.edge_supersampling = m;
    return sim::render_person_labels(simulator.world(), simulator.calibration().thermal, frame.ego.world_from_body,
                                     options);
  };
  EXPECT_TRUE(render(4, 16).ids == labels.ids) << "the defaults";
  EXPECT_TRUE(pixels_of(render(4, 0), 1) == pixel_rect(281, 360, 201, 300));
  EXPECT_TRUE(pixels_of(render(1, 0), 1) == pixel_rect(281, 359, 201, 300));
}

TEST(LabelCamera, APixelTwoPeopleShareGoesToTheOneCoveringMoreOfIt) {
  // A box person (id 1) in front of a wider, taller one (id 2). The front one's left edge lies
  // 0.2 px into column 280 (u = 279.7): it covers 80 % of that pixel, 12 of the 16 samples and
  // the centre, and wins it. Its right edge lies 0.3 px into column 360 (u = 359.8): it covers
  // 30 %, 4 samples, and the one behind (12 samples and the centre) wins. Rows across the
  // middle of the image see both.
  TempDir dir;
  RigSpec rig;
  rig.mount_position_m = {0, 0, 0.6};
  const std::string people =
      box_person_yaml(rig, 7.95, 279.7, 359.8, 200.0) + box_person_yaml(rig, 11.95, 220.0, 420.0, 150.0);
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, people));
  sim::Simulator simulator(scene);
  const LabelImage labels = simulator.thermal_labels(simulator.simulate(0));
  for (int v = 230; v <= 280; ++v) {
    SCOPED_TRACE("row " + std::to_string(v));
    EXPECT_EQ(labels.at(279, v), 2);
    EXPECT_EQ(labels.at(280, v), 1);
    EXPECT_EQ(labels.at(281, v), 1);
    EXPECT_EQ(labels.at(359, v), 1);
    EXPECT_EQ(labels.at(360, v), 2);
    EXPECT_EQ(labels.at(361, v), 2);
  }
}

TEST(LabelCamera, APersonReachingBehindTheCameraIsSupersampledOverTheWholeImage) {
  // A long box person beside the camera, from 2 m behind it to 12 m ahead (x in [−2, 12] m,
  // y in [0.5, 1.5] m): its box has corners behind the camera plane, so it cannot be projected
  // and the whole image is supersampled for it. The camera sees its inner side receding into
  // the distance from the image's left border; coverage labels every pixel that the centre rule
  // labels, and more: the pixels along the face's edges whose centres miss it.
  TempDir dir;
  RigSpec rig;
  rig.mount_position_m = {0, 0, 0.6};
  const std::string long_box =
      "  - {model: assets/primitives/box.obj, scale: [14, 1, 1.2], position_m: [5, 1.0, 0], heading_deg: 0}\n";
  const sim::Scene scene = load_test_scene(dir, rig_scene_yaml(rig, kGround, long_box));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const LabelImage labels = simulator.thermal_labels(frame);
  sim::LabelCameraOptions centres;
  centres.supersampling = 1;
  centres.edge_supersampling = 0;
  const LabelImage centre_labels =
      sim::render_person_labels(simulator.world(), simulator.calibration().thermal, frame.ego.world_from_body, centres);
  const auto covered = pixels_of(labels, 1), centred = pixels_of(centre_labels, 1);
  std::printf("reaching behind the camera: %zu pixels by the centre rule, %zu by coverage\n", centred.size(),
              covered.size());
  EXPECT_TRUE(std::includes(covered.begin(), covered.end(), centred.begin(), centred.end()));
  EXPECT_GT(centred.size(), 5000u);
  EXPECT_GT(covered.size(), centred.size() + 100) << "the face's edges are over 100 px long";
  // The face reaches the image's left border.
  EXPECT_EQ(labels.at(0, static_cast<int>(std::lround(0.5 * (rig.height_px - 1)))), 1);
}

TEST(LabelCamera, PixelCentreRaysFollowThePinholeModel) {
  // A level camera at the origin: the principal point looks along body +x; a pixel to the
  // right of it looks to body −y, one below it to body −z, at the angle atan((u − cx)/fx).
  CameraCalibration camera;
  camera.intrinsics = PinholeIntrinsics::from_hfov(640, 512, radians(45));
  const Eigen::Isometry3d world_from_optical = camera.body_from_optical();
  const auto& k = camera.intrinsics;
  const sim::Ray right = sim::pixel_centre_ray(k, world_from_optical, 639, 255);
  const double expected_yaw = std::atan((639 - k.cx_px) / k.fx_px);
  EXPECT_NEAR(right.direction.norm(), 1.0, 1e-6);
  EXPECT_NEAR(std::atan2(-right.direction.y(), right.direction.x()), expected_yaw, 1e-6);
  EXPECT_GT(right.direction.z(), 0.0);  // row 255 is half a pixel above the centre (cy = 255.5)
  const sim::Ray down = sim::pixel_centre_ray(k, world_from_optical, 320, 511);
  EXPECT_NEAR(std::atan2(-down.direction.z(), down.direction.x()), std::atan((511 - k.cy_px) / k.fy_px), 1e-6);
  // The outermost pixel centre sits half a pixel inside the 22.5° image edge.
  EXPECT_LT(expected_yaw, radians(22.5));
  EXPECT_GT(expected_yaw, radians(22.4));
}

}  // namespace
}  // namespace radar4d::testing
