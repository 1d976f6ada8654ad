// src/collide/energy_ledger.cpp — the ledger's sums and a sphere's random kinetic energy.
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

}  // namespace ringpatch::collide
