// src/integrate/leapfrog.cpp — kick/drift loops of the symplectic leapfrog for Hill's
// equations (Quinn et al. 2010); leapfrog.hpp has the splitting.
#include "ringpatch/integrate/leapfrog.hpp"

namespace ringpatch {
namespace {

// Adds h * a to the velocities when a force module produced accelerations.
void kick_accelerations(ParticleStore& p, const AccelerationField& acc, double h) {
  if (acc.empty()) return;
  for (int k = 0; k < 3; ++k) {
    auto& v = p.velocity[k];
    const auto& a = acc.a[k];
    for (std::size_t i = 0; i < p.size(); ++i) v[i] += h * a[i];
  }
}

}  // namespace

void opening_kick(ParticleStore& p, const Scene& scene, const AccelerationField& acc) {
  const double dt = scene.dt, h = 0.5 * dt;
  kick_accelerations(p, acc, h);
  if (!scene.has_hill_terms()) return;
  const double omega = scene.omega, omega2 = omega * omega, omegaz2 = scene.omega_z * scene.omega_z;
  auto &x = p.position[0], &z = p.position[2];
  auto &vx = p.velocity[0], &vy = p.velocity[1], &vz = p.velocity[2];
  auto& py = p.momentum_y;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Half kick by the potential part of H_kick (tidal x term and vertical restoring force).
    vx[i] -= h * omega2 * x[i];
    vz[i] -= h * omegaz2 * z[i];
    py[i] = vy[i] + 2 * omega * x[i];
    // Half kick by the cross term -2 Omega x P_y: dv_x = 2 Omega P_y h.
    vx[i] += omega * dt * py[i];
    // Azimuthal drift speed: dy/dt = P_y - 2 Omega x at mid-drift x (exact for linear x(t)).
    vy[i] = py[i] - 2 * omega * (x[i] + vx[i] * h);
  }
}

void drift(ParticleStore& p, double dt) {
  for (int k = 0; k < 3; ++k) {
    auto& r = p.position[k];
    const auto& v = p.velocity[k];
    for (std::size_t i = 0; i < p.size(); ++i) r[i] += dt * v[i];
  }
}

void closing_kick(ParticleStore& p, const Scene& scene, const AccelerationField& acc) {
  const double dt = scene.dt, h = 0.5 * dt;
  if (scene.has_hill_terms()) {
    const double omega = scene.omega, omega2 = omega * omega,
                 omegaz2 = scene.omega_z * scene.omega_z;
    auto &x = p.position[0], &z = p.position[2];
    auto &vx = p.velocity[0], &vy = p.velocity[1], &vz = p.velocity[2];
    const auto& py = p.momentum_y;
    for (std::size_t i = 0; i < p.size(); ++i) {
      vx[i] += omega * dt * py[i];
      vy[i] = py[i] - 2 * omega * x[i];  // physical v_y at the end of the step
      vx[i] -= h * omega2 * x[i];
      vz[i] -= h * omegaz2 * z[i];
    }
  }
  kick_accelerations(p, acc, h);
  // P_y changes only through the azimuthal force (and impulses, handled where they happen).
  if (!scene.has_hill_terms()) {
    p.momentum_y = p.velocity[1];  // no rotation: P_y is plain v_y
  } else if (!acc.empty()) {
    for (std::size_t i = 0; i < p.size(); ++i) p.momentum_y[i] += h * acc.a[1][i];
  }
}

}  // namespace ringpatch
