// src/collide/overlap_repulsion.cpp — the repulsion of overlapping pairs.
#include "ringpatch/collide/overlap_repulsion.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::collide {

RepulsionSettings RepulsionSettings::from(const config::Settings& c) {
  return {c.collisions.repel_factor, c.gravity.enabled, c.gravity.softening};
}

OverlapRepulsion::OverlapRepulsion(const Collisions& census, const RepulsionSettings& settings)
    : census_(census),
      repel_factor_(settings.repel_factor),
      replaces_gravity_(settings.replaces_gravity),
      softening2_(settings.softening * settings.softening) {}

void OverlapRepulsion::add_accelerations(const ParticleStore& p, double /*time*/,
                                         AccelerationField& field) {
  constexpr double G = constants::gravitational_constant;
  for (const OverlapContact& c : census_.overlap_contacts()) {
    const std::size_t i = c.particle;
    const double d2 = c.separation.squaredNorm(), d = std::sqrt(d2);
    const double reach = p.radius[i] + c.partner_radius, depth = reach - d;
    const Vec3 n = d > 0 ? Vec3(c.separation / d) : Vec3::UnitX();
    const double total = p.mass[i] + c.partner_mass;
    const double stiffness = repel_factor_ * G * total / (reach * reach * reach);
    // This particle's share of the relative acceleration, pushing it away from the partner.
    Vec3 a = -(c.partner_mass / total) * stiffness * depth * n;
    if (replaces_gravity_ && d2 + softening2_ > 0)
      a -= G * c.partner_mass * c.separation / std::pow(d2 + softening2_, 1.5);
    for (int k = 0; k < 3; ++k) field.a[k][i] += a[k];
  }
}

}  // namespace ringpatch::collide
