// ringpatch/analysis/gap_profile.hpp — a moonlet's gap and its edge waves (Perrine (2011) §5.1.2):
// the radial surface-density profile, the gap edges where it falls to half the unperturbed value
// (footnote 3 of §5.1.2), the gap half-width, and the wavelength of the edge waves from the
// edge's radial position along the patch (the azimuthal profile of the density at the edge: where
// the nearest few per cent of the ring lie, bin by bin), to compare with linear theory,
// lambda = 3 pi Delta a (eq. (5.1)), Delta a the distance from the moonlet to the edge.
#pragma once

#include <vector>

#include "ringpatch/analysis/ring_structure.hpp"
#include "ringpatch/core/particle_store.hpp"

namespace ringpatch::analysis {

struct GapOptions {
  double centre = 0;  // m: the moonlet's radial position (guiding centre)
  std::size_t radial_bins = 240;
  std::size_t azimuthal_bins = 240;
  double quantile = 0.05;  // the edge along the patch: this share of a side's particles
                           // in an azimuthal bin lies nearer the moonlet
};

struct GapProfile {
  double unperturbed = 0;  // Sigma far from the moonlet: the median of |x - c| > lx / 4
  double inner_edge = 0, outer_edge = 0;  // m, x of the half-density points (NaN: none)
  double half_width = 0;                  // m, mean distance of the two edges from the moonlet
  double inner_wavelength = 0, outer_wavelength = 0;  // m, edge waves (NaN: none found)
  double predicted_wavelength = 0;                    // 3 pi half_width (eq. (5.1))
  std::vector<double> radial_profile;                 // Sigma(x) in radial_bins over [-lx/2, lx/2)
};

// Collective: every rank passes its particles and gets the profile of all of them.
GapProfile gap_profile(const parallel::Communicator& comm, const ParticleStore& p,
                       const PatchGeometry& g, const GapOptions& options);

// The first peak of the autocorrelation of a periodic profile sampled every `spacing`, after its
// first zero crossing, refined by a parabola through the peak and its neighbours; NaN if none.
double autocorrelation_wavelength(const std::vector<double>& profile, double spacing);

}  // namespace ringpatch::analysis
