// src/gravity/perturber.cpp — the external perturber's orbit in the patch and its gravity on the
// particles (Perrine (2011) §5.1.1).
#include "ringpatch/gravity/perturber.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch::gravity {

PerturberOrbit PerturberOrbit::from(const config::Settings& settings) {
  const config::Settings::perturber_keys& c = settings.perturber;
  PerturberOrbit o;
  o.mass = c.mass;
  o.x = c.x;
  o.y = c.y;
  o.eccentricity = c.eccentricity;
  o.inclination = c.inclination;
  o.phase = c.phase;
  o.radius = c.radius;
  return o;
}

Perturber::Perturber(const Scene& scene, const PerturberOrbit& orbit)
    : scene_(scene), orbit_(orbit) {}

Vec3 Perturber::position(double t) const {
  const double a = scene_.orbit_radius, phase = scene_.omega * t + orbit_.phase;
  const double epicycle = a * orbit_.eccentricity;
  return {orbit_.x - epicycle * std::cos(phase),
          orbit_.y - 1.5 * scene_.omega * orbit_.x * t + 2 * epicycle * std::sin(phase),
          a * orbit_.inclination * std::sin(scene_.omega_z * t + orbit_.phase)};
}

Vec3 Perturber::velocity(double t) const {
  const double a = scene_.orbit_radius, w = scene_.omega, phase = w * t + orbit_.phase;
  const double epicycle = a * orbit_.eccentricity;
  return {epicycle * w * std::sin(phase), -1.5 * w * orbit_.x + 2 * epicycle * w * std::cos(phase),
          a * orbit_.inclination * scene_.omega_z * std::cos(scene_.omega_z * t + orbit_.phase)};
}

void Perturber::add_accelerations(const ParticleStore& p, double time, AccelerationField& field) {
  const Vec3 centre = position(time);
  const double gm = constants::gravitational_constant * orbit_.mass;
  const double r3 = orbit_.radius * orbit_.radius * orbit_.radius;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = centre - p.position_of(i);
    const double d2 = d.squaredNorm(), distance = std::sqrt(d2);
    // Outside: -G m d / |d|^3; inside a perturber of finite radius, a uniform sphere's G m d / R^3.
    const double scale = distance >= orbit_.radius ? gm / (d2 * distance) : gm / r3;
    if (!std::isfinite(scale))
      throw Error(ExitCode::config, "particle " + std::to_string(p.id[i]) +
                                        " sits on the point-mass perturber (give it a "
                                        "perturber.radius)");
    for (int k = 0; k < 3; ++k) field.a[k][i] += scale * d[k];
  }
}

}  // namespace ringpatch::gravity
