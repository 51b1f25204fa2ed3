// Boundary control of the top plate (the bottom plate is fixed):
// - "plate_servo": vertical velocity from the normal-stress error (σ_n from the plate force);
// - "plate_drive": constant velocity along x (drained shear);
// - "shear_stress_servo": x velocity from the shear-stress error (creep test at constant τ).
// The normal servo is proportional-integral on e = (σ − σ₀)/σ₀:
// v = clamp(gain · e + v_I, ±v_max), dv_I/dt = gain · e / integral_time (integral_time = 0:
// proportional only). The plate has no inertia, so the gain sets the time constant
// 1/b = H σ₀ / (M gain) of the layer's response (M/H the layer's normal stiffness per area).
// A proportional servo holds a layer that dilates at rate d only with the error e = d / gain
// (1-3% at paper scale while the pore pressure rises); the integral takes that velocity over,
// so the mean error goes to zero. Damping ratio sqrt(b · integral_time) / 2. The integral
// is held while the output is at its cap (no wind-up).
// The shear servo is proportional-integral on e = (τ₀ − τ)/τ₀:
// v = clamp(gain · e + v_I, ±v_max), dv_I/dt = gain · e / integral_time. While the layer
// carries τ₀ it creeps at the rate v_I settles to; once it cannot, e stays positive, v_I
// grows and the plate runs to the cap (a rupture). The proportional part damps the
// oscillation a pure dead load (integral only) would have on the layer's shear stiffness:
// with a = gain · G / (τ₀ H) (G/H the layer's shear stiffness per area, ~5e10 Pa/m here),
// the damping ratio is sqrt(a · integral_time) / 2, about 1 for the defaults, and the
// plate answers a stress error within ~1/a ≈ 1e-5 s.
#pragma once

#include "config/keys.hpp"
#include "core/effect.hpp"

namespace gouge {

/// σ_n the sample and fluid exert on the top plate (Pa, compression positive).
inline double top_plate_normal_stress(const Scene& s) {
  return s.plates[kTop].force.y() / s.cell.area();
}
/// τ the sample exerts on the top plate against its motion along +x (Pa).
inline double top_plate_shear_stress(const Scene& s) {
  return -s.plates[kTop].force.x() / s.cell.area();
}

struct NormalStressServoParams {
  double target_stress = 5e6; ///< Pa
  double gain = 0.5;          ///< m/s per unit relative error
  double max_velocity = 0.5;  ///< m/s
  double integral_time = 0;   ///< s; 0: proportional only
};

struct PlateServoParams { // [plate_servo]
  double gain = 0.5;
  double max_velocity = 0.5;
  double integral_time = 1e-4;
};

inline void declare_keys(Keys& k, PlateServoParams& p) {
  k.number("gain", p.gain, "m/s", Range::positive(),
           "top plate's vertical speed per unit relative stress error");
  k.number("max_velocity", p.max_velocity, "m/s", Range::positive(), "cap of that speed");
  // 1e-4 s: damping ratio 1.6 on the paper layer at gain 1 (stiffer or thinner layers and
  // higher gains: more damped).
  k.number("integral_time", p.integral_time, "s", Range::non_negative(),
           "integral part: each step the integral velocity grows by gain · error · dt / "
           "integral_time, which takes over the velocity a dilating layer needs; 0 = "
           "proportional only");
}

class NormalStressServo final : public Effect {
public:
  /// Restores the integral from scene.state["plate_servo"] when present.
  NormalStressServo(NormalStressServoParams p, const Scene& scene);
  std::string_view name() const override { return "plate_servo"; }
  unsigned hooks() const override { return kBeforeIntegration; }
  void before_integration(Scene& scene) override;
  void save_state(Scene& scene) const override;
  const NormalStressServoParams& params() const { return params_; }
  /// A new σ₀ (the drained injection holds σ_n − P on the contacts); the error keeps the
  /// constructor's σ₀ as its scale, so the servo's gain does not grow as σ₀ falls.
  void set_target(double pascal) { params_.target_stress = pascal; }

private:
  NormalStressServoParams params_;
  double error_scale_;           ///< Pa, the initial σ₀
  double integral_velocity_ = 0; ///< m/s, v_I
};

struct PlateDriveParams {
  double velocity = 0.02; ///< m/s of the top plate along x
};

class PlateDrive final : public Effect {
public:
  explicit PlateDrive(PlateDriveParams p) : params_(p) {}
  std::string_view name() const override { return "plate_drive"; }
  unsigned hooks() const override { return kBeforeIntegration; }
  void before_integration(Scene& scene) override {
    scene.plates[kTop].velocity.x() = params_.velocity;
  }

private:
  PlateDriveParams params_;
};

struct ShearStressControlParams {
  double target_stress = 0;    ///< Pa
  double gain = 2.0;           ///< m/s per unit relative error
  double integral_time = 6e-5; ///< s
  double max_velocity = 1.0;   ///< m/s
};

struct ShearStressServoParams { // [shear_stress_servo]
  double gain = 2.0;
  double integral_time = 6e-5;
  double max_velocity = 1.0;
};

inline void declare_keys(Keys& k, ShearStressServoParams& p) {
  k.number("gain", p.gain, "m/s", Range::positive(),
           "top plate's x speed per unit relative shear-stress error");
  k.number("integral_time", p.integral_time, "s", Range::positive(),
           "integral time of the PI servo");
  k.number("max_velocity", p.max_velocity, "m/s", Range::positive(),
           "cap: a rupture shows as the plate running to it");
}

class ShearStressServo final : public Effect {
public:
  /// Restores the integral from scene.state["shear_stress_servo"] when present.
  ShearStressServo(ShearStressControlParams p, const Scene& scene);
  std::string_view name() const override { return "shear_stress_servo"; }
  unsigned hooks() const override { return kBeforeIntegration; }
  void before_integration(Scene& scene) override;
  void save_state(Scene& scene) const override;
  void set_target(double pascal) { params_.target_stress = pascal; }
  double target() const { return params_.target_stress; }

private:
  ShearStressControlParams params_;
  double integral_velocity_ = 0; ///< m/s, v_I
};

} // namespace gouge
