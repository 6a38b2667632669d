// The ray caster on tiny exact cases: one triangle hit at t = 1, a miss is +inf, dynamic
// objects move, and results are written by ray index.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <tbb/global_control.h>

#include "core/error.hpp"
#include "sim/geometry/mesh_loader.hpp"
#include "sim/geometry/ray_caster.hpp"

namespace radar4d::sim {
namespace {

TriangleMesh triangle_at_x(float x) {
  TriangleMesh mesh;
  mesh.vertices_m = {{x, -1, -1}, {x, 1, -1}, {x, 0, 1}};
  mesh.triangles = {{0, 1, 2}};
  mesh.triangle_material = {0};
  mesh.material_names = {"metal"};
  return mesh;
}

TEST(RayCaster, HitsOneTriangleAtDistanceOneAndMissesIsInfinity) {
  RayCaster caster;
  const auto id = caster.add_static(triangle_at_x(1.0f));
  caster.commit();
  std::vector<Ray> rays = {Ray{{0, 0, 0}, {1, 0, 0}, 0.0f, 100.0f}, Ray{{0, 0, 0}, {-1, 0, 0}, 0.0f, 100.0f},
                           Ray{{0, 0, 0}, {1, 0, 0}, 0.0f, 0.5f}};
  std::vector<RayHit> hits(rays.size());
  caster.intersect(rays, hits);
  ASSERT_TRUE(hits[0].hit());
  EXPECT_EQ(hits[0].object, id);
  EXPECT_FLOAT_EQ(hits[0].t_m, 1.0f);
  EXPECT_EQ(hits[0].triangle, 0u);
  EXPECT_NEAR(std::abs(hits[0].normal.x()), 1.0f, 1e-6f);
  EXPECT_FALSE(hits[1].hit());
  EXPECT_TRUE(std::isinf(hits[1].t_m));
  EXPECT_FALSE(hits[2].hit());  // beyond t_max
}

TEST(RayCaster, DynamicObjectsMoveAndTheWorldStays) {
  RayCaster caster;
  const auto wall = caster.add_static(triangle_at_x(5.0f));
  const TriangleMesh person = triangle_at_x(3.0f);
  const auto mover = caster.add_dynamic(person.vertices_m, person.triangles);
  caster.commit();
  std::vector<Ray> rays = {Ray{{0, 0, 0}, {1, 0, 0}, 0.0f, 100.0f}};
  std::vector<RayHit> hits(1);
  caster.intersect(rays, hits);
  EXPECT_EQ(hits[0].object, mover);
  EXPECT_FLOAT_EQ(hits[0].t_m, 3.0f);
  const TriangleMesh moved = triangle_at_x(7.0f);
  caster.update_vertices(mover, moved.vertices_m);
  caster.commit();
  caster.intersect(rays, hits);
  EXPECT_EQ(hits[0].object, wall);
  EXPECT_FLOAT_EQ(hits[0].t_m, 5.0f);
}

TEST(RayCaster, ManyRaysAreWrittenByIndexWhateverTheThreads) {
  auto cast = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    RayCaster caster(RayCasterOptions{threads, ""});
    caster.add_static(triangle_at_x(2.0f));
    caster.commit();
    std::vector<Ray> rays;
    for (int i = 0; i < 5000; ++i) {
      const float a = static_cast<float>(i) * 0.0007f - 1.7f;
      rays.push_back(Ray{{0, 0, 0}, Eigen::Vector3f(std::cos(a), std::sin(a), 0.1f).normalized(), 0.0f, 50.0f});
    }
    std::vector<RayHit> hits(rays.size());
    caster.intersect(rays, hits);
    return hits;
  };
  const auto one = cast(1), two = cast(2);
  size_t hit_count = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i].hit(), two[i].hit()) << i;
    ASSERT_EQ(one[i].t_m, two[i].t_m) << i;
    if (one[i].hit()) {
      ++hit_count;
      const float expected = 2.0f / (std::cos(static_cast<float>(i) * 0.0007f - 1.7f) /
                                     Eigen::Vector3f(std::cos(static_cast<float>(i) * 0.0007f - 1.7f),
                                                     std::sin(static_cast<float>(i) * 0.0007f - 1.7f), 0.1f)
                                         .norm());
      ASSERT_NEAR(one[i].t_m, expected, 1e-4f);
    }
  }
  EXPECT_GT(hit_count, 100u);
  EXPECT_LT(hit_count, one.size());
}

TEST(MeshLoader, ReadsARealThirdPartyMeshWithItsMaterials) {
  const std::filesystem::path spider = "/usr/share/assimp/models/OBJ/spider.obj";
  if (!std::filesystem::exists(spider)) GTEST_SKIP() << "assimp-testmodels not installed";
  const TriangleMesh mesh = MeshLoader::load(spider);
  EXPECT_GT(mesh.triangle_count(), 1000u);
  EXPECT_EQ(mesh.triangle_material.size(), mesh.triangle_count());
  EXPECT_GT(mesh.material_names.size(), 1u);
  for (const auto& t : mesh.triangles) {
    for (auto v : t) ASSERT_LT(v, mesh.vertices_m.size());
  }
}

TEST(MeshLoader, BadMeshFilesRaiseInputErrorNamingTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "radar4d-mesh-loader-test";
  std::filesystem::create_directories(dir);
  const auto garbage = dir / "garbage.obj";
  {
    std::ofstream out(garbage);
    out << "this is not\x01 a mesh\nf 1 2 9\n";
  }
  try {
    MeshLoader::load(garbage);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), garbage.string());
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace radar4d::sim
