#include "sim/geometry/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace radar4d::sim {
namespace {

constexpr size_t kBlockRays = 1024;
constexpr unsigned kPacket = 16;

// Embree reports errors through one callback; the first is kept and raised after the call.
struct ErrorSink {
  std::mutex mutex;
  std::string first;
  std::atomic<bool> failed{false};
};

void on_embree_error(void* user, RTCError code, const char* message) {
  auto* sink = static_cast<ErrorSink*>(user);
  std::lock_guard lock(sink->mutex);
  if (!sink->failed.exchange(true)) {
    sink->first = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
  }
}

}  // namespace

struct RayCaster::Impl {
  ErrorSink errors;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  RTCScene world = nullptr;  // all static meshes, instanced once
  bool world_dirty = false;
  bool top_dirty = true;
  unsigned world_instance = RTC_INVALID_GEOMETRY_ID;

  enum class Kind { kStatic, kDynamic };
  struct Object {
    Kind kind;
    unsigned geometry = 0;    // within `world` for static objects
    RTCScene scene = nullptr; // own scene for dynamic objects
    RTCGeometry mesh = nullptr;
    unsigned instance = 0;    // geometry id of its instance in `top`
    size_t vertex_count = 0;
    bool dirty = false;
  };
  std::vector<Object> objects;
  std::vector<std::uint32_t> static_object_by_geometry;  // world geomID → object id
  std::vector<std::uint32_t> object_by_instance;         // top geomID → object id (dynamic)
  std::string isa;

  void check() {
    if (errors.failed) {
      std::lock_guard lock(errors.mutex);
      throw std::runtime_error(errors.first);
    }
  }

  RTCGeometry make_mesh(std::span<const Eigen::Vector3f> vertices, std::span<const std::array<std::uint32_t, 3>> tris,
                        RTCBuildQuality quality) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree reads vertex buffers with 16-byte loads: one float of padding at the end.
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size() + 1));
    for (size_t i = 0; i < vertices.size(); ++i) {
      v[3 * i] = vertices[i].x();
      v[3 * i + 1] = vertices[i].y();
      v[3 * i + 2] = vertices[i].z();
    }
    v[3 * vertices.size()] = v[3 * vertices.size() + 1] = v[3 * vertices.size() + 2] = 0.0f;
    auto* t = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), tris.size()));
    for (size_t i = 0; i < tris.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        if (tris[i][k] >= vertices.size()) throw std::invalid_argument("triangle index out of range");
        t[3 * i + k] = tris[i][k];
      }
    }
    rtcSetGeometryBuildQuality(geometry, quality);
    rtcCommitGeometry(geometry);
    return geometry;
  }

  unsigned add_instance(RTCScene child) {
    RTCGeometry instance = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, child);
    const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
    rtcCommitGeometry(instance);
    const unsigned id = rtcAttachGeometry(top, instance);
    rtcReleaseGeometry(instance);
    top_dirty = true;
    return id;
  }
};

RayCaster::RayCaster(const RayCasterOptions& options) : impl_(std::make_unique<Impl>()) {
  std::string config;
  if (options.threads > 0) config += "threads=" + std::to_string(options.threads);
  if (!options.isa.empty()) config += (config.empty() ? "" : ",") + std::string("isa=") + options.isa;
  impl_->device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (impl_->device == nullptr) {
    throw std::runtime_error("cannot create an Embree device with config '" + config + "'");
  }
  rtcSetDeviceErrorFunction(impl_->device, on_embree_error, &impl_->errors);
  impl_->isa = options.isa.empty() ? "default" : options.isa;
  impl_->top = rtcNewScene(impl_->device);
  impl_->world = rtcNewScene(impl_->device);
  impl_->world_instance = impl_->add_instance(impl_->world);
  impl_->check();
}

RayCaster::~RayCaster() {
  for (auto& object : impl_->objects) {
    if (object.kind == Impl::Kind::kDynamic) rtcReleaseScene(object.scene);
  }
  rtcReleaseScene(impl_->world);
  rtcReleaseScene(impl_->top);
  rtcReleaseDevice(impl_->device);
}

std::uint32_t RayCaster::add_static(const TriangleMesh& mesh) {
  RTCGeometry geometry = impl_->make_mesh(mesh.vertices_m, mesh.triangles, RTC_BUILD_QUALITY_MEDIUM);
  const unsigned id = rtcAttachGeometry(impl_->world, geometry);
  rtcReleaseGeometry(geometry);
  const auto object = static_cast<std::uint32_t>(impl_->objects.size());
  impl_->objects.push_back({Impl::Kind::kStatic, id, nullptr, nullptr, impl_->world_instance, mesh.vertices_m.size(), false});
  if (impl_->static_object_by_geometry.size() <= id) impl_->static_object_by_geometry.resize(id + 1, RayHit::kNoObject);
  impl_->static_object_by_geometry[id] = object;
  impl_->world_dirty = true;
  impl_->top_dirty = true;
  impl_->check();
  return object;
}

std::uint32_t RayCaster::add_dynamic(std::span<const Eigen::Vector3f> vertices_m,
                                     std::span<const std::array<std::uint32_t, 3>> triangles) {
  RTCScene scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
  // Refit on update: a person keeps its topology, and refitting costs a third of a rebuild.
  RTCGeometry geometry = impl_->make_mesh(vertices_m, triangles, RTC_BUILD_QUALITY_REFIT);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);  // the scene holds it
  const unsigned instance = impl_->add_instance(scene);
  const auto object = static_cast<std::uint32_t>(impl_->objects.size());
  impl_->objects.push_back({Impl::Kind::kDynamic, 0, scene, geometry, instance, vertices_m.size(), true});
  if (impl_->object_by_instance.size() <= instance) impl_->object_by_instance.resize(instance + 1, RayHit::kNoObject);
  impl_->object_by_instance[instance] = object;
  impl_->check();
  return object;
}

void RayCaster::update_vertices(std::uint32_t object_id, std::span<const Eigen::Vector3f> vertices_m) {
  auto& object = impl_->objects.at(object_id);
  if (object.kind != Impl::Kind::kDynamic) throw std::logic_error("update_vertices on a static object");
  if (vertices_m.size() != object.vertex_count) throw std::logic_error("update_vertices: vertex count changed");
  auto* v = static_cast<float*>(rtcGetGeometryBufferData(object.mesh, RTC_BUFFER_TYPE_VERTEX, 0));
  for (size_t i = 0; i < vertices_m.size(); ++i) {
    v[3 * i] = vertices_m[i].x();
    v[3 * i + 1] = vertices_m[i].y();
    v[3 * i + 2] = vertices_m[i].z();
  }
  rtcUpdateGeometryBuffer(object.mesh, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(object.mesh);
  object.dirty = true;
}

void RayCaster::commit() {
  if (impl_->world_dirty) {
    rtcCommitScene(impl_->world);
    impl_->world_dirty = false;
    impl_->top_dirty = true;
  }
  for (auto& object : impl_->objects) {
    if (object.kind == Impl::Kind::kDynamic && object.dirty) {
      rtcCommitScene(object.scene);
      object.dirty = false;
      impl_->top_dirty = true;
    }
  }
  if (impl_->top_dirty) {
    // The instances' bounds changed with their scenes: re-commit them, then the top level.
    for (auto& object : impl_->objects) {
      if (object.kind == Impl::Kind::kDynamic) rtcCommitGeometry(rtcGetGeometry(impl_->top, object.instance));
    }
    rtcCommitGeometry(rtcGetGeometry(impl_->top, impl_->world_instance));
    rtcCommitScene(impl_->top);
    impl_->top_dirty = false;
  }
  impl_->check();
}

void RayCaster::intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
  if (rays.size() != hits.size()) throw std::invalid_argument("intersect: rays and hits differ in size");
  if (impl_->top_dirty || impl_->world_dirty) throw std::logic_error("intersect before commit");
  const size_t blocks = (rays.size() + kBlockRays - 1) / kBlockRays;
  RTCScene top = impl_->top;
  const Impl& impl = *impl_;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, blocks, 1),
      [&](const tbb::blocked_range<size_t>& range) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        alignas(64) RTCRayHit16 packet;
        alignas(64) int valid[kPacket];
        for (size_t block = range.begin(); block != range.end(); ++block) {
          const size_t end = std::min(rays.size(), (block + 1) * kBlockRays);
          for (size_t first = block * kBlockRays; first < end; first += kPacket) {
            for (unsigned lane = 0; lane < kPacket; ++lane) {
              const size_t index = first + lane;
              const bool active = index < end;
              valid[lane] = active ? -1 : 0;
              const Ray& ray = rays[active ? index : first];
              packet.ray.org_x[lane] = ray.origin_m.x();
              packet.ray.org_y[lane] = ray.origin_m.y();
              packet.ray.org_z[lane] = ray.origin_m.z();
              packet.ray.dir_x[lane] = ray.direction.x();
              packet.ray.dir_y[lane] = ray.direction.y();
              packet.ray.dir_z[lane] = ray.direction.z();
              packet.ray.tnear[lane] = ray.t_min_m;
              packet.ray.tfar[lane] = ray.t_max_m;
              packet.ray.time[lane] = 0.0f;
              packet.ray.mask[lane] = 0xFFFFFFFFu;  // Debian's Embree has ray masks on
              packet.ray.id[lane] = static_cast<unsigned>(lane);
              packet.ray.flags[lane] = 0;
              packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
              packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, top, &context, &packet);
            for (unsigned lane = 0; lane < kPacket && first + lane < end; ++lane) {
              RayHit& out = hits[first + lane];
              const unsigned geometry = packet.hit.geomID[lane];
              if (geometry == RTC_INVALID_GEOMETRY_ID) {
                out = RayHit{};
                continue;
              }
              const unsigned instance = packet.hit.instID[0][lane];
              out.object = instance == impl.world_instance ? impl.static_object_by_geometry[geometry]
                                                           : impl.object_by_instance[instance];
              out.t_m = packet.ray.tfar[lane];
              out.triangle = packet.hit.primID[lane];
              out.normal = Eigen::Vector3f(packet.hit.Ng_x[lane], packet.hit.Ng_y[lane], packet.hit.Ng_z[lane]).normalized();
              out.u = packet.hit.u[lane];
              out.v = packet.hit.v[lane];
            }
          }
        }
      },
      tbb::simple_partitioner());
}

size_t RayCaster::object_count() const { return impl_->objects.size(); }

std::string RayCaster::description() const {
  return "Embree " + std::to_string(rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_VERSION_MAJOR)) + "." +
         std::to_string(rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_VERSION_MINOR)) + "." +
         std::to_string(rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_VERSION_PATCH)) + " (isa " + impl_->isa + ")";
}

}  // namespace radar4d::sim
