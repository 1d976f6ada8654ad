// src/analysis/body_sizes.cpp — effective radii of bodies (Perrine (2011) §3.2).
#include "ringpatch/analysis/body_sizes.hpp"

#include <algorithm>
#include <cmath>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::analysis {

double BodySize::density() const {
  return 3 * mass / (4 * constants::pi * radius * radius * radius);
}

BodySize size_of(const aggregate::RigidBody& body) {
  BodySize s;
  s.aggregate = body.id;
  s.members = body.members.size();
  s.mass = body.mass;
  const double i1 = body.moments[0], i2 = body.moments[1], i3 = body.moments[2];
  const double k = 5 / (2 * body.mass);
  // Rounding can push the smallest combination a hair below zero for a flat body.
  s.a = std::sqrt(std::max(0.0, k * (i2 + i3 - i1)));
  s.b = std::sqrt(std::max(0.0, k * (i1 + i3 - i2)));
  s.c = std::sqrt(std::max(0.0, k * (i1 + i2 - i3)));
  s.radius = std::cbrt(s.a * s.b * s.c);
  return s;
}

BodySize size_of_sphere(double mass, double radius) {
  BodySize s;
  s.mass = mass;
  s.a = s.b = s.c = s.radius = radius;
  return s;
}

std::vector<BodySize> body_sizes(const ParticleStore& particles,
                                 const std::vector<aggregate::RigidBody>& bodies) {
  std::vector<BodySize> out;
  out.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.aggregate_id[i] < 0)
      out.push_back(size_of_sphere(particles.mass[i], particles.radius[i]));
  }
  for (const aggregate::RigidBody& body : bodies) out.push_back(size_of(body));
  return out;
}

}  // namespace ringpatch::analysis
