#include "sim/scene/scene.hpp"

#include "core/rotation.hpp"

namespace radar4d::sim {

Eigen::Affine3d Transform::matrix() const {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(position_m);
  m.rotate(rotation_from_rpy(rpy_deg.unaryExpr([](double d) { return deg_to_rad(d); })));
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
