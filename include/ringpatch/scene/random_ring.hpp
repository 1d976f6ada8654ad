// ringpatch/scene/random_ring.hpp — random initial conditions as in Perrine (2011) §3.1: the count
// from the surface density, mono- or polydisperse radii (n(R) ~ R^slope), uniform non-overlapping
// positions in a slab, uniform random velocities of +-2 Omega R (x, y) and +-Omega R (z) on top of
// the Keplerian shear v_y = -(3/2) Omega x. Deterministic for a seed, whatever the rank count.
#pragma once

#include <cstdint>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch {

struct RandomRingSpec {
  double surface_density = 0;
  double radius_min = 0, radius_max = 0;  // equal for a monodisperse population
  double size_slope = -3;
  double density = 0;
  double thickness = 0;
  double gap_half_width = 0;  // |x| below this is left empty (a moonlet's gap, Perrine (2011) §5.1)
  std::uint64_t seed = 1;

  bool monodisperse() const { return radius_min == radius_max; }
  // Mean mass of the size distribution (analytic).
  double mean_mass() const;
  // N = round(Sigma (lx - 2 gap) ly / <m>): Sigma is the ring's, outside the gap.
  std::uint64_t particle_count(const Scene& scene) const;
  // Radius for a uniform deviate u in [0, 1) (inverse of the cumulative distribution).
  double radius_for(double u) const;

  static RandomRingSpec from(const config::Params& params);
};

// Generates every particle (ids 0..N-1). Call on one rank and migrate.
ParticleStore generate_random_ring(const Scene& scene, const RandomRingSpec& spec);

}  // namespace ringpatch
