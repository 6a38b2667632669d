#include "sim/scene/scene.hpp"

#include "core/rotation.hpp"

namespace radar4d::sim {

Eigen::Isometry3d Transform::isometry() const {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translate(position_m);
  m.rotate(rotation_from_rpy(rpy_deg.unaryExpr([](double d) { return deg_to_rad(d); })));
  return m;
}

Eigen::Affine3d Transform::matrix() const {
  Eigen::Affine3d m(isometry().matrix());
  m.scale(scale);
  return m;
}

const char* to_string(ParticleType type) {
  switch (type) {
    case ParticleType::kDust: return "dust";
    case ParticleType::kMist: return "mist";
    case ParticleType::kSmoke: return "smoke";
    case ParticleType::kSpray: return "spray";
    case ParticleType::kRain: return "rain";
  }
  return "dust";
}

const char* to_string(PersonKind kind) { return kind == PersonKind::kDummy ? "dummy" : "person"; }

}  // namespace radar4d::sim
