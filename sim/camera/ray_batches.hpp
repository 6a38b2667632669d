// Batched ray casting for the cameras (label, color, thermal): work items of a fixed number of
// rays each, cast in bounded batches through the posed world.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "sim/geometry/ray_caster.hpp"
#include "sim/world/world.hpp"

namespace radar4d::sim {

// Casts rays for `items` work items of `rays_per_item` rays each, in batches of whole items of
// at most kBatchRays rays (at least one item): make_ray(item, r) gives ray r of an item, and
// consume(item, rays, hits) gets that item's rays and hits in ray order. Rays are made, cast
// and consumed in parallel, each written and read by index, and the batches follow from the
// counts alone, so the result does not depend on the thread count.
class RayBatches {
 public:
  static constexpr std::size_t kRayBlock = 1024;
  // Rays per batch given to the caster: enough to keep every thread busy, few enough that the
  // ray and hit buffers (~5 MB) stay warm instead of being faulted in afresh for every image
  // (page faults, not Embree, then dominated the cost), and bounded when a whole image is
  // supersampled.
  static constexpr std::size_t kBatchRays = std::size_t{1} << 16;

  template <class MakeRay, class Consume>
  void cast(const World& world, std::size_t items, std::size_t rays_per_item, MakeRay make_ray, Consume consume) {
    if (items == 0) return;
    const std::size_t batch_items = std::max<std::size_t>(1, kBatchRays / rays_per_item);
    const std::size_t capacity = std::min(items, batch_items) * rays_per_item;
    if (rays_.size() < capacity) {
      rays_.resize(capacity);
      hits_.resize(capacity);
    }
    for (std::size_t first = 0; first < items; first += batch_items) {
      const std::size_t count = std::min(batch_items, items - first);
      const std::size_t ray_count = count * rays_per_item;
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ray_count, kRayBlock),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t r = range.begin(); r != range.end(); ++r) {
                            rays_[r] = make_ray(first + r / rays_per_item, r % rays_per_item);
                          }
                        });
      world.caster().intersect(std::span<const Ray>(rays_.data(), ray_count),
                               std::span<RayHit>(hits_.data(), ray_count));
      const std::size_t item_block = std::max<std::size_t>(1, kRayBlock / rays_per_item);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, item_block),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                            consume(first + i, std::span<const Ray>(rays_.data() + i * rays_per_item, rays_per_item),
                                    std::span<const RayHit>(hits_.data() + i * rays_per_item, rays_per_item));
                          }
                        });
    }
  }

 private:
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
};

}  // namespace radar4d::sim
