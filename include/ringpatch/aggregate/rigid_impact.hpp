// ringpatch/aggregate/rigid_impact.hpp — the frictionless non-central impact of two rigid bodies
// (aggregates, or an aggregate and a sphere; Perrine (2011) §2.2 after Richardson et al. 2009;
// docs/physics.md "Cohesive rigid aggregates"). A free sphere is a body whose arm is
// parallel to the normal (no torque) and whose spin is untouched (no surface friction).
#pragma once

#include "ringpatch/core/vector.hpp"

namespace ringpatch::aggregate {

struct ImpactBody {
  double mass = 0;
  Mat3 inverse_inertia = Mat3::Zero();  // patch axes; zero for a free sphere
  Vec3 arm = Vec3::Zero();              // contact point minus COM
  Vec3 point_velocity = Vec3::Zero();   // velocity of the body's material at the contact point
};

struct Impulse {
  Vec3 dv1, dv2;        // COM velocity changes
  Vec3 dspin1, dspin2;  // inertial angular velocity changes (patch axes)
  double normal_speed;  // |u . n| before the impact
  double magnitude;     // j: body 2 receives +j n, body 1 -j n
};

// n: unit normal from body 1 to body 2 at the contact. u = point_velocity2 - point_velocity1;
//   j = -(1 + eps_n)(u . n) / [1/m1 + 1/m2 + n . ((I1^-1 (r1 x n)) x r1 + (I2^-1 (r2 x n)) x r2)].
// Afterwards the normal speed of the contact points is -eps_n times what it was; linear and
// angular momentum are conserved exactly; with eps_n = 1 so is the kinetic energy.
Impulse rigid_impact(const ImpactBody& a, const ImpactBody& b, const Vec3& n, double eps_n);

}  // namespace ringpatch::aggregate
