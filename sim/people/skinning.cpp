#include "sim/people/skinning.hpp"

#include <algorithm>
#include <cmath>

namespace radar4d::sim {
namespace {

// Index k of the key segment [times[k], times[k+1]] holding t and the fraction along it;
// clamps before the first and after the last key.
std::pair<size_t, float> segment(const std::vector<double>& times, double t) {
  if (times.size() < 2 || t <= times.front()) return {0, 0.0f};
  if (t >= times.back()) return {times.size() - 1, 0.0f};
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  const size_t k = static_cast<size_t>(upper - times.begin()) - 1;
  const double span = times[k + 1] - times[k];
  return {k, span > 0 ? static_cast<float>((t - times[k]) / span) : 0.0f};
}

Eigen::Vector3f lerp_keys(const std::vector<double>& times, const std::vector<Eigen::Vector3f>& values, double t) {
  const auto [k, f] = segment(times, t);
  if (f == 0.0f) return values[k];
  return (1.0f - f) * values[k] + f * values[k + 1];
}

Eigen::Quaternionf slerp_keys(const std::vector<double>& times, const std::vector<Eigen::Quaternionf>& values,
                              double t) {
  const auto [k, f] = segment(times, t);
  if (f == 0.0f) return values[k];
  return values[k].slerp(f, values[k + 1]).normalized();
}

Eigen::Affine3f compose(const Eigen::Vector3f& t, const Eigen::Quaternionf& r, const Eigen::Vector3f& s) {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.translate(t);
  m.rotate(r);
  m.scale(s);
  return m;
}

}  // namespace

Skinner::Skinner(const AnimatedMesh& mesh, double keyframe_rate_hz) : mesh_(mesh), keyframe_rate_hz_(keyframe_rate_hz) {
  rest_locals_.reserve(mesh.nodes.size());
  rest_parts_.reserve(mesh.nodes.size());
  for (const SkeletonNode& node : mesh.nodes) {
    rest_locals_.push_back(node.rest_local);
    Eigen::Matrix3f rotation, scaling;
    node.rest_local.computeRotationScaling(&rotation, &scaling);
    rest_parts_.push_back({node.rest_local.translation(), Eigen::Quaternionf(rotation).normalized(), scaling.diagonal()});
  }
}

std::optional<Motion> Skinner::find_motion(const std::string& action) const {
  auto exact = [&](const std::string& name) -> std::optional<Motion> {
    for (size_t i = 0; i < mesh_.clips.size(); ++i) {
      if (mesh_.clips[i].name == name) return Motion{Motion::Kind::kSkeletal, static_cast<int>(i), mesh_.clips[i].duration_s, name};
    }
    for (size_t i = 0; i < mesh_.keyframe_clips.size(); ++i) {
      const KeyframeClip& clip = mesh_.keyframe_clips[i];
      if (clip.name == name) {
        const double duration = clip.frame_count > 1 ? clip.frame_count / keyframe_rate_hz_ : 0.0;
        return Motion{Motion::Kind::kKeyframes, static_cast<int>(i), duration, name};
      }
    }
    return std::nullopt;
  };
  if (auto found = exact(action)) return found;
  static const std::vector<std::pair<std::string, std::string>> aliases = {
      {"lie", "lie_supine"}, {"lie_supine", "lie"}, {"crouch", "crstnd"}};
  for (const auto& [from, to] : aliases) {
    if (action == from) {
      if (auto found = exact(to)) return found;
    }
  }
  if (action == "stand") return Motion{Motion::Kind::kRest, 0, 0.0, "stand"};
  return std::nullopt;
}

std::vector<std::string> Skinner::motion_names() const {
  std::vector<std::string> names;
  for (const auto& clip : mesh_.clips) names.push_back(clip.name);
  for (const auto& clip : mesh_.keyframe_clips) names.push_back(clip.name);
  return names;
}

double Skinner::loop_time(const Motion& motion, double t_s) const {
  if (!(motion.duration_s > 0)) return 0.0;
  const double t = std::fmod(t_s, motion.duration_s);
  return t < 0 ? t + motion.duration_s : t;
}

std::vector<Eigen::Affine3f> Skinner::node_locals(const Motion& motion, double t_s) const {
  std::vector<Eigen::Affine3f> locals = rest_locals_;
  if (motion.kind != Motion::Kind::kSkeletal) return locals;
  const SkeletalClip& clip = mesh_.clips[static_cast<size_t>(motion.index)];
  const double t = loop_time(motion, t_s);
  for (const NodeChannel& channel : clip.channels) {
    const RestParts& rest = rest_parts_[static_cast<size_t>(channel.node)];
    const Eigen::Vector3f translation =
        channel.positions.empty() ? rest.translation : lerp_keys(channel.position_times_s, channel.positions, t);
    const Eigen::Quaternionf rotation =
        channel.rotations.empty() ? rest.rotation : slerp_keys(channel.rotation_times_s, channel.rotations, t);
    const Eigen::Vector3f scale = channel.scales.empty() ? rest.scale : lerp_keys(channel.scale_times_s, channel.scales, t);
    locals[static_cast<size_t>(channel.node)] = compose(translation, rotation, scale);
  }
  return locals;
}

void Skinner::skin(std::span<const Eigen::Affine3f> node_locals, std::span<Eigen::Vector3f> positions) const {
  std::vector<Eigen::Affine3f> global(mesh_.nodes.size());
  for (size_t n = 0; n < mesh_.nodes.size(); ++n) {
    const int parent = mesh_.nodes[n].parent;
    global[n] = parent < 0 ? node_locals[n] : global[static_cast<size_t>(parent)] * node_locals[n];
  }
  std::vector<Eigen::Matrix<float, 3, 4>> skinning(mesh_.bindings.size());
  for (size_t b = 0; b < mesh_.bindings.size(); ++b) {
    const Binding& binding = mesh_.bindings[b];
    const Eigen::Affine3f m = global[static_cast<size_t>(binding.node)] * binding.offset;
    skinning[b] = mesh_.model_from_file * m.matrix().topRows<3>();
  }
  const auto& rest = mesh_.mesh.vertices_m;
  for (size_t v = 0; v < rest.size(); ++v) {
    const VertexInfluence& influence = mesh_.influences[v];
    const Eigen::Vector4f p(rest[v].x(), rest[v].y(), rest[v].z(), 1.0f);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (size_t k = 0; k < 4; ++k) {
      if (influence.weight[k] != 0.0f) sum += influence.weight[k] * (skinning[influence.binding[k]] * p);
    }
    positions[v] = sum;
  }
}

void Skinner::keyframe_pose(const Motion& motion, double t_s, std::span<Eigen::Vector3f> positions) const {
  const KeyframeClip& clip = mesh_.keyframe_clips[static_cast<size_t>(motion.index)];
  const double frame = loop_time(motion, t_s) * keyframe_rate_hz_;
  const int k = std::min(static_cast<int>(std::floor(frame)), clip.frame_count - 1);
  const auto f = static_cast<float>(frame - k);
  // The loop closes from the last frame back to the first.
  const auto& a = mesh_.keyframes[static_cast<size_t>(clip.first_frame + k)];
  const auto& b = mesh_.keyframes[static_cast<size_t>(clip.first_frame + (k + 1) % clip.frame_count)];
  for (size_t v = 0; v < a.size(); ++v) positions[v] = mesh_.model_from_file * ((1.0f - f) * a[v] + f * b[v]);
}

void Skinner::pose(const Motion& motion, double t_s, std::span<Eigen::Vector3f> positions) const {
  if (motion.kind == Motion::Kind::kKeyframes) {
    keyframe_pose(motion, t_s, positions);
    return;
  }
  const std::vector<Eigen::Affine3f> locals = node_locals(motion, t_s);
  skin(locals, positions);
}

void Skinner::pose_with_velocity(const Motion& motion, double t_s, std::span<Eigen::Vector3f> positions,
                                 std::span<Eigen::Vector3f> velocities_mps) const {
  pose(motion, t_s, positions);
  if (!(motion.duration_s > 0)) {
    std::fill(velocities_mps.begin(), velocities_mps.end(), Eigen::Vector3f::Zero());
    return;
  }
  std::vector<Eigen::Vector3f> before(positions.size()), after(positions.size());
  pose(motion, t_s - kVelocityHalfStep_s, before);
  pose(motion, t_s + kVelocityHalfStep_s, after);
  const auto scale = static_cast<float>(1.0 / (2.0 * kVelocityHalfStep_s));
  for (size_t v = 0; v < positions.size(); ++v) velocities_mps[v] = (after[v] - before[v]) * scale;
}

}  // namespace radar4d::sim
