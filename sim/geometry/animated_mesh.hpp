// A mesh that can move: what the mesh loader reads from a rigged (skinned), node-animated or
// keyframed (MD2) file, as plain data with no assimp types. Skinning and playback live in
// sim/people/skinning.hpp.
//
// Every vertex is bound to one or more "bindings" (a node of the hierarchy plus an offset
// matrix): position = Σ wᵢ · global(nodeᵢ) · offsetᵢ · rest_position. For a skinned mesh the
// bindings are its bones and the offsets the inverse bind matrices; a mesh without bones is
// bound rigidly to the node that holds it (offset identity). A static mesh is the special case
// with no animation clips.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/geometry/triangle_mesh.hpp"

namespace radar4d::sim {

struct SkeletonNode {
  std::string name;
  int parent = -1;  // always an index below this node's own (parents come first)
  Eigen::Affine3f rest_local = Eigen::Affine3f::Identity();  // parent_from_node
};

struct Binding {
  int node = 0;
  Eigen::Affine3f offset = Eigen::Affine3f::Identity();  // node_from_mesh in the bind pose
};

// Up to four bindings per vertex; weights are normalised to sum to 1, unused slots weigh 0.
struct VertexInfluence {
  std::array<std::uint32_t, 4> binding{0, 0, 0, 0};
  std::array<float, 4> weight{1, 0, 0, 0};
};

// One node's keys in a clip. Times in seconds from the clip start, strictly increasing; an
// empty key list leaves that part of the rest transform as it is.
struct NodeChannel {
  int node = 0;
  std::vector<double> position_times_s;
  std::vector<Eigen::Vector3f> positions;
  std::vector<double> rotation_times_s;
  std::vector<Eigen::Quaternionf> rotations;
  std::vector<double> scale_times_s;
  std::vector<Eigen::Vector3f> scales;
};

struct SkeletalClip {
  std::string name;
  double duration_s = 0.0;
  std::vector<NodeChannel> channels;
};

// A run of consecutive keyframes (MD2 frames named "run1".."run6" form the clip "run").
struct KeyframeClip {
  std::string name;
  int first_frame = 0;
  int frame_count = 1;
};

struct AnimatedMesh {
  TriangleMesh mesh;  // topology, materials and the rest (bind) positions, in the file's frame
  std::vector<SkeletonNode> nodes;
  std::vector<Binding> bindings;
  std::vector<VertexInfluence> influences;  // one per vertex
  std::vector<SkeletalClip> clips;
  // Keyframed meshes: the vertex positions of every frame (same vertices as mesh), and the
  // clips that group them. Empty for skinned and static meshes.
  std::vector<std::vector<Eigen::Vector3f>> keyframes;
  std::vector<KeyframeClip> keyframe_clips;
  // The file's axes turned into REP 103 (z up): glTF's +Y-up, +Z-forward axes become
  // x = z_gltf, y = x_gltf, z = y_gltf; identity for every other format.
  Eigen::Matrix3f model_from_file = Eigen::Matrix3f::Identity();
};

}  // namespace radar4d::sim
