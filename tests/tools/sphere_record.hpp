// tests/tools/sphere_record.hpp — a sphere as a particle record, for the tests that build their
// scenes by hand: mass from the radius and density, and the canonical momentum
// P_y = v_y + 2 Omega x that Hill's equations keep (Omega = 0 off the patch frame).
#pragma once

#include <cstdint>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/core/vector.hpp"

namespace ringpatch::testing {

inline ParticleRecord sphere(std::uint64_t id, const Vec3& r, const Vec3& v, double omega = 0,
                             std::int64_t aggregate = -1, double radius = 1.0,
                             double density = 500) {
  ParticleRecord p{};
  p.id = id;
  p.aggregate_id = aggregate;
  p.radius = radius;
  p.mass = 4.0 / 3.0 * constants::pi * density * radius * radius * radius;
  for (int k = 0; k < 3; ++k) {
    p.position[k] = r[k];
    p.velocity[k] = v[k];
  }
  p.momentum_y = v[1] + 2 * omega * r[0];
  return p;
}

}  // namespace ringpatch::testing
