// The "damping" effect: Cundall's local non-viscous damping,
// F_k ← F_k (1 − λ sgn(F_k v_k)) per component, on forces and torques of free particles.
#pragma once

#include "core/effect.hpp"

namespace gouge {

struct LocalDampingParams {
  double coefficient = 0.3; ///< λ, dimensionless in [0, 1)
};

class LocalDamping final : public Effect {
public:
  explicit LocalDamping(LocalDampingParams p) : params_(p) {}
  std::string_view name() const override { return "damping"; }
  unsigned hooks() const override { return kBeforeIntegration; }
  void before_integration(Scene& scene) override;

private:
  LocalDampingParams params_;
};

} // namespace gouge
