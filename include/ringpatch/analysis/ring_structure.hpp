// ringpatch/analysis/ring_structure.hpp — what a snapshot says about the ring as a whole
// (Perrine (2011) §3.2 and the usual measures of local simulations, e.g. Salo 1995): physical and
// dynamical optical depth, RMS scale height, the velocity dispersion tensor relative to the shear,
// the midplane volume filling factor and Toomre's Q.
//
// Each takes the communicator of the ranks that share the snapshot: every rank passes its own
// particles and gets the measure of all of them (Communicator::self() for a store held whole).
#pragma once

#include <cstdint>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::analysis {

struct PatchGeometry {
  double lx = 0, ly = 0;
  double omega = 0;         // 0: no shear flow (periodic box)
  double shear_offset = 0;  // s(t): box (i, j) is offset by (i lx, j ly - i s) (ShearedBoundary)
};

// e^-tau = n / N for N vertical rays at uniform random points of the patch, n of which miss every
// particle's disc (images across the boundaries included); infinite if none passes.
double physical_optical_depth(const parallel::Communicator& comm, const ParticleStore& p,
                              const PatchGeometry& g, std::uint64_t rays, std::uint64_t seed);
// Total cross-section over the patch area, sum pi R^2 / (lx ly).
double dynamical_optical_depth(const parallel::Communicator& comm, const ParticleStore& p,
                               const PatchGeometry& g);
// sqrt(<z^2>) over the particles (the patch midplane is z = 0).
double scale_height(const parallel::Communicator& comm, const ParticleStore& p);

// <(u - <u>)(u - <u>)^T> over the particles, u = v - v_shear with v_shear = (0, -(3/2) Omega x, 0).
struct Dispersion {
  double xx = 0, yy = 0, zz = 0, xy = 0;
  double sigma_x() const;
  double sigma_y() const;
  double sigma_z() const;
};
Dispersion velocity_dispersion(const parallel::Communicator& comm, const ParticleStore& p,
                               const PatchGeometry& g);

// Volume of the particles inside the slab |z| < half_thickness over the slab's volume (each
// sphere's part inside the slab exactly).
double filling_factor(const parallel::Communicator& comm, const ParticleStore& p,
                      const PatchGeometry& g, double half_thickness);

// Toomre's Q = sigma_x Omega / (3.36 G Sigma) with Sigma = total mass / (lx ly).
double toomre_q(const parallel::Communicator& comm, const ParticleStore& p, const PatchGeometry& g,
                const Dispersion& d);

}  // namespace ringpatch::analysis
