// src/collide/energy_ledger.cpp — random kinetic energy of rigid bodies relative to the shear flow.
#include "ringpatch/collide/energy_ledger.hpp"

namespace ringpatch::collide {

void EnergyLedger::add(const EnergyLedger& o) {
  if (drifts == 0) {
    first_free = o.start_free;
    first_members = o.start_members;
    first_internal = o.start_internal;
  }
  last_free = o.end_free;
  last_members = o.end_members;
  last_internal = o.end_internal;
  for (std::size_t k = 0; k < kinds; ++k) {
    events[k] += o.events[k];
    free[k] += o.free[k];
    members[k] += o.members[k];
    internal[k] += o.internal[k];
  }
  start_free += o.start_free;
  start_members += o.start_members;
  end_free += o.end_free;
  end_members += o.end_members;
  start_internal += o.start_internal;
  end_internal += o.end_internal;
  drifts += o.drifts;
}

[[gnu::noinline]] double random_energy(double mass, const Vec3& position, const Vec3& velocity,
                                       double shear_rate) {
  const Vec3 relative(velocity[0], velocity[1] + shear_rate * position[0], velocity[2]);
  return 0.5 * mass * relative.squaredNorm();
}

double own_inertia(const aggregate::RigidBody& body) {
  double sum = 0;
  for (const aggregate::Member& m : body.members) sum += 0.4 * m.mass * m.radius * m.radius;
  return sum;
}

double random_energy(const aggregate::RigidBody& body, double shear_rate, double frame_rate,
                     double own) {
  return random_energy(body.mass, body.centre, body.velocity, shear_rate) +
         internal_random_energy(body, shear_rate, frame_rate, own);
}

double internal_random_energy(const aggregate::RigidBody& body, double shear_rate,
                              double frame_rate, double own) {
  // Inertia about the COM: I = tr(S) 1 - S + own 1, so S = (tr S + own) 1 - I with
  // tr S = (tr I - 3 own) / 2; diagonal in the principal axes.
  const Vec3& I = body.moments;
  const double trace_s = 0.5 * (I.sum() - 3 * own);
  const Vec3 s_principal = Vec3::Constant(trace_s + own) - I;
  const Mat3 S = body.orientation * s_principal.asDiagonal() * body.orientation.transpose();
  const Vec3 w = body.patch_spin(frame_rate);
  Mat3 C;
  C << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  C(1, 0) += shear_rate;
  return 0.5 * (C * S * C.transpose()).trace();
}

}  // namespace ringpatch::collide
