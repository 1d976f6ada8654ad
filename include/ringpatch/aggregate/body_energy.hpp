// ringpatch/aggregate/body_energy.hpp — a rigid body's random kinetic energy relative to the
// shear flow (collide/energy_ledger.hpp), from its COM state, patch spin and second moments.
#pragma once

#include "ringpatch/aggregate/rigid_body.hpp"

namespace ringpatch::aggregate {

// E_rand of a body's members: M |V - u(X)|^2 / 2 + tr(C S C^T) / 2, C = [w]_x + shear_rate e_y
// e_x^T (the members' velocity relative to the flow per metre of arm), S = sum m r r^T about the
// COM (patch axes) from the principal moments less the spheres' own (2/5) m R^2 (`own_inertia`,
// their sum). frame_rate = Omega (patch spin = space spin - Omega z).
double random_energy(const RigidBody& body, double shear_rate, double frame_rate,
                     double own_inertia);
// Its second term alone: the members' motion about the COM relative to the flow.
double internal_random_energy(const RigidBody& body, double shear_rate, double frame_rate,
                              double own_inertia);
// sum over members of (2/5) m R^2.
double own_inertia(const RigidBody& body);

}  // namespace ringpatch::aggregate
