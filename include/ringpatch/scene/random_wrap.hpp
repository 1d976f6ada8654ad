// ringpatch/scene/random_wrap.hpp — the refined "random wrap" azimuthal boundary of Perrine (2011)
// §5.1.1: a particle leaving downstream re-enters at its guiding centre with a fresh random
// epicycle.
#pragma once

#include <cstdint>

#include "ringpatch/config/settings.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/scene/scene.hpp"

// The guiding centre (and so any change of semimajor axis a moonlet's torque gave it) is kept and
// the eccentricity erased: a moonlet's wake never comes round again, so a moderate patch can run
// for as long as one likes.
//
// In Hill's equations the guiding centre is x_g = 2 P_y / Omega with P_y the canonical momentum
// (conserved without forces), at azimuth y_g = y - 2 u_x / Omega, which moves steadily at
// -(3/2) Omega x_g. A wrap is the guiding centre crossing the downstream edge (the particle itself
// may swing back and forth across the boundary on its epicycle: those crossings stay periodic,
// or each swing would draw anew and bias the dispersion towards draws that leave fast). The guide
// re-enters at y_g -+ ly; the new state keeps P_y: for a peculiar velocity (u_x, u_y, u_z)
// drawn from Gaussians of (sigma_x, sigma_y, sigma_z), x = x_g - 2 (u_y - Omega u_x dt) / Omega and
// v_y = -(3/2) Omega x + u_y (the drift's P_y = v_y + 2 Omega (x - v_x dt / 2), eq. (2.2)),
// y = y_g -+ ly + 2 u_x / Omega; z is
// drawn from a Gaussian of sigma_z / Omega, the isothermal thickness. The random numbers depend on
// the seed, the particle's id and the step only: any rank count gives the same particles.
namespace ringpatch {

struct RandomWrapSettings {
  double sigma_x = 0, sigma_y = 0, sigma_z = 0;  // m/s
  double strip_min = 0, strip_max = 0;           // |x_g| range that wraps randomly (m)
  std::uint64_t seed = 0;
  // From the [patch] wrap keys (the dispersion as given; the run replaces it by the one measured
  // in patch.wrap_dispersion_from when that is set).
  static RandomWrapSettings from(const config::Settings& settings);
};

// What the wraps did so far (this rank's): re-entries and their drawn peculiar velocities (of
// particles; bodies are replicated on every rank, so body_entries is the same on all of them).
struct RandomWrapTotals {
  std::uint64_t entries = 0, body_entries = 0;
  double sum_ux2 = 0, sum_uy2 = 0, sum_uz2 = 0;
};

class RandomWrap {
 public:
  RandomWrap(const Scene& scene, const RandomWrapSettings& settings);
  // After the drift, before the periodic wrap: every free particle whose guiding centre has left
  // downstream and lies in the strips gets its fresh state (the periodic wrap then brings it in
  // when its epicycle places it outside). Members of aggregates are skipped: their bodies wrap as
  // a whole (apply_to_bodies). Returns the number re-entered.
  std::size_t apply(ParticleStore& particles, std::int64_t step);
  // The same for aggregates, given as their centres of mass (Aggregates::centres(): one entry per
  // body, AggregateIDs the bodies' ids, which seed the draws): a body re-enters with a fresh COM
  // epicycle at its guiding centre and keeps its spin and attitude.
  std::size_t apply_to_bodies(ParticleStore& centres, std::int64_t step);
  const RandomWrapTotals& totals() const { return totals_; }
  const RandomWrapSettings& settings() const { return settings_; }

 private:
  std::size_t wrap(ParticleStore& p, std::int64_t step, bool bodies);
  Scene scene_;
  RandomWrapSettings settings_;
  RandomWrapTotals totals_;
};

}  // namespace ringpatch
