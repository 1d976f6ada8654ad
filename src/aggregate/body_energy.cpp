// src/aggregate/body_energy.cpp — random kinetic energy of rigid bodies relative to the shear flow.
#include "ringpatch/aggregate/body_energy.hpp"

#include "ringpatch/collide/energy_ledger.hpp"

namespace ringpatch::aggregate {

double own_inertia(const RigidBody& body) {
  double sum = 0;
  for (const Member& m : body.members) sum += 0.4 * m.mass * m.radius * m.radius;
  return sum;
}

double random_energy(const RigidBody& body, double shear_rate, double frame_rate, double own) {
  return collide::random_energy(body.mass, body.centre, body.velocity, shear_rate) +
         internal_random_energy(body, shear_rate, frame_rate, own);
}

double internal_random_energy(const RigidBody& body, double shear_rate, double frame_rate,
                              double own) {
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

}  // namespace ringpatch::aggregate
