#include "sim/camera/label_camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/radar_point.hpp"
#include "sim/camera/ray_batches.hpp"

namespace radar4d::sim {
namespace {

// Rays start just off the lens so a surface touching the camera still occludes.
constexpr float kNearClip_m = 1e-3f;
constexpr int kMaxGrid = 64;

// The person id a ray's first hit votes for; 0 for the static world or no hit.
std::uint16_t person_id_of(const World& world, const RayHit& hit) {
  if (!hit.hit()) return 0;
  const SurfacePoint surface = world.surface(hit);
  return surface.label == static_cast<std::uint16_t>(PointLabel::kPerson) ? surface.instance : 0;
}

// Person-id votes of one pixel: the id with most votes wins, the lower id on a tie; no votes
// (every ray on the static world or nowhere) leaves background.
class VoteTally {
 public:
  void vote(std::uint16_t id) {
    if (id == 0) return;
    for (size_t i = 0; i < distinct_; ++i) {
      if (entry(i).first == id) {
        ++entry(i).second;
        return;
      }
    }
    if (distinct_ < inline_.size()) {
      inline_[distinct_] = {id, 1};
    } else {
      overflow_.emplace_back(id, 1);
    }
    ++distinct_;
  }
  std::uint16_t winner() const {
    std::uint16_t best = 0;
    std::uint32_t best_votes = 0;
    for (size_t i = 0; i < distinct_; ++i) {
      const auto [id, votes] = entry(i);
      if (votes > best_votes || (votes == best_votes && id < best)) {
        best = id;
        best_votes = votes;
      }
    }
    return best;
  }

 private:
  using Entry = std::pair<std::uint16_t, std::uint32_t>;
  Entry& entry(size_t i) { return i < inline_.size() ? inline_[i] : overflow_[i - inline_.size()]; }
  const Entry& entry(size_t i) const { return i < inline_.size() ? inline_[i] : overflow_[i - inline_.size()]; }
  // One or two people per pixel in practice; more spill to the heap.
  std::array<Entry, 4> inline_{};
  std::vector<Entry> overflow_;
  size_t distinct_ = 0;
};

struct PixelRect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive
};

// The pixels a person in `box` can cover: the box projected (its 8 corners), grown by 1 px and
// clipped to the image. A box with a corner behind or too near the camera plane gives the whole
// image, one wholly behind it nothing (the camera's rays only reach points in front), as does
// one that projects outside the image.
std::optional<PixelRect> person_pixel_rect(const WorldBox& box, const Eigen::Isometry3d& optical_from_world,
                                           const PinholeIntrinsics& k) {
  double min_u = std::numeric_limits<double>::infinity(), max_u = -min_u, min_v = min_u, max_v = -min_u;
  bool any_in_front = false, any_near = false;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? box.max_m.x() : box.min_m.x(), (c & 2) ? box.max_m.y() : box.min_m.y(),
                                 (c & 4) ? box.max_m.z() : box.min_m.z());
    const Eigen::Vector3d p = optical_from_world * corner;
    any_in_front = any_in_front || p.z() > 0;
    if (!(p.z() >= kNearClip_m)) {
      any_near = true;
      continue;
    }
    const double u = k.cx_px + k.fx_px * p.x() / p.z(), v = k.cy_px + k.fy_px * p.y() / p.z();
    min_u = std::min(min_u, u);
    max_u = std::max(max_u, u);
    min_v = std::min(min_v, v);
    max_v = std::max(max_v, v);
  }
  if (!any_in_front) return std::nullopt;
  if (any_near) return PixelRect{0, 0, k.width_px - 1, k.height_px - 1};
  // Pixel u spans [u − 0.5, u + 0.5], so the box's pixels are round(min)..round(max); then ±1 px.
  // Clamped before the conversion: a corner near the camera plane projects very far out.
  const auto pixel = [](double x, int size) {
    return static_cast<int>(std::floor(std::clamp(x + 0.5, -2.0, size + 2.0)));
  };
  const PixelRect rect{std::max(0, pixel(min_u, k.width_px) - 1), std::max(0, pixel(min_v, k.height_px) - 1),
                       std::min(k.width_px - 1, pixel(max_u, k.width_px) + 1),
                       std::min(k.height_px - 1, pixel(max_v, k.height_px) + 1)};
  if (rect.u0 > rect.u1 || rect.v0 > rect.v1) return std::nullopt;
  return rect;
}

void check_grid(int n, const char* what) {
  if (n < 1 || n > kMaxGrid) {
    throw std::logic_error(std::string("label camera ") + what + " must lie in [1, " + std::to_string(kMaxGrid) +
                           "], got " + std::to_string(n));
  }
}

}  // namespace

Ray pixel_ray(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_optical, double u_px,
              double v_px) {
  const Eigen::Vector3d direction_optical((u_px - intrinsics.cx_px) / intrinsics.fx_px,
                                          (v_px - intrinsics.cy_px) / intrinsics.fy_px, 1.0);
  const Eigen::Vector3d direction_world = (world_from_optical.linear() * direction_optical).normalized();
  return Ray{world_from_optical.translation().cast<float>(), direction_world.cast<float>(), kNearClip_m,
             std::numeric_limits<float>::infinity()};
}

Ray pixel_centre_ray(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_optical, int u_px,
                     int v_px) {
  return pixel_ray(intrinsics, world_from_optical, u_px, v_px);
}

Ray pixel_subsample_ray(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_optical, int u_px,
                        int v_px, int i, int j, int n) {
  const auto offset = [n](int s) { return (s + 0.5) / n - 0.5; };
  return pixel_ray(intrinsics, world_from_optical, u_px + offset(i), v_px + offset(j));
}

LabelImage render_person_labels(const World& world, const CameraCalibration& camera,
                                const Eigen::Isometry3d& world_from_body, const LabelCameraOptions& options) {
  const PinholeIntrinsics& k = camera.intrinsics;
  if (k.width_px <= 0 || k.height_px <= 0 || !(k.fx_px > 0) || !(k.fy_px > 0)) {
    throw std::logic_error("label camera needs a positive resolution and focal length, got " +
                           std::to_string(k.width_px) + "x" + std::to_string(k.height_px) + " px, fx " +
                           std::to_string(k.fx_px) + ", fy " + std::to_string(k.fy_px));
  }
  const int n = options.supersampling;
  const int m = options.edge_supersampling;
  check_grid(n, "supersampling");
  if (m != 0) check_grid(m, "edge_supersampling");
  const Eigen::Isometry3d world_from_optical = world_from_body * camera.body_from_optical();
  LabelImage labels(k.width_px, k.height_px);
  const size_t width = static_cast<size_t>(k.width_px);
  const size_t pixel_count = labels.ids.size();
  const auto u_of = [width](size_t pixel) { return static_cast<int>(pixel % width); };
  const auto v_of = [width](size_t pixel) { return static_cast<int>(pixel / width); };
  RayBatches batches;

  // The pixels cast: all, or the requested ones and their 8-neighbours (whose labels the rim
  // rule of a requested pixel reads), in pixel order.
  std::vector<std::uint8_t> wanted;  // empty: every pixel
  std::vector<std::uint32_t> cast_pixels;
  if (!options.only_pixels.empty()) {
    wanted.assign(pixel_count, 0);
    std::vector<std::uint8_t> cast(pixel_count, 0);
    const int w = k.width_px, h = k.height_px;
    for (const std::uint32_t pixel : options.only_pixels) {
      if (pixel >= pixel_count) throw std::logic_error("render_person_labels: only_pixels holds a pixel outside the image");
      wanted[pixel] = 1;
      const int u = u_of(pixel), v = v_of(pixel);
      for (int vv = std::max(0, v - 1); vv <= std::min(h - 1, v + 1); ++vv) {
        for (int uu = std::max(0, u - 1); uu <= std::min(w - 1, u + 1); ++uu) cast[static_cast<size_t>(vv) * width + uu] = 1;
      }
    }
    for (size_t i = 0; i < pixel_count; ++i) {
      if (cast[i]) cast_pixels.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const bool subset = !wanted.empty();

  // One ray through every pixel centre (of the cast pixels).
  batches.cast(
      world, subset ? cast_pixels.size() : pixel_count, 1,
      [&](size_t item, size_t) {
        const size_t pixel = subset ? cast_pixels[item] : item;
        return pixel_centre_ray(k, world_from_optical, u_of(pixel), v_of(pixel));
      },
      [&](size_t item, std::span<const Ray>, std::span<const RayHit> hit) {
        labels.ids[subset ? cast_pixels[item] : item] = person_id_of(world, hit[0]);
      });

  // The (cast) pixels of some person's box, in pixel order.
  std::vector<std::uint8_t> near_person(pixel_count, 0);
  const Eigen::Isometry3d optical_from_world = world_from_optical.inverse();
  for (size_t person = 0; person < world.person_count(); ++person) {
    const auto rect = person_pixel_rect(world.person_box(person), optical_from_world, k);
    if (!rect) continue;
    for (int v = rect->v0; v <= rect->v1; ++v) {
      const auto row = near_person.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(v) * width);
      std::fill(row + rect->u0, row + rect->u1 + 1, std::uint8_t{1});
    }
  }
  std::vector<std::uint32_t> pixels;
  if (subset) {
    for (const std::uint32_t i : cast_pixels) {
      if (near_person[i]) pixels.push_back(i);
    }
  } else {
    for (size_t i = 0; i < pixel_count; ++i) {
      if (near_person[i]) pixels.push_back(static_cast<std::uint32_t>(i));
    }
  }

  // N×N sub-pixel rays for each, a vote per person hit; the centre ray (the pixel's id so far)
  // votes too.
  const size_t grid = static_cast<size_t>(n) * static_cast<size_t>(n);
  batches.cast(
      world, pixels.size(), grid,
      [&](size_t item, size_t sub) {
        const std::uint32_t pixel = pixels[item];
        return pixel_subsample_ray(k, world_from_optical, u_of(pixel), v_of(pixel), static_cast<int>(sub) % n,
                                   static_cast<int>(sub) / n, n);
      },
      [&](size_t item, std::span<const Ray>, std::span<const RayHit> sub_hits) {
        const std::uint32_t pixel = pixels[item];
        VoteTally tally;
        tally.vote(labels.ids[pixel]);
        for (const RayHit& hit : sub_hits) tally.vote(person_id_of(world, hit));
        labels.ids[pixel] = tally.winner();
      });
  // The neighbours were cast for the rim rule only: what is not asked for stays 0.
  const auto clear_unwanted = [&] {
    if (!subset) return;
    for (const std::uint32_t i : cast_pixels) {
      if (!wanted[i]) labels.ids[i] = 0;
    }
  };
  if (m <= n) {
    clear_unwanted();
    return labels;
  }

  // The silhouette's outer rim: a background pixel next to a person pixel (8-neighbours) may
  // hold a sliver of the person between its outermost N×N sample and its border. These are
  // sampled again on the M×M grid, whose votes alone decide (the N×N ones were all background).
  std::vector<std::uint32_t> rim;
  const int w = k.width_px, h = k.height_px;
  for (const std::uint32_t pixel : pixels) {
    if (labels.ids[pixel] != 0 || (subset && !wanted[pixel])) continue;
    const int u = u_of(pixel), v = v_of(pixel);
    bool next_to_person = false;
    for (int vv = std::max(0, v - 1); vv <= std::min(h - 1, v + 1) && !next_to_person; ++vv) {
      for (int uu = std::max(0, u - 1); uu <= std::min(w - 1, u + 1) && !next_to_person; ++uu) {
        next_to_person = labels.at(uu, vv) != 0;
      }
    }
    if (next_to_person) rim.push_back(pixel);
  }
  const size_t fine_grid = static_cast<size_t>(m) * static_cast<size_t>(m);
  batches.cast(
      world, rim.size(), fine_grid,
      [&](size_t item, size_t sub) {
        const std::uint32_t pixel = rim[item];
        return pixel_subsample_ray(k, world_from_optical, u_of(pixel), v_of(pixel), static_cast<int>(sub) % m,
                                   static_cast<int>(sub) / m, m);
      },
      [&](size_t item, std::span<const Ray>, std::span<const RayHit> sub_hits) {
        VoteTally tally;
        for (const RayHit& hit : sub_hits) tally.vote(person_id_of(world, hit));
        labels.ids[rim[item]] = tally.winner();
      });
  clear_unwanted();
  return labels;
}

}  // namespace radar4d::sim
