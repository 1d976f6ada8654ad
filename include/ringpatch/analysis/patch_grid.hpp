// ringpatch/analysis/patch_grid.hpp — a per-area field of the patch plane on a regular grid of
// cells (nearest grid point: each particle adds its weight to the cell holding its centre), the
// common ground of the wake spectrum and the local optical depth. Cells tile the patch exactly
// (their size is the requested one rounded so that whole cells fit), so the sheared periodicity
// of the patch carries over to the grid unchanged.
#pragma once

#include <cstddef>
#include <vector>

#include "ringpatch/analysis/ring_structure.hpp"
#include "ringpatch/core/particle_store.hpp"

namespace ringpatch::analysis {

struct PatchGrid {
  std::size_t nx = 0, ny = 0;  // cells along x (radial) and y (azimuthal)
  double cell_x = 0, cell_y = 0;
  std::vector<double> values;  // per area, row-major in y: values[iy * nx + ix]
  double& at(std::size_t ix, std::size_t iy) { return values[iy * nx + ix]; }
  double at(std::size_t ix, std::size_t iy) const { return values[iy * nx + ix]; }
  double mean() const;
};

enum class GridWeight { mass, cross_section };  // surface density, or local dynamical tau

// Cells of about `cell` metres on a side (at least one, whole cells per side; larger when the
// patch would need more than 2^22 of them).
// Collective: every rank adds its particles and holds the whole grid.
PatchGrid grid_of_patch(const parallel::Communicator& comm, const ParticleStore& p,
                        const PatchGeometry& g, double cell, GridWeight weight);

// The histogram of local dynamical optical depths, sum pi R^2 over a cell's area, on cells of
// about `cell` metres (Perrine (2011) §5.2: Tiscareno et al. 2010a find it trimodal, one tau for
// the wakes and two for the gaps between them): bin k counts the share of cells with
// k w <= tau < (k + 1) w, the last bin also those beyond.
struct TauHistogram {
  double bin_width = 0;
  std::vector<double> share;   // sums to 1
  double mean = 0, sigma = 0;  // of the cells' tau
};
TauHistogram local_optical_depth(const parallel::Communicator& comm, const ParticleStore& p,
                                 const PatchGeometry& g, double cell, double bin_width,
                                 std::size_t bins);

}  // namespace ringpatch::analysis
