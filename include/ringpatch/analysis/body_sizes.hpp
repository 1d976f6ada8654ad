// ringpatch/analysis/body_sizes.hpp — the effective radius of each body of a snapshot (Perrine
// (2011) §3.2): R = (abc)^(1/3) from the principal axis lengths a >= b >= c. The axes are those of
// the uniform ellipsoid with the body's mass and principal moments I1 <= I2 <= I3 (members'
// own sphere inertia included): a^2 = 5 (I2 + I3 - I1) / (2 M), b^2 = 5 (I1 + I3 - I2) / (2 M),
// c^2 = 5 (I1 + I2 - I3) / (2 M), so a lone sphere has a = b = c = its radius.
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/core/particle_store.hpp"

namespace ringpatch::analysis {

struct BodySize {
  std::int64_t aggregate = -1;  // -1: a free particle
  std::size_t members = 1;
  double mass = 0;
  double a = 0, b = 0, c = 0;  // principal semi-axes, a >= b >= c (m)
  double radius = 0;           // (abc)^(1/3)
  double density() const;      // 3 M / (4 pi R^3) (Fig. 3.2)
};

BodySize size_of(const aggregate::RigidBody& body);
// A lone sphere: a = b = c = its radius.
BodySize size_of_sphere(double mass, double radius);

// Every free particle and every aggregate of a snapshot (`bodies` assembled from its members).
std::vector<BodySize> body_sizes(const ParticleStore& particles,
                                 const std::vector<aggregate::RigidBody>& bodies);

}  // namespace ringpatch::analysis
