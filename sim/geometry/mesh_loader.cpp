#include "sim/geometry/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "sim/scene/material_colors.hpp"

namespace radar4d::sim {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& what) { throw InputError(file.string(), 0, what); }

bool is_gltf(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb";
}

// glTF's axes (+Y up, +Z forward, +X left) as REP 103 (x forward, y left, z up).
Eigen::Matrix3f model_from_file_axes(const fs::path& file) {
  if (!is_gltf(file)) return Eigen::Matrix3f::Identity();
  Eigen::Matrix3f r;
  r << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return r;
}

Eigen::Affine3f to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4f e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return Eigen::Affine3f(e);
}

// A binary glTF's 12-byte header gives the file's length; assimp does not check it, so a cut
// or padded file would load as whatever its chunks happen to hold.
void check_glb_length(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char header[12] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || std::memcmp(header, "glTF", 4) != 0) return;  // not a GLB: assimp reports what it is
  const std::uint32_t length = static_cast<std::uint32_t>(header[8]) | static_cast<std::uint32_t>(header[9]) << 8 |
                               static_cast<std::uint32_t>(header[10]) << 16 | static_cast<std::uint32_t>(header[11]) << 24;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!ec && size != length) {
    fail(file, "cannot read mesh: the GLB header gives a length of " + std::to_string(length) + " bytes, the file has " +
                   std::to_string(size) + " (cut short or not one GLB)");
  }
}

// A PLY header declares how many elements of each kind follow, and assimp allocates for that
// many before reading them: a header claiming 4e9 vertices made it ask for 48 GB (which aborts a
// sanitized build, and could succeed lazily on an overcommitting machine). Each element needs at
// least its scalar properties' bytes (binary; one byte per list count) or two characters per
// property (ASCII: a digit and a separator), so a count the rest of the file cannot hold is
// refused here. Anything this cannot parse is left to assimp to report.
void check_ply_element_counts(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) return;
  bool binary = false;
  std::vector<std::pair<std::string, std::uint64_t>> elements;  // name, count
  std::vector<std::uint64_t> min_bytes;                          // per element of each kind
  auto scalar_bytes = [](const std::string& type) -> std::uint64_t {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32")
      return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      std::string format;
      words >> format;
      binary = format.rfind("binary", 0) == 0;
    } else if (keyword == "element") {
      std::string name;
      std::uint64_t count = 0;
      if (!(words >> name >> count)) return;
      elements.emplace_back(name, count);
      min_bytes.push_back(0);
    } else if (keyword == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      std::uint64_t bytes = binary ? scalar_bytes(type) : 2;
      if (type == "list") {
        std::string count_type;
        words >> count_type;
        bytes = binary ? scalar_bytes(count_type) : 2;
      }
      if (bytes == 0) return;  // an unknown type: assimp says what is wrong
      min_bytes.back() += bytes;
    }
  }
  if (!in) return;  // no end_header
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  const auto header_end = in.tellg();
  if (ec || header_end < 0) return;
  const std::uint64_t body = size - static_cast<std::uint64_t>(header_end);
  std::uint64_t left = body;  // what the elements so far leave at least
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const auto& [name, count] = elements[i];
    if (min_bytes[i] == 0) continue;
    if (count > left / min_bytes[i]) {
      fail(file, "cannot read mesh: the PLY header declares " + std::to_string(count) + " " + name +
                     " elements of at least " + std::to_string(min_bytes[i]) + " bytes each, but " + std::to_string(body) +
                     " bytes follow the header");
    }
    left -= count * min_bytes[i];
  }
}

const aiScene* read(Assimp::Importer& importer, const fs::path& file, unsigned flags) {
  check_glb_length(file);
  check_ply_element_counts(file);
  // Points and lines carry no surface for the radar: drop them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(file.string(), flags | aiProcess_Triangulate | aiProcess_SortByPType |
                                                              aiProcess_ValidateDataStructure);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    fail(file, std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  return scene;
}

// The colour the file gives a material: glTF's base colour (assimp also maps it to the diffuse
// colour, but the base colour is the one glTF defines), else the diffuse colour other formats
// have; clamped to [0, 1]. std::nullopt when the file gives none or a non-finite one.
std::optional<std::array<float, 3>> file_color(const aiMaterial* material, bool gltf) {
  aiColor4D color;
  bool found = gltf && material->Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS;
  if (!found) {
    aiColor3D diffuse;
    found = material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS;
    color = aiColor4D(diffuse.r, diffuse.g, diffuse.b, 1.0f);
  }
  if (!found || !std::isfinite(color.r) || !std::isfinite(color.g) || !std::isfinite(color.b)) return std::nullopt;
  return std::array<float, 3>{std::clamp(color.r, 0.0f, 1.0f), std::clamp(color.g, 0.0f, 1.0f),
                              std::clamp(color.b, 0.0f, 1.0f)};
}

void read_materials(const aiScene* scene, const fs::path& file, TriangleMesh& mesh) {
  mesh.material_names.reserve(scene->mNumMaterials);
  mesh.material_colors.reserve(scene->mNumMaterials);
  const bool gltf = is_gltf(file);
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    aiString name;
    if (scene->mMaterials[i]->Get(AI_MATKEY_NAME, name) != AI_SUCCESS) name = "";
    mesh.material_names.emplace_back(name.C_Str());
    mesh.material_colors.push_back(
        file_color(scene->mMaterials[i], gltf).value_or(fallback_material_color(mesh.material_names.back())));
  }
  if (mesh.material_names.empty()) {
    mesh.material_names.emplace_back("");
    mesh.material_colors.push_back(kUnknownMaterialColor);
  }
  if (mesh.material_names.size() > std::numeric_limits<std::uint16_t>::max()) fail(file, "too many materials (more than 65535)");
}

// Appends the triangles of one assimp mesh; returns the index of its first vertex.
size_t append_part(const aiMesh* part, const fs::path& file, TriangleMesh& mesh) {
  const size_t base = mesh.vertices_m.size();
  if (base + part->mNumVertices > std::numeric_limits<std::uint32_t>::max()) fail(file, "too many vertices (more than 2^32)");
  for (unsigned v = 0; v < part->mNumVertices; ++v) {
    const aiVector3D& p = part->mVertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      fail(file, "vertex " + std::to_string(v) + " is not finite");
    }
    mesh.vertices_m.emplace_back(p.x, p.y, p.z);
  }
  const auto material =
      static_cast<std::uint16_t>(part->mMaterialIndex < mesh.material_names.size() ? part->mMaterialIndex : 0);
  for (unsigned f = 0; f < part->mNumFaces; ++f) {
    const aiFace& face = part->mFaces[f];
    if (face.mNumIndices != 3) continue;
    mesh.triangles.push_back({static_cast<std::uint32_t>(base + face.mIndices[0]),
                              static_cast<std::uint32_t>(base + face.mIndices[1]),
                              static_cast<std::uint32_t>(base + face.mIndices[2])});
    mesh.triangle_material.push_back(material);
  }
  return base;
}

bool has_triangles(const aiMesh* part) { return (part->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0; }

// ---- skeletal and node animation ----

class HierarchyReader {
 public:
  explicit HierarchyReader(const aiScene* scene) { visit(scene->mRootNode, -1); }

  std::vector<SkeletonNode> nodes;
  std::vector<const aiNode*> sources;
  std::map<std::string, int> by_name;  // the first node of a name wins, as assimp's lookups do

 private:
  void visit(const aiNode* node, int parent) {
    const int index = static_cast<int>(nodes.size());
    nodes.push_back(SkeletonNode{node->mName.C_Str(), parent, to_eigen(node->mTransformation)});
    sources.push_back(node);
    by_name.emplace(node->mName.C_Str(), index);
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], index);
  }
};

// Keeps the four heaviest influences of each vertex and normalises them.
class InfluenceCollector {
 public:
  explicit InfluenceCollector(size_t vertices) : lists_(vertices) {}
  void add(size_t vertex, std::uint32_t binding, float weight) {
    if (weight > 0.0f && std::isfinite(weight)) lists_[vertex].push_back({weight, binding});
  }
  bool empty(size_t vertex) const { return lists_[vertex].empty(); }
  std::vector<VertexInfluence> finish() {
    std::vector<VertexInfluence> out(lists_.size());
    for (size_t v = 0; v < lists_.size(); ++v) {
      auto& list = lists_[v];
      std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      if (list.size() > 4) list.resize(4);
      float total = 0.0f;
      for (const auto& [w, b] : list) total += w;
      VertexInfluence influence;
      influence.weight = {0, 0, 0, 0};
      for (size_t k = 0; k < list.size(); ++k) {
        influence.binding[k] = list[k].second;
        influence.weight[k] = list[k].first / total;
      }
      out[v] = influence;
    }
    return out;
  }

 private:
  std::vector<std::vector<std::pair<float, std::uint32_t>>> lists_;
};

SkeletalClip read_clip(const aiAnimation* animation, unsigned index, const HierarchyReader& hierarchy) {
  SkeletalClip clip;
  clip.name = animation->mName.length > 0 ? animation->mName.C_Str() : "animation" + std::to_string(index);
  const double ticks_per_s = animation->mTicksPerSecond > 0 ? animation->mTicksPerSecond : 25.0;
  clip.duration_s = animation->mDuration / ticks_per_s;
  for (unsigned c = 0; c < animation->mNumChannels; ++c) {
    const aiNodeAnim* source = animation->mChannels[c];
    auto found = hierarchy.by_name.find(source->mNodeName.C_Str());
    if (found == hierarchy.by_name.end()) continue;  // animates a node this file does not have
    NodeChannel channel;
    channel.node = found->second;
    for (unsigned k = 0; k < source->mNumPositionKeys; ++k) {
      const auto& key = source->mPositionKeys[k];
      channel.position_times_s.push_back(key.mTime / ticks_per_s);
      channel.positions.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
    }
    for (unsigned k = 0; k < source->mNumRotationKeys; ++k) {
      const auto& key = source->mRotationKeys[k];
      channel.rotation_times_s.push_back(key.mTime / ticks_per_s);
      channel.rotations.emplace_back(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
      channel.rotations.back().normalize();
    }
    for (unsigned k = 0; k < source->mNumScalingKeys; ++k) {
      const auto& key = source->mScalingKeys[k];
      channel.scale_times_s.push_back(key.mTime / ticks_per_s);
      channel.scales.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
    }
    clip.channels.push_back(std::move(channel));
  }
  return clip;
}

AnimatedMesh load_skeletal(const fs::path& file) {
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_LBW_MAX_WEIGHTS, 4);
  const aiScene* scene = read(importer, file, aiProcess_JoinIdenticalVertices | aiProcess_LimitBoneWeights);
  AnimatedMesh out;
  out.model_from_file = model_from_file_axes(file);
  read_materials(scene, file, out.mesh);
  HierarchyReader hierarchy(scene);
  out.nodes = hierarchy.nodes;

  std::vector<std::tuple<size_t, const aiMesh*, int>> parts;  // (first vertex, mesh, holding node)
  std::vector<bool> seen(scene->mNumMeshes, false);
  for (size_t n = 0; n < hierarchy.sources.size(); ++n) {
    const aiNode* node = hierarchy.sources[n];
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const unsigned m = node->mMeshes[k];
      if (m >= scene->mNumMeshes || !has_triangles(scene->mMeshes[m])) continue;
      // A skinned mesh follows its bones wherever it is instanced: add it once.
      if (scene->mMeshes[m]->HasBones() && seen[m]) continue;
      seen[m] = true;
      parts.emplace_back(append_part(scene->mMeshes[m], file, out.mesh), scene->mMeshes[m], static_cast<int>(n));
    }
  }
  if (out.mesh.triangles.empty()) fail(file, "the mesh holds no triangles");

  InfluenceCollector influences(out.mesh.vertices_m.size());
  std::map<int, std::uint32_t> rigid_binding;  // node → binding with identity offset
  auto rigid_binding_of = [&](int node) {
    auto [it, inserted] = rigid_binding.emplace(node, static_cast<std::uint32_t>(out.bindings.size()));
    if (inserted) out.bindings.push_back(Binding{node, Eigen::Affine3f::Identity()});
    return it->second;
  };
  for (const auto& [base, part, holder] : parts) {
    for (unsigned b = 0; b < part->mNumBones; ++b) {
      const aiBone* bone = part->mBones[b];
      auto found = hierarchy.by_name.find(bone->mName.C_Str());
      if (found == hierarchy.by_name.end()) fail(file, std::string("bone '") + bone->mName.C_Str() + "' names no node");
      const auto binding = static_cast<std::uint32_t>(out.bindings.size());
      out.bindings.push_back(Binding{found->second, to_eigen(bone->mOffsetMatrix)});
      for (unsigned w = 0; w < bone->mNumWeights; ++w) {
        const aiVertexWeight& weight = bone->mWeights[w];
        if (weight.mVertexId < part->mNumVertices) influences.add(base + weight.mVertexId, binding, weight.mWeight);
      }
    }
    // Vertices no bone holds (and every vertex of a mesh without bones) move with the node.
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      if (influences.empty(base + v)) influences.add(base + v, rigid_binding_of(holder), 1.0f);
    }
  }
  out.influences = influences.finish();
  for (unsigned a = 0; a < scene->mNumAnimations; ++a) {
    SkeletalClip clip = read_clip(scene->mAnimations[a], a, hierarchy);
    if (!(clip.duration_s >= 0) || !std::isfinite(clip.duration_s)) fail(file, "animation '" + clip.name + "' has a bad duration");
    out.clips.push_back(std::move(clip));
  }
  return out;
}

// ---- keyframed MD2 ----

bool is_md2(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && std::memcmp(magic, "IDP2", 4) == 0;
}

// assimp reads one MD2 frame per import and does not report frame names, so the names that
// define the clips are read from the header here ("stand01".."stand40" form "stand").
std::vector<std::string> md2_frame_names(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::int32_t header[17] = {};
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) fail(file, "truncated MD2 header");
  const std::int32_t frame_size = header[4], frame_count = header[10], frames_offset = header[14];
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::int64_t>(in.tellg());
  if (frame_count <= 0 || frame_count > 4096 || frame_size < 40 || frames_offset < 68 ||
      frames_offset + static_cast<std::int64_t>(frame_count) * frame_size > file_size) {
    fail(file, "bad MD2 frame table");
  }
  std::vector<std::string> names;
  for (std::int32_t f = 0; f < frame_count; ++f) {
    char name[17] = {};
    in.seekg(frames_offset + static_cast<std::int64_t>(f) * frame_size + 24);
    in.read(name, 16);
    names.emplace_back(name);
  }
  return names;
}

std::string clip_of_frame(const std::string& frame_name) {
  size_t end = frame_name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(frame_name[end - 1]))) --end;
  return frame_name.substr(0, end);
}

AnimatedMesh load_keyframed(const fs::path& file) {
  const std::vector<std::string> names = md2_frame_names(file);
  AnimatedMesh out;
  for (size_t f = 0; f < names.size(); ++f) {
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_IMPORT_MD2_KEYFRAME, static_cast<int>(f));
    // No vertex joining: every frame must keep the same vertex order.
    const aiScene* scene = read(importer, file, 0);
    TriangleMesh frame;
    read_materials(scene, file, frame);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      if (has_triangles(scene->mMeshes[m])) append_part(scene->mMeshes[m], file, frame);
    }
    if (frame.triangles.empty()) fail(file, "the mesh holds no triangles");
    if (f == 0) {
      out.mesh = frame;
    } else if (frame.vertices_m.size() != out.mesh.vertices_m.size()) {
      fail(file, "frame " + std::to_string(f) + " has a different vertex count");
    }
    out.keyframes.push_back(std::move(frame.vertices_m));
  }
  out.nodes.push_back(SkeletonNode{"root", -1, Eigen::Affine3f::Identity()});
  out.bindings.push_back(Binding{});
  out.influences.assign(out.mesh.vertices_m.size(), VertexInfluence{});
  for (size_t f = 0; f < names.size(); ++f) {
    const std::string clip = clip_of_frame(names[f]);
    if (out.keyframe_clips.empty() || out.keyframe_clips.back().name != clip) {
      out.keyframe_clips.push_back(KeyframeClip{clip.empty() ? "frames" : clip, static_cast<int>(f), 0});
    }
    ++out.keyframe_clips.back().frame_count;
  }
  return out;
}

}  // namespace

TriangleMesh MeshLoader::load(const fs::path& file) {
  Assimp::Importer importer;
  const aiScene* scene =
      read(importer, file, aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices | aiProcess_FindInvalidData);
  TriangleMesh mesh;
  read_materials(scene, file, mesh);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    if (has_triangles(scene->mMeshes[m])) append_part(scene->mMeshes[m], file, mesh);
  }
  if (mesh.triangles.empty()) fail(file, "the mesh holds no triangles");
  const Eigen::Matrix3f axes = model_from_file_axes(file);
  if (!axes.isIdentity()) {
    for (auto& v : mesh.vertices_m) v = axes * v;
  }
  return mesh;
}

AnimatedMesh MeshLoader::load_animated(const fs::path& file) {
  return is_md2(file) ? load_keyframed(file) : load_skeletal(file);
}

std::string MeshLoader::library_version() {
  char revision[16];
  std::snprintf(revision, sizeof revision, "%x", aiGetVersionRevision());
  return "assimp " + std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
         std::to_string(aiGetVersionPatch()) + " (revision " + revision + ")";
}

}  // namespace radar4d::sim
