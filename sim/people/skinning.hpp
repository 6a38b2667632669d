// Playback of an AnimatedMesh: the motion an action names (a skeletal clip, a run of MD2
// keyframes, or the rest pose), evaluated at a clip time into vertex positions, and vertex
// velocities as the central difference of positions at t ± 0.5 ms. Linear-blend skinning:
// p = Σ wᵢ · global(nodeᵢ, t) · offsetᵢ · p_rest, then the file's axes turned into REP 103.
// Clips loop; positions interpolate linearly between keys (slerp for rotations).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/geometry/animated_mesh.hpp"

namespace radar4d::sim {

struct Motion {
  enum class Kind { kRest, kSkeletal, kKeyframes };
  Kind kind = Kind::kRest;
  int index = 0;            // into AnimatedMesh::clips or ::keyframe_clips
  double duration_s = 0.0;  // one loop; 0 for a pose that does not move
  std::string name;
};

class Skinner {
 public:
  // Half the central-difference step: velocities use positions at t ± this.
  static constexpr double kVelocityHalfStep_s = 0.5e-3;

  // mesh must outlive the skinner. keyframe_rate_hz plays MD2 frames (Quake 2 used 10 Hz).
  explicit Skinner(const AnimatedMesh& mesh, double keyframe_rate_hz = 10.0);

  // The motion an action names: a clip of that exact name; else an alias (lie ↔ lie_supine,
  // crouch → crstnd as MD2 figures name it); else, for "stand" only, the rest pose.
  std::optional<Motion> find_motion(const std::string& action) const;
  // Every clip name, for messages.
  std::vector<std::string> motion_names() const;

  // Node-local transforms (parent_from_node) of a motion at clip time t_s (looping).
  std::vector<Eigen::Affine3f> node_locals(const Motion& motion, double t_s) const;
  const std::vector<Eigen::Affine3f>& rest_locals() const { return rest_locals_; }
  // Skins the mesh with the given node-local transforms; positions in the model frame.
  void skin(std::span<const Eigen::Affine3f> node_locals, std::span<Eigen::Vector3f> positions) const;

  // Positions of every vertex at clip time t_s (model frame, REP 103 axes, metres).
  void pose(const Motion& motion, double t_s, std::span<Eigen::Vector3f> positions) const;
  // Positions and their time derivatives (m/s of clip time).
  void pose_with_velocity(const Motion& motion, double t_s, std::span<Eigen::Vector3f> positions,
                          std::span<Eigen::Vector3f> velocities_mps) const;

  size_t vertex_count() const { return mesh_.mesh.vertices_m.size(); }
  const AnimatedMesh& mesh() const { return mesh_; }

 private:
  double loop_time(const Motion& motion, double t_s) const;
  void keyframe_pose(const Motion& motion, double t_s, std::span<Eigen::Vector3f> positions) const;

  // A node's rest transform split into the parts a channel may replace.
  struct RestParts {
    Eigen::Vector3f translation;
    Eigen::Quaternionf rotation;
    Eigen::Vector3f scale;
  };

  const AnimatedMesh& mesh_;
  double keyframe_rate_hz_;
  std::vector<Eigen::Affine3f> rest_locals_;
  std::vector<RestParts> rest_parts_;  // decomposed once: the decomposition is an SVD
};

}  // namespace radar4d::sim
