// ringpatch/aggregate/rotation.hpp — the rotation of a rigid aggregate over an interval:
// Euler's equations (Perrine (2011) eq. (2.3)) for the inertial spin in body axes and the
// evolution of the principal axes (eq. (2.4)), integrated by an adaptive fifth-order Runge-Kutta
// (GSL gsl_odeiv2, Cash-Karp 4(5)); then Lambda is rotated by -Omega dt about z so that the body
// keeps its inertial orientation while the patch frame turns under it (§2.3.3: a torque-free
// aggregate precesses clockwise seen from +z in the patch).
#pragma once

#include <memory>

#include "ringpatch/aggregate/rigid_body.hpp"

namespace ringpatch::aggregate {

class RotationIntegrator {
 public:
  // `tolerance`: absolute and relative error per interval of the rotation angle (rad) and of the
  // entries of Lambda (the state is scaled so that both are dimensionless).
  explicit RotationIntegrator(double tolerance = 1e-10);
  ~RotationIntegrator();
  RotationIntegrator(const RotationIntegrator&) = delete;
  RotationIntegrator& operator=(const RotationIntegrator&) = delete;

  // Advances the spin and orientation of `body` over `duration` seconds under a torque constant
  // in space (= patch) axes at the start of the interval, then turns Lambda by -frame_rate *
  // duration about z. Lambda is re-orthonormalised at the end (a rotation stays a rotation).
  void advance(RigidBody& body, double duration, const Vec3& torque, double frame_rate);

  double tolerance() const { return tolerance_; }
  // Right-hand sides evaluated so far (the integrator's work, for benchmarks).
  std::uint64_t evaluations() const { return evaluations_; }

 private:
  struct Gsl;
  double tolerance_;
  std::unique_ptr<Gsl> gsl_;
  std::uint64_t evaluations_ = 0;
};

// The rotation of the patch frame over an interval: Lambda -> R_z(-angle) Lambda.
void turn_frame(RigidBody& body, double angle);

}  // namespace ringpatch::aggregate
