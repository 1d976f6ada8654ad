// ringpatch/collide/hard_sphere.hpp — the hard-sphere bounce with normal and tangential
// restitution (Richardson 1994, MNRAS 269, 493; docs/physics.md "Collisions") and the contact time
// of two spheres on straight paths (Perrine (2011) §2.1).
#pragma once

#include <cmath>
#include <optional>

#include "ringpatch/core/vector.hpp"

// Spins are stored in the space (inertial) frame. In the rotating patch frame the surface of a
// body moves at (spin - Omega z) x rho relative to the frame, so the bounce takes the frame's
// angular velocity and uses spin - frame_spin in the contact-point velocity; the spin changes
// themselves do not depend on the frame.
namespace ringpatch::collide {

struct Sphere {
  double mass = 0, radius = 0;
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();  // space frame, rad/s
};

struct Bounce {
  Vec3 dv1, dv2, dspin1, dspin2;  // changes of velocity and spin
  double normal_speed = 0;        // |u . n| before, for the restitution law and the collision log
  double energy_lost = 0;         // (1/2) mu [(1 - eps_n^2) u_n^2 + beta (1 - eps_t^2) u_t^2]
};

// Relative velocity of the contact points, sphere 2 minus sphere 1; n is the unit vector from 1 to
// 2 at contact.
Vec3 contact_velocity(const Sphere& a, const Sphere& b, const Vec3& n, const Vec3& frame_spin);

// The impulses of a collision (u . n < 0 expected): afterwards the normal relative speed of the
// contact points is -eps_n times and the tangential eps_t times what it was (eps_t = 1 smooth,
// -1 perfectly rough). Linear and total angular momentum are conserved exactly.
Bounce bounce(const Sphere& a, const Sphere& b, const Vec3& n, double eps_n, double eps_t,
              const Vec3& frame_spin = Vec3::Zero());

// Whether spheres at relative position r with relative velocity v (both 2 minus 1) approach:
// r . v < 0 beyond round-off. A pair left touching by a bounce slides past with r . v ~ 1e-17 of
// |r||v| either side of 0; counting that as an approach would bounce it again without end.
inline bool approaching(const Vec3& r, const Vec3& v) {
  return r.dot(v) < -1e-12 * std::sqrt(r.squaredNorm() * v.squaredNorm());
}

// The smallest t >= 0 at which spheres with relative position r and relative velocity v (both 2
// minus 1) on straight paths touch (|r + v t| = reach), when they approach; nothing if they
// recede, miss, or already overlap (overlaps are handled by their own strategy).
std::optional<double> contact_time(const Vec3& r, const Vec3& v, double reach);

}  // namespace ringpatch::collide
