// ringpatch/integrate/leapfrog.hpp — the kick and drift kernels of the symplectic leapfrog for
// Hill's equations (Quinn et al. 2010, AJ 139, 803; Perrine (2011) §2.1, eq. (2.1)), and plain
// kick-drift-kick for the inertial and periodic frames.
#pragma once

#include <array>
#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/scene/scene.hpp"

// Splitting (derived in docs/physics.md): H = H_kick + H_drift with
//   H_kick  = Omega^2 x^2 / 2 + Omega_z^2 z^2 / 2 - 2 Omega x P_y + Phi(r),
//   H_drift = |p|^2 / 2,   p = (v_x, P_y, v_z),  P_y = v_y + 2 Omega x (canonical).
// The kick's y-motion (dy/dt = -2 Omega x) is folded into the drift as the azimuthal drift speed
// at mid-drift x, so the drift is a straight line (collisions are predicted on it).
namespace ringpatch {

// Accelerations added by force modules (self-gravity, perturber), per particle, SI. Empty when no
// module adds forces, so a scene without them pays nothing.
struct AccelerationField {
  std::array<std::vector<double>, 3> a;
  bool empty() const { return a[0].empty(); }
  void zero(std::size_t n) {
    for (auto& c : a) c.assign(n, 0.0);
  }
};

// Opening half kick; on return the velocities are the (constant) drift velocities.
void opening_kick(ParticleStore& p, const Scene& scene, const AccelerationField& acc);
// Straight-line drift over the full step.
void drift(ParticleStore& p, double dt);
// Closing half kick, with accelerations evaluated at the drifted positions.
void closing_kick(ParticleStore& p, const Scene& scene, const AccelerationField& acc);

// Perrine (2011) eq. (2.2): the canonical momentum consistent with a drift velocity v changed by
// an impulse at time t_event into the drift, at drifted radial position x_event.
inline double momentum_y_after_event(double vx, double vy, double x_event, double t_event,
                                     double dt, double omega) {
  return vy + 2 * omega * (x_event + vx * (0.5 * dt - t_event));
}

}  // namespace ringpatch
