// The ground-truth label camera: a pinhole camera whose rays are cast through the posed world.
// A pixel takes the id of a person whose visible surface covers any part of it (radar-model.md,
// Labels): the coverage rule.
//
// Why coverage, not the pixel centre: it is how a human annotator marks a thermal mask (a pixel
// the body touches belongs to the body), and it puts every visible point of a person, every
// visible vertex of its mesh included, on a pixel with its id. One ray per pixel centre drops
// the silhouette pixels whose centre just misses the body: ~14 % of the visible vertices.
//
// Coverage is measured by supersampling, deterministically (no jitter):
//  1. one ray through every pixel centre;
//  2. in the image box of each person (the 8 corners of World::person_box projected, grown by
//     1 px, clipped to the image; the whole image when a corner is behind or within 1 mm of the
//     camera plane, nothing when the box is wholly behind it), an N×N grid of sub-pixel rays at
//     offsets (k + 0.5)/N − 0.5 px about the centre. Each ray whose first hit is a person votes
//     for its id, the centre ray too; rays ending on the static world or nowhere do not vote.
//     The pixel takes the id with most votes, the lower id on a tie, background with none;
//  3. the background pixels of those boxes next to a person pixel (8-neighbours), where a
//     sliver of the body may lie between the outermost N×N samples and the pixel border, are
//     sampled again on a finer M×M grid, whose votes decide the same way.
// Outside every box the centre ray decides (a person cannot be seen there, so it is 0). So a
// pixel is labelled when the person covers one of its samples: to 1/(2M) px along the
// silhouette (1/32 px by default), 1/(2N) px elsewhere. The image holds no label outside the
// bounding box of a person's projected mesh, as every sample lies inside its own pixel.
//
// The static world occludes people; particles are not geometry, so they never occlude
// (a person hidden by spray is still a person).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/calibration.hpp"
#include "core/label_image.hpp"
#include "sim/geometry/ray_caster.hpp"
#include "sim/world/world.hpp"

namespace radar4d::sim {

struct LabelCameraOptions {
  // N: the N×N grid of sub-pixel rays of every pixel in a person's image box, in [1, 64].
  int supersampling = 4;
  // M: the finer M×M grid of the background pixels on the silhouette's outer rim, in [1, 64];
  // 0 (or M ≤ N) leaves the rim at N×N. supersampling = 1, edge_supersampling = 0 is the
  // pixel-centre rule.
  int edge_supersampling = 16;
  // When not empty, only these pixels (row-major indices) are labelled, each exactly as in the
  // full image; all others stay 0. Their 8-neighbours are cast too, as the rim rule needs them.
  // For consumers that sample the image (the Dataset4d mask reads 16,384 of its 327,680 pixels).
  std::vector<std::uint32_t> only_pixels;
};

// The world-frame ray through continuous pixel coordinates (u, v), pixel centres at integers:
// in the optical frame (z forward, x right, y down) its direction is ((u − cx)/fx, (v − cy)/fy,
// 1), normalized so t is metres.
Ray pixel_ray(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_optical, double u_px,
              double v_px);

// The world-frame ray through the centre of pixel (u, v).
Ray pixel_centre_ray(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_optical, int u_px,
                     int v_px);

// The ray through sub-sample (i, j) (column, row, each in [0, n)) of pixel (u, v): at
// u + (i + 0.5)/n − 0.5, v + (j + 0.5)/n − 0.5.
Ray pixel_subsample_ray(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_optical, int u_px,
                        int v_px, int i, int j, int n);

// The person-id image (instance ids, 0 background) of `camera` on a body at `world_from_body`,
// at the camera's resolution, for the world as last posed, by the coverage rule above. Rays are
// cast in parallel and written by index, so the image does not depend on the thread count.
LabelImage render_person_labels(const World& world, const CameraCalibration& camera,
                                const Eigen::Isometry3d& world_from_body, const LabelCameraOptions& options = {});

}  // namespace radar4d::sim
