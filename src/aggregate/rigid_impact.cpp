// src/aggregate/rigid_impact.cpp — frictionless impulse between rigid bodies (Richardson et al.
// 2009 as used by Perrine (2011) §2.2).
#include "ringpatch/aggregate/rigid_impact.hpp"

#include <cmath>

namespace ringpatch::aggregate {

Impulse rigid_impact(const ImpactBody& a, const ImpactBody& b, const Vec3& n, double eps_n) {
  const double un = (b.point_velocity - a.point_velocity).dot(n);
  const Vec3 ta = a.inverse_inertia * a.arm.cross(n), tb = b.inverse_inertia * b.arm.cross(n);
  const double effective = 1 / a.mass + 1 / b.mass + n.dot(ta.cross(a.arm) + tb.cross(b.arm));
  const double j = -(1 + eps_n) * un / effective;
  const Vec3 impulse = j * n;
  return {-impulse / a.mass,
          impulse / b.mass,
          a.inverse_inertia * a.arm.cross(-impulse),
          b.inverse_inertia * b.arm.cross(impulse),
          std::abs(un),
          j};
}

}  // namespace ringpatch::aggregate
