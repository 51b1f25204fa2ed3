// The "gravity" effect: m g on every free particle. Off in the paper scene
// (negligible at 5 MPa); a scene may list it.
#pragma once

#include "core/effect.hpp"

namespace gouge {

struct GravityParams {
  Vec3 acceleration{0, -9.81, 0}; ///< m/s^2
};

class Gravity final : public Effect {
public:
  explicit Gravity(GravityParams p) : params_(p) {}
  std::string_view name() const override { return "gravity"; }
  unsigned hooks() const override { return kForces; }
  void add_forces(Scene& scene) override {
    auto& P = scene.particles;
    for (std::size_t p = 0; p < P.size(); ++p)
      P.force[p] += P.mass[p] * params_.acceleration;
  }

private:
  GravityParams params_;
};

} // namespace gouge
