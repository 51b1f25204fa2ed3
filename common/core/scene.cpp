#include "core/scene.hpp"

namespace gouge {

void Particles::resize(std::size_t n) {
  id.resize(n);
  radius.resize(n);
  mass.resize(n);
  inertia.resize(n);
  position.resize(n, Vec3::Zero());
  velocity.resize(n, Vec3::Zero());
  angular_velocity.resize(n, Vec3::Zero());
  orientation.resize(n, Quat::Identity());
  rotation.resize(n, Vec3::Zero());
  group.resize(n, 0);
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
}

} // namespace gouge
