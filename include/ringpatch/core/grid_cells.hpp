// ringpatch/core/grid_cells.hpp — how many cells a uniform grid of the patch plane gets: cells at
// least `minimum` wide (so that neighbour searches look at 3 x 3 cells), and no more of them than
// about four per item — a sparse scene (test particles round a moonlet on a 1000 km patch) would
// otherwise ask for billions of empty cells.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace ringpatch {

inline std::array<long, 2> grid_cells(double lx, double ly, double minimum, std::size_t items) {
  const double sparse = std::sqrt(lx * ly / (4.0 * static_cast<double>(items) + 1.0));
  const double cell = std::max(minimum, sparse);
  return {std::max(1L, static_cast<long>(std::floor(lx / cell))),
          std::max(1L, static_cast<long>(std::floor(ly / cell)))};
}

}  // namespace ringpatch
