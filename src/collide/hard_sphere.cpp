// src/collide/hard_sphere.cpp — Richardson (1994) bounce and straight-line contact time.
#include "ringpatch/collide/hard_sphere.hpp"

#include <cmath>

namespace ringpatch::collide {
namespace {

double moment_of_inertia(const Sphere& s) {
  return 0.4 * s.mass * s.radius * s.radius;
}

}  // namespace

Vec3 contact_velocity(const Sphere& a, const Sphere& b, const Vec3& n, const Vec3& frame_spin) {
  const Vec3 wa = a.spin - frame_spin, wb = b.spin - frame_spin;
  return (b.velocity - a.velocity) + b.radius * n.cross(wb) - a.radius * wa.cross(n);
}

Bounce bounce(const Sphere& a, const Sphere& b, const Vec3& n, double eps_n, double eps_t,
              const Vec3& frame_spin) {
  const double total = a.mass + b.mass, mu = a.mass * b.mass / total;
  const double ia = moment_of_inertia(a), ib = moment_of_inertia(b);
  const Vec3 u = contact_velocity(a, b, n, frame_spin);
  const Vec3 un = u.dot(n) * n, ut = u - un;
  // beta = 2/7 for uniform spheres: the share of a tangential impulse that goes into spin.
  const double beta = 1.0 / (1.0 + mu * (a.radius * a.radius / ia + b.radius * b.radius / ib));
  const Vec3 p = (1 + eps_n) * un + beta * (1 - eps_t) * ut;
  const Vec3 q = mu * beta * (1 - eps_t) * n.cross(u);
  Bounce r;
  r.dv1 = (b.mass / total) * p;
  r.dv2 = -(a.mass / total) * p;
  r.dspin1 = (a.radius / ia) * q;
  r.dspin2 = (b.radius / ib) * q;
  r.normal_speed = std::abs(u.dot(n));
  r.energy_lost =
      0.5 * mu *
      ((1 - eps_n * eps_n) * un.squaredNorm() + beta * (1 - eps_t * eps_t) * ut.squaredNorm());
  return r;
}

std::optional<double> contact_time(const Vec3& r, const Vec3& v, double reach) {
  const double rv = r.dot(v), v2 = v.squaredNorm(), gap = r.squaredNorm() - reach * reach;
  if (!approaching(r, v) || gap < 0 || v2 == 0) return std::nullopt;
  const double discriminant = rv * rv - v2 * gap;
  if (discriminant < 0) return std::nullopt;
  // The smaller root in the cancellation-free form gap / (-rv + sqrt(disc)).
  return gap / (-rv + std::sqrt(discriminant));
}

}  // namespace ringpatch::collide
