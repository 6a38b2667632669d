#include "assets/tools/gltf_writer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace gltf {
namespace {

static_assert(std::endian::native == std::endian::little, "glb is little-endian; this writer copies bytes");

using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// REP 103 → glTF axes: gltf = (y, z, x).
Vec3f to_gltf(const Vec3f& v) { return {v[1], v[2], v[0]}; }
Vec4f quaternion_to_gltf(const Vec4f& q) { return {q[1], q[2], q[0], q[3]}; }

// M' = C·M·Cᵀ with C the axis permutation above: entry (r, c) of M' is M(p(r), p(c)) where
// p = (1, 2, 0) picks the REP 103 axis behind each glTF axis. Row/column 3 stay.
Mat4f matrix_to_gltf(const Mat4f& m) {
  constexpr int p[4] = {1, 2, 0, 3};
  Mat4f out{};
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out[static_cast<size_t>(c * 4 + r)] = m[static_cast<size_t>(p[c] * 4 + p[r])];
  }
  return out;
}

// Numbers as float32 values, written with their shortest round-trip double form, so the JSON
// is identical on every run and min/max match the binary data exactly.
Json number(float value) { return Json(static_cast<double>(value)); }
template <size_t N>
Json numbers(const std::array<float, N>& values) {
  Json out = Json::array();
  for (float v : values) out.push_back(number(v));
  return out;
}

class Builder {
 public:
  // Appends raw bytes as a new buffer view (aligned to 4 bytes) and returns its index.
  int add_view(const void* data, size_t bytes, int target) {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    Json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    const auto* p = static_cast<const char*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size() - 1);
  }

  int add_accessor(int view, int component_type, size_t count, const char* type, Json min = nullptr,
                   Json max = nullptr) {
    Json accessor = {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
    if (!min.is_null()) accessor["min"] = std::move(min);
    if (!max.is_null()) accessor["max"] = std::move(max);
    accessors_.push_back(std::move(accessor));
    return static_cast<int>(accessors_.size() - 1);
  }

  int vec3(const std::vector<Vec3f>& values, bool with_bounds, int target) {
    std::vector<Vec3f> converted(values.size());
    std::transform(values.begin(), values.end(), converted.begin(), to_gltf);
    const int view = add_view(converted.data(), converted.size() * sizeof(Vec3f), target);
    if (!with_bounds) return add_accessor(view, kFloat, converted.size(), "VEC3");
    Vec3f lo{}, hi{};
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
    for (const Vec3f& v : converted) {
      for (size_t k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
    }
    return add_accessor(view, kFloat, converted.size(), "VEC3", numbers(lo), numbers(hi));
  }

  Json& accessors() { return accessors_; }
  Json& views() { return views_; }
  std::string& bin() { return bin_; }

 private:
  Json views_ = Json::array();
  Json accessors_ = Json::array();
  std::string bin_;
};

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("gltf: " + what);
}

void append_u32(std::string& out, std::uint32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

}  // namespace

std::string to_glb(const Document& doc) {
  Builder b;
  Json root;
  root["asset"] = {{"version", "2.0"}, {"generator", doc.generator}};
  root["scene"] = 0;

  Json roots = Json::array();
  for (size_t i = 0; i < doc.nodes.size(); ++i) {
    const int parent = doc.nodes[i].parent;
    require(parent >= -1 && parent < static_cast<int>(doc.nodes.size()) && parent != static_cast<int>(i),
            "node " + std::to_string(i) + " has a bad parent");
    if (parent < 0) roots.push_back(i);
  }
  root["scenes"] = Json::array({Json{{"nodes", roots}}});

  Json nodes = Json::array();
  for (size_t i = 0; i < doc.nodes.size(); ++i) {
    const Node& n = doc.nodes[i];
    Json node = {{"name", n.name}};
    Json children = Json::array();
    for (size_t c = 0; c < doc.nodes.size(); ++c) {
      if (doc.nodes[c].parent == static_cast<int>(i)) children.push_back(c);
    }
    if (!children.empty()) node["children"] = children;
    if (n.translation != Vec3f{0, 0, 0}) node["translation"] = numbers(to_gltf(n.translation));
    if (n.rotation != Vec4f{0, 0, 0, 1}) node["rotation"] = numbers(quaternion_to_gltf(n.rotation));
    if (n.scale != Vec3f{1, 1, 1}) node["scale"] = numbers(to_gltf(n.scale));
    if (n.mesh >= 0) {
      require(n.mesh < static_cast<int>(doc.meshes.size()), "node " + n.name + " names a missing mesh");
      node["mesh"] = n.mesh;
    }
    if (n.skin >= 0) {
      require(n.skin < static_cast<int>(doc.skins.size()), "node " + n.name + " names a missing skin");
      node["skin"] = n.skin;
    }
    nodes.push_back(std::move(node));
  }
  root["nodes"] = std::move(nodes);

  Json materials = Json::array();
  for (const Material& m : doc.materials) {
    materials.push_back({{"name", m.name},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", numbers(m.base_color)},
                           {"metallicFactor", number(m.metallic)},
                           {"roughnessFactor", number(m.roughness)}}}});
  }
  if (!materials.empty()) root["materials"] = std::move(materials);

  Json meshes = Json::array();
  for (const Mesh& mesh : doc.meshes) {
    Json primitives = Json::array();
    for (const Primitive& p : mesh.primitives) {
      const size_t n = p.positions.size();
      require(n > 0 && !p.triangles.empty(), "mesh " + mesh.name + " has an empty primitive");
      require(p.normals.empty() || p.normals.size() == n, "mesh " + mesh.name + ": normals do not match positions");
      require(p.joints.size() == p.weights.size() && (p.joints.empty() || p.joints.size() == n),
              "mesh " + mesh.name + ": joints/weights do not match positions");
      require(p.material >= 0 && p.material < static_cast<int>(doc.materials.size()),
              "mesh " + mesh.name + " names a missing material");
      for (const auto& t : p.triangles) {
        for (std::uint32_t v : t) require(v < n, "mesh " + mesh.name + " has a triangle index out of range");
      }
      Json attributes;
      attributes["POSITION"] = b.vec3(p.positions, true, kArrayBuffer);
      if (!p.normals.empty()) attributes["NORMAL"] = b.vec3(p.normals, false, kArrayBuffer);
      if (!p.joints.empty()) {
        const int jv = b.add_view(p.joints.data(), p.joints.size() * sizeof(p.joints[0]), kArrayBuffer);
        attributes["JOINTS_0"] = b.add_accessor(jv, kUnsignedShort, p.joints.size(), "VEC4");
        const int wv = b.add_view(p.weights.data(), p.weights.size() * sizeof(Vec4f), kArrayBuffer);
        attributes["WEIGHTS_0"] = b.add_accessor(wv, kFloat, p.weights.size(), "VEC4");
      }
      const int iv = b.add_view(p.triangles.data(), p.triangles.size() * sizeof(p.triangles[0]), kElementArrayBuffer);
      const int indices = b.add_accessor(iv, kUnsignedInt, p.triangles.size() * 3, "SCALAR");
      primitives.push_back({{"attributes", attributes}, {"indices", indices}, {"material", p.material}, {"mode", 4}});
    }
    meshes.push_back({{"name", mesh.name}, {"primitives", primitives}});
  }
  if (!meshes.empty()) root["meshes"] = std::move(meshes);

  Json skins = Json::array();
  for (const Skin& skin : doc.skins) {
    require(!skin.joints.empty() && skin.joints.size() == skin.inverse_bind.size(),
            "skin " + skin.name + ": joints and inverse bind matrices do not match");
    for (int j : skin.joints) {
      require(j >= 0 && j < static_cast<int>(doc.nodes.size()), "skin " + skin.name + " names a missing joint");
    }
    std::vector<Mat4f> converted(skin.inverse_bind.size());
    std::transform(skin.inverse_bind.begin(), skin.inverse_bind.end(), converted.begin(), matrix_to_gltf);
    const int view = b.add_view(converted.data(), converted.size() * sizeof(Mat4f), 0);
    Json entry = {{"name", skin.name},
                  {"inverseBindMatrices", b.add_accessor(view, kFloat, converted.size(), "MAT4")},
                  {"joints", skin.joints}};
    if (skin.skeleton >= 0) entry["skeleton"] = skin.skeleton;
    skins.push_back(std::move(entry));
  }
  if (!skins.empty()) root["skins"] = std::move(skins);

  Json animations = Json::array();
  for (const Animation& animation : doc.animations) {
    Json channels = Json::array();
    Json samplers = Json::array();
    for (const Channel& c : animation.channels) {
      require(!c.times_s.empty() && c.times_s.size() == c.values.size(),
              "animation " + animation.name + ": times and values do not match");
      require(std::adjacent_find(c.times_s.begin(), c.times_s.end(), std::greater_equal<float>()) == c.times_s.end(),
              "animation " + animation.name + ": key times must increase");
      require(c.node >= 0 && c.node < static_cast<int>(doc.nodes.size()),
              "animation " + animation.name + " names a missing node");
      const int tv = b.add_view(c.times_s.data(), c.times_s.size() * sizeof(float), 0);
      const int input = b.add_accessor(tv, kFloat, c.times_s.size(), "SCALAR", Json::array({number(c.times_s.front())}),
                                       Json::array({number(c.times_s.back())}));
      int output = 0;
      const char* path = "rotation";
      if (c.path == ChannelPath::kRotation) {
        std::vector<Vec4f> q(c.values.size());
        std::transform(c.values.begin(), c.values.end(), q.begin(), quaternion_to_gltf);
        output = b.add_accessor(b.add_view(q.data(), q.size() * sizeof(Vec4f), 0), kFloat, q.size(), "VEC4");
      } else {
        std::vector<Vec3f> v3(c.values.size());
        std::transform(c.values.begin(), c.values.end(), v3.begin(), [](const Vec4f& v) { return Vec3f{v[0], v[1], v[2]}; });
        output = b.vec3(v3, false, 0);
        path = c.path == ChannelPath::kTranslation ? "translation" : "scale";
      }
      samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", c.node}, {"path", path}}}});
    }
    animations.push_back({{"name", animation.name}, {"channels", channels}, {"samplers", samplers}});
  }
  if (!animations.empty()) root["animations"] = std::move(animations);

  root["accessors"] = std::move(b.accessors());
  root["bufferViews"] = std::move(b.views());
  while (b.bin().size() % 4 != 0) b.bin().push_back('\0');
  root["buffers"] = Json::array({Json{{"byteLength", b.bin().size()}}});

  std::string json = root.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  std::string out;
  out.reserve(12 + 8 + json.size() + 8 + b.bin().size());
  append_u32(out, 0x46546C67u);  // "glTF"
  append_u32(out, 2u);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + b.bin().size()));
  append_u32(out, static_cast<std::uint32_t>(json.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out += json;
  append_u32(out, static_cast<std::uint32_t>(b.bin().size()));
  append_u32(out, 0x004E4942u);  // "BIN\0"
  out += b.bin();
  return out;
}

bool write_glb(const std::string& path, const Document& document) {
  std::string bytes;
  try {
    bytes = to_glb(document);
  } catch (const std::invalid_argument& e) {
    std::cerr << "make_assets: " << path << ": " << e.what() << "\n";
    return false;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::cerr << "make_assets: cannot write " << path << "\n";
    return false;
  }
  return true;
}

}  // namespace gltf
