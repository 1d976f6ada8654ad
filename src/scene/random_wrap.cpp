// src/scene/random_wrap.cpp — fresh epicycles for particles crossing the azimuthal boundary
// (Perrine (2011) §5.1.1).
#include "ringpatch/scene/random_wrap.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"

namespace ringpatch {
namespace {

// A standard normal deviate (Box-Muller; the second one is dropped to keep draws per particle
// independent of the order of use).
double gaussian(Random& r) {
  const double u = 1.0 - r.uniform();  // (0, 1]
  return std::sqrt(-2.0 * std::log(u)) * std::cos(constants::two_pi * r.uniform());
}

}  // namespace

RandomWrapSettings RandomWrapSettings::from(const config::Settings& c) {
  RandomWrapSettings s;
  s.sigma_x = c.patch.wrap_sigma_x;
  s.sigma_y = c.patch.wrap_sigma_y;
  s.sigma_z = c.patch.wrap_sigma_z;
  s.strip_min = c.patch.wrap_strip_min;
  s.strip_max = c.patch.wrap_strip_max;
  s.seed = static_cast<std::uint64_t>(c.initial.seed);
  return s;
}

RandomWrap::RandomWrap(const Scene& scene, const RandomWrapSettings& settings)
    : scene_(scene), settings_(settings) {}

std::size_t RandomWrap::apply(ParticleStore& p, std::int64_t step) {
  return wrap(p, step, false);
}

std::size_t RandomWrap::apply_to_bodies(ParticleStore& centres, std::int64_t step) {
  return wrap(centres, step, true);
}

std::size_t RandomWrap::wrap(ParticleStore& p, std::int64_t step, bool bodies) {
  const double omega = scene_.omega, dt = scene_.dt, half = 0.5 * scene_.ly;
  std::size_t entered = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!bodies && p.aggregate_id[i] >= 0) continue;
    const double guide = 2 * p.momentum_y[i] / omega;
    if (std::abs(guide) < settings_.strip_min || std::abs(guide) >= settings_.strip_max) continue;
    // The guiding centre's azimuth y_g = y - 2 u_x / Omega (taken into the patch) moves steadily
    // with the shear, -(3/2) Omega x_g: it crossed the downstream edge in this step when a step
    // back along that motion lies beyond the upstream one. Once per passage, whatever the
    // epicycle and the particle's own periodic wraps do.
    double entry = p.position[1][i] - 2 * p.velocity[0][i] / omega;
    entry -= scene_.ly * std::floor((entry + half) / scene_.ly);
    const double before = entry + 1.5 * omega * guide * dt;
    if (!(guide > 0 ? before >= half : before < -half)) continue;
    // Draws of this particle at this step only (splitmix seeding decorrelates nearby seeds).
    // (A body draws from its aggregate id, apart from the particles' ids.)
    const std::uint64_t who =
        bodies ? static_cast<std::uint64_t>(p.aggregate_id[i]) ^ 0xa0761d6478bd642fULL : p.id[i];
    Random random(settings_.seed ^ (who * 0x9e3779b97f4a7c15ULL) ^
                  (static_cast<std::uint64_t>(step) * 0xd1b54a32d192ed03ULL));
    const double ux = settings_.sigma_x * gaussian(random);
    const double uy = settings_.sigma_y * gaussian(random);
    const double uz = settings_.sigma_z * gaussian(random);
    const double z = settings_.sigma_z / scene_.omega_z * gaussian(random);
    const double x = guide - 2 * (uy - omega * ux * dt) / omega;
    p.position[0][i] = x;
    p.position[1][i] = entry + 2 * ux / omega;  // the periodic wrap brings it in if need be
    p.position[2][i] = z;
    p.velocity[0][i] = ux;
    p.velocity[1][i] = -1.5 * omega * x + uy;
    p.velocity[2][i] = uz;
    // momentum_y unchanged: the guiding centre is kept.
    ++entered;
    if (bodies) {
      ++totals_.body_entries;
      continue;
    }
    ++totals_.entries;
    totals_.sum_ux2 += ux * ux;
    totals_.sum_uy2 += uy * uy;
    totals_.sum_uz2 += uz * uz;
  }
  return entered;
}

}  // namespace ringpatch
