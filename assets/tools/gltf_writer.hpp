// A small glTF 2.0 binary (.glb) writer for the asset generators: meshes with materials,
// a node hierarchy, skins (4 joints per vertex) and linear animation clips.
//
// Everything handed to the writer is in ROS REP 103 axes (x forward, y left, z up), metres.
// glTF fixes +Y up and +Z forward, so the writer turns every position, normal, translation,
// rotation, scale and matrix into glTF axes with the proper rotation
//   gltf = (y_rep, z_rep, x_rep)
// and radar4d's mesh loader turns glTF files back. A viewer (Blender, three.js) then shows
// the assets upright and facing its front.
//
// The output is deterministic: the JSON is written with fixed key order and shortest
// round-trip numbers, the binary chunk is little-endian float32 / uint16 / uint32.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gltf {

using Vec3f = std::array<float, 3>;
using Vec4f = std::array<float, 4>;
using Mat4f = std::array<float, 16>;  // column-major, as glTF stores it

struct Material {
  std::string name;  // radar4d maps it onto its material table (first alphabetic token)
  Vec4f base_color{0.7f, 0.7f, 0.7f, 1.0f};
  float metallic = 0.0f;
  float roughness = 0.8f;
};

struct Primitive {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;  // empty, or one per position
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  int material = 0;
  // Skinned primitives only (empty otherwise): indices into the skin's joint list, and
  // weights that sum to 1 per vertex.
  std::vector<std::array<std::uint16_t, 4>> joints;
  std::vector<Vec4f> weights;
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

struct Node {
  std::string name;
  int parent = -1;  // index of the parent node, −1 for a root of the scene
  Vec3f translation{0, 0, 0};
  Vec4f rotation{0, 0, 0, 1};  // unit quaternion (x, y, z, w)
  Vec3f scale{1, 1, 1};
  int mesh = -1;
  int skin = -1;
};

struct Skin {
  std::string name;
  std::vector<int> joints;              // node indices
  std::vector<Mat4f> inverse_bind;      // one per joint: joint_from_model in the bind pose
  int skeleton = -1;                    // the root joint's node, or −1
};

enum class ChannelPath { kTranslation, kRotation, kScale };

struct Channel {
  int node = 0;
  ChannelPath path = ChannelPath::kRotation;
  std::vector<float> times_s;   // strictly increasing
  std::vector<Vec4f> values;    // one per time; translation and scale use the first three
};

struct Animation {
  std::string name;
  std::vector<Channel> channels;  // LINEAR interpolation (slerp for rotations)
};

struct Document {
  std::string generator = "radar4d assets/tools";
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Node> nodes;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
};

// The .glb bytes of the document. Throws std::invalid_argument on inconsistent input
// (a bad index, mismatched array sizes, non-increasing key times).
std::string to_glb(const Document& document);

// Writes to_glb(document) to path; false (with a message on stderr) when it cannot.
bool write_glb(const std::string& path, const Document& document);

}  // namespace gltf
