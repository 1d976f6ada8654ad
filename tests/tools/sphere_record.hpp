// tests/tools/sphere_record.hpp — a particle record for the tests that build their scenes by hand:
// mass and radius given (`particle`) or the mass from radius and density (`sphere`), and the
// canonical momentum P_y = v_y + 2 Omega x that Hill's equations keep (Omega = 0 off the patch
// frame).
#pragma once

#include <cstdint>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/core/vector.hpp"

namespace ringpatch::testing {

inline ParticleRecord particle(std::uint64_t id, double mass, double radius, const Vec3& r,
                               const Vec3& v, double omega = 0, std::int64_t aggregate = -1) {
  ParticleRecord p{};
  p.id = id;
  p.aggregate_id = aggregate;
  p.mass = mass;
  p.radius = radius;
  for (int k = 0; k < 3; ++k) {
    p.position[k] = r[k];
    p.velocity[k] = v[k];
  }
  p.momentum_y = v[1] + 2 * omega * r[0];
  return p;
}

inline ParticleRecord sphere(std::uint64_t id, const Vec3& r, const Vec3& v, double omega = 0,
                             std::int64_t aggregate = -1, double radius = 1.0,
                             double density = 500) {
  return particle(id, 4.0 / 3.0 * constants::pi * density * radius * radius * radius, radius, r, v,
                  omega, aggregate);
}

}  // namespace ringpatch::testing
