// src/analysis/patch_grid.cpp — nearest-grid-point binning of the patch plane.
#include "ringpatch/analysis/patch_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::analysis {

double PatchGrid::mean() const {
  return values.empty() ? 0.0
                        : std::accumulate(values.begin(), values.end(), 0.0) /
                              static_cast<double>(values.size());
}

PatchGrid grid_of_patch(const parallel::Communicator& comm, const ParticleStore& p,
                        const PatchGeometry& g, double cell, GridWeight weight) {
  PatchGrid grid;
  // At most ~2^22 cells: a 1000 km patch at 2 m would need 10^11.
  cell = std::max(cell, std::sqrt(g.lx * g.ly / 4194304.0));
  grid.nx = static_cast<std::size_t>(std::max(1.0, std::round(g.lx / cell)));
  grid.ny = static_cast<std::size_t>(std::max(1.0, std::round(g.ly / cell)));
  grid.cell_x = g.lx / static_cast<double>(grid.nx);
  grid.cell_y = g.ly / static_cast<double>(grid.ny);
  grid.values.assign(grid.nx * grid.ny, 0.0);
  const double area = grid.cell_x * grid.cell_y;
  auto index = [](double v, double length, std::size_t n) {
    // A centre on the upper edge (or pushed past it by round-off) belongs to the last cell.
    const double u = (v + 0.5 * length) / length;
    const auto k =
        static_cast<std::ptrdiff_t>(std::floor((u - std::floor(u)) * static_cast<double>(n)));
    return static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(k, 0, static_cast<std::ptrdiff_t>(n) - 1));
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double w =
        weight == GridWeight::mass ? p.mass[i] : constants::pi * p.radius[i] * p.radius[i];
    grid.at(index(p.position[0][i], g.lx, grid.nx), index(p.position[1][i], g.ly, grid.ny)) +=
        w / area;
  }
  comm.sum_in_place(grid.values);
  return grid;
}

TauHistogram local_optical_depth(const parallel::Communicator& comm, const ParticleStore& p,
                                 const PatchGeometry& g, double cell, double bin_width,
                                 std::size_t bins) {
  const PatchGrid grid = grid_of_patch(comm, p, g, cell, GridWeight::cross_section);
  TauHistogram h;
  h.bin_width = bin_width;
  h.share.assign(std::max<std::size_t>(bins, 1), 0.0);
  const double cells = static_cast<double>(grid.values.size());
  h.mean = grid.mean();
  for (double tau : grid.values) {
    const auto k = static_cast<std::size_t>(std::max(0.0, std::floor(tau / bin_width)));
    h.share[std::min(k, h.share.size() - 1)] += 1.0 / cells;
    h.sigma += (tau - h.mean) * (tau - h.mean) / cells;
  }
  h.sigma = std::sqrt(h.sigma);
  return h;
}

}  // namespace ringpatch::analysis
