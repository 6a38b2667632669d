// Linear-blend skinning and keyframe playback: hand-built skeletons with known answers, the
// built-in humanoid, and the real third-party meshes of Debian's assimp-testmodels.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "sim/geometry/mesh_loader.hpp"
#include "sim/people/skinning.hpp"
#include "sim/scene/scene_loader.hpp"

namespace radar4d::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kTestModels = "/usr/share/assimp/models";

// Two nodes: root at the origin and "elbow" 1 m along +x. Vertex 0 belongs to the root,
// vertex 1 (2 m along x) to the elbow, vertex 2 (1.5 m) half to each.
AnimatedMesh two_bone_arm() {
  AnimatedMesh arm;
  arm.mesh.vertices_m = {{0.5f, 0, 0}, {2.0f, 0, 0}, {1.5f, 0, 0}};
  arm.mesh.triangles = {{0, 1, 2}};
  arm.mesh.triangle_material = {0};
  arm.mesh.material_names = {"skin"};
  arm.nodes.push_back(SkeletonNode{"root", -1, Eigen::Affine3f::Identity()});
  arm.nodes.push_back(SkeletonNode{"elbow", 0, Eigen::Affine3f(Eigen::Translation3f(1, 0, 0))});
  arm.bindings.push_back(Binding{0, Eigen::Affine3f::Identity()});
  arm.bindings.push_back(Binding{1, Eigen::Affine3f(Eigen::Translation3f(-1, 0, 0))});  // inverse bind
  VertexInfluence root_only, elbow_only, half;
  elbow_only.binding = {1, 0, 0, 0};
  half.binding = {0, 1, 0, 0};
  half.weight = {0.5f, 0.5f, 0, 0};
  arm.influences = {root_only, elbow_only, half};
  // "bend": the elbow turns from 0 to 90° about +z over one second.
  SkeletalClip bend{"bend", 1.0, {}};
  NodeChannel channel;
  channel.node = 1;
  channel.rotation_times_s = {0.0, 1.0};
  channel.rotations = {Eigen::Quaternionf::Identity(),
                       Eigen::Quaternionf(Eigen::AngleAxisf(std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitZ()))};
  bend.channels.push_back(channel);
  arm.clips.push_back(bend);
  return arm;
}

TEST(Skinning, KnownBoneRotationMovesKnownVertices) {
  const AnimatedMesh arm = two_bone_arm();
  const Skinner skinner(arm);
  std::vector<Eigen::Affine3f> locals = skinner.rest_locals();
  locals[1] = locals[1] * Eigen::AngleAxisf(std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitZ());
  std::vector<Eigen::Vector3f> p(3);
  skinner.skin(locals, p);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3f(0.5f, 0, 0), 1e-6f)) << p[0].transpose();
  // 1 m beyond the elbow, turned 90° about z around the elbow at (1, 0, 0).
  EXPECT_LT((p[1] - Eigen::Vector3f(1, 1, 0)).norm(), 1e-6f) << p[1].transpose();
  // Half the rest position plus half the rotated one: 0.5·(1.5, 0) + 0.5·(1, 0.5).
  EXPECT_LT((p[2] - Eigen::Vector3f(1.25f, 0.25f, 0)).norm(), 1e-6f) << p[2].transpose();
}

TEST(Skinning, RestPoseReproducesTheBindMesh) {
  const AnimatedMesh arm = two_bone_arm();
  const Skinner skinner(arm);
  std::vector<Eigen::Vector3f> p(3);
  skinner.pose(*skinner.find_motion("stand"), 0.0, p);
  for (size_t v = 0; v < 3; ++v) EXPECT_LT((p[v] - arm.mesh.vertices_m[v]).norm(), 1e-6f);
}

TEST(Skinning, VelocityOfAConstantRateBendIsAnalytic) {
  const AnimatedMesh arm = two_bone_arm();
  const Skinner skinner(arm);
  const Motion bend = *skinner.find_motion("bend");
  std::vector<Eigen::Vector3f> p(3), v(3);
  skinner.pose_with_velocity(bend, 0.5, p, v);
  // At 45°, the tip moves on a 1 m circle around the elbow at π/2 rad/s.
  const float c = std::cos(std::numbers::pi_v<float> / 4);
  EXPECT_LT((p[1] - Eigen::Vector3f(1 + c, c, 0)).norm(), 1e-5f);
  const Eigen::Vector3f expected = std::numbers::pi_v<float> / 2 * Eigen::Vector3f(-c, c, 0);
  EXPECT_LT((v[1] - expected).norm(), 0.01f * expected.norm()) << v[1].transpose();
  EXPECT_LT(v[0].norm(), 1e-6f);
}

TEST(Skinning, UnknownActionsAreNotFoundAndStandFallsBackToRest) {
  const AnimatedMesh arm = two_bone_arm();
  const Skinner skinner(arm);
  EXPECT_FALSE(skinner.find_motion("walk"));
  EXPECT_EQ(skinner.find_motion("stand")->kind, Motion::Kind::kRest);
  EXPECT_EQ(skinner.motion_names(), std::vector<std::string>{"bend"});
}

TEST(BuiltinHumanoid, IsARiggedMeshWithTheActionClips) {
  const fs::path file = builtin_humanoid_mesh(default_assets_dir());
  const AnimatedMesh humanoid = MeshLoader::load_animated(file);
  EXPECT_GE(humanoid.nodes.size(), 17u);
  EXPECT_GE(humanoid.bindings.size(), 17u);
  EXPECT_GE(humanoid.mesh.triangle_count(), 3000u);
  const Skinner skinner(humanoid);
  for (const char* action : {"stand", "walk", "run", "crouch", "lie", "lie_supine", "lie_prone", "lie_side", "climb"}) {
    const auto motion = skinner.find_motion(action);
    ASSERT_TRUE(motion) << action;
    EXPECT_EQ(motion->kind, Motion::Kind::kSkeletal) << action;
  }
  // Bind pose: 1.75 m tall, feet on the ground, facing +x (REP 103 after the glTF axis turn).
  std::vector<Eigen::Vector3f> p(skinner.vertex_count());
  skinner.pose(*skinner.find_motion("stand"), 0.0, p);
  Eigen::Vector3f lo = p[0], hi = p[0];
  for (const auto& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  EXPECT_NEAR(lo.z(), 0.0f, 0.01f);
  EXPECT_NEAR(hi.z(), kBuiltinHumanoidHeight_m, 0.02f);
  EXPECT_LT(hi.x() - lo.x(), 0.45f);  // shallow front to back
  EXPECT_GT(hi.y() - lo.y(), 0.35f);  // wide side to side
  // The rest pose (node transforms as stored) reproduces the stored vertices: the inverse bind
  // matrices agree with the joint hierarchy.
  std::vector<Eigen::Vector3f> rest(skinner.vertex_count());
  skinner.skin(skinner.rest_locals(), rest);
  double worst = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    worst = std::max(worst, static_cast<double>((rest[v] - humanoid.model_from_file * humanoid.mesh.vertices_m[v]).norm()));
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(BuiltinHumanoid, ForearmRotationMovesTheHandAboutTheElbow) {
  const AnimatedMesh humanoid = MeshLoader::load_animated(builtin_humanoid_mesh(default_assets_dir()));
  const Skinner skinner(humanoid);
  int forearm = -1;
  for (size_t n = 0; n < humanoid.nodes.size(); ++n) {
    if (humanoid.nodes[n].name == "forearm_l") forearm = static_cast<int>(n);
  }
  ASSERT_GE(forearm, 0);
  // A vertex held by the left hand alone (each skinned part has its own bindings).
  auto held_by_hand = [&](const VertexInfluence& influence) {
    const Binding& binding = humanoid.bindings[influence.binding[0]];
    return influence.weight[0] == 1.0f && humanoid.nodes[static_cast<size_t>(binding.node)].name == "hand_l";
  };
  size_t vertex = humanoid.influences.size();
  for (size_t v = 0; v < humanoid.influences.size() && vertex == humanoid.influences.size(); ++v) {
    if (held_by_hand(humanoid.influences[v])) vertex = v;
  }
  ASSERT_LT(vertex, humanoid.influences.size());

  // Global transform of the elbow (the forearm joint) in the rest pose, model frame.
  std::vector<Eigen::Affine3f> global(humanoid.nodes.size());
  for (size_t n = 0; n < humanoid.nodes.size(); ++n) {
    const int parent = humanoid.nodes[n].parent;
    global[n] = parent < 0 ? humanoid.nodes[n].rest_local : global[static_cast<size_t>(parent)] * humanoid.nodes[n].rest_local;
  }
  const Eigen::Affine3f elbow = global[static_cast<size_t>(forearm)];
  const Eigen::AngleAxisf bend(std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitX());
  std::vector<Eigen::Affine3f> locals = skinner.rest_locals();
  locals[static_cast<size_t>(forearm)] = locals[static_cast<size_t>(forearm)] * bend;
  std::vector<Eigen::Vector3f> rest(skinner.vertex_count()), bent(skinner.vertex_count());
  skinner.skin(skinner.rest_locals(), rest);
  skinner.skin(locals, bent);
  // Expected: the rest vertex turned by the bend about the elbow's own axes (file frame), then
  // the axis turn into the model frame.
  const Eigen::Vector3f file_rest = humanoid.mesh.vertices_m[vertex];
  const Eigen::Vector3f file_expected = elbow * (bend * (elbow.inverse() * file_rest));
  const Eigen::Vector3f expected = humanoid.model_from_file * file_expected;
  EXPECT_LT((bent[vertex] - expected).norm(), 1e-4f) << bent[vertex].transpose() << " vs " << expected.transpose();
  EXPECT_GT((bent[vertex] - rest[vertex]).norm(), 0.05f);  // the hand really moved
}

TEST(ThirdPartyMeshes, RiggedXFileSkinsToItsStaticShapeAndAnimates) {
  const fs::path file = kTestModels / "X" / "BCN_Epileptic.X";
  const AnimatedMesh model = MeshLoader::load_animated(file);
  EXPECT_GE(model.bindings.size(), 50u);
  ASSERT_EQ(model.clips.size(), 1u);
  EXPECT_EQ(model.clips[0].name, "Epileptisch");
  EXPECT_NEAR(model.clips[0].duration_s, 15840.0 / 4800.0, 1e-9);
  const Skinner skinner(model);
  std::vector<Eigen::Vector3f> rest(skinner.vertex_count());
  skinner.skin(skinner.rest_locals(), rest);
  // The bones' offset matrices agree with the frame hierarchy: the rest pose is the stored mesh
  // (skinning ignores the transform of the frame holding a skinned mesh, as the X format says).
  double worst = 0;
  for (size_t v = 0; v < rest.size(); ++v) worst = std::max(worst, static_cast<double>((rest[v] - model.mesh.vertices_m[v]).norm()));
  EXPECT_LT(worst, 1e-3);
  // A 1.8 m figure, Y up as the file is authored.
  Eigen::Vector3f lo = rest[0], hi = rest[0];
  for (const auto& q : rest) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  EXPECT_NEAR(hi.y() - lo.y(), 1.81f, 0.05f);
  // Playing the clip moves the body.
  const Motion clip = *skinner.find_motion("Epileptisch");
  std::vector<Eigen::Vector3f> a(skinner.vertex_count()), b(skinner.vertex_count()), v(skinner.vertex_count());
  skinner.pose(clip, 0.5, a);
  skinner.pose_with_velocity(clip, 1.5, b, v);
  float moved = 0, fastest = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    moved = std::max(moved, (a[i] - b[i]).norm());
    fastest = std::max(fastest, v[i].norm());
  }
  EXPECT_GT(moved, 0.05f);
  EXPECT_GT(fastest, 0.1f);
}

TEST(ThirdPartyMeshes, Md2PlaysItsKeyframesByFrameRange) {
  const AnimatedMesh model = MeshLoader::load_animated(kTestModels / "MD2" / "sydney.md2");
  ASSERT_EQ(model.keyframes.size(), 198u);
  ASSERT_GE(model.keyframe_clips.size(), 4u);
  EXPECT_EQ(model.keyframe_clips[0].name, "stand");
  EXPECT_EQ(model.keyframe_clips[0].frame_count, 40);
  EXPECT_EQ(model.keyframe_clips[1].name, "run");
  EXPECT_EQ(model.keyframe_clips[1].first_frame, 40);
  EXPECT_EQ(model.keyframe_clips[1].frame_count, 6);
  const Skinner skinner(model, 10.0);
  const Motion run = *skinner.find_motion("run");
  EXPECT_NEAR(run.duration_s, 0.6, 1e-12);
  EXPECT_EQ(skinner.find_motion("crouch")->name, "crstnd");
  // Halfway between frames 41 and 42 (t = 0.15 s at 10 Hz): the mean of the two, moving at
  // (frame 42 − frame 41) · 10 per second.
  std::vector<Eigen::Vector3f> p(skinner.vertex_count()), v(skinner.vertex_count());
  skinner.pose_with_velocity(run, 0.15, p, v);
  float moved = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3f mid = 0.5f * (model.keyframes[41][i] + model.keyframes[42][i]);
    ASSERT_LT((p[i] - mid).norm(), 1e-3f);
    const Eigen::Vector3f rate = (model.keyframes[42][i] - model.keyframes[41][i]) * 10.0f;
    ASSERT_LT((v[i] - rate).norm(), 1e-2f + 1e-3f * rate.norm());
    moved = std::max(moved, rate.norm());
  }
  EXPECT_GT(moved, 1.0f);  // in the file's units (about an inch): the run really moves
}

}  // namespace
}  // namespace radar4d::sim
