// src/collide/cell_grid.cpp — the uniform grid of the candidate search.
#include "ringpatch/collide/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ringpatch/core/error.hpp"

namespace ringpatch::collide {

void CellGrid::build(const Box3& region, double cell, const std::vector<Box3>& boxes,
                     const std::vector<std::uint64_t>& groups) {
  double width[3];
  for (int k = 0; k < 3; ++k) width[k] = std::max(region.hi[k] - region.lo[k], 0.0);
  // No more than ~64 cells per box: finer cells only cost memory and list traffic.
  const double budget = 64.0 * static_cast<double>(std::max<std::size_t>(boxes.size(), 1));
  const double volume =
      std::max(width[0], cell) * std::max(width[1], cell) * std::max(width[2], cell);
  cell = std::max(cell, std::cbrt(volume / budget));
  int n[3];
  for (int k = 0; k < 3; ++k) {
    n[k] = cell > 0 ? std::clamp(static_cast<int>(width[k] / cell), 1, 1 << 15) : 1;
    origin_[k] = region.empty() ? 0.0 : region.lo[k];
    inverse_cell_[k] = width[k] > 0 ? n[k] / width[k] : 0.0;
  }
  nx_ = n[0];
  ny_ = n[1];
  nz_ = n[2];
  const std::size_t cells =
      static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * static_cast<std::size_t>(nz_);
  if (boxes.size() > item_bits)
    throw Error(ExitCode::internal, "the collision search grid holds at most " +
                                        std::to_string(item_bits) + " boxes, not " +
                                        std::to_string(boxes.size()));
  // Counting sort: sizes, offsets, then the items in place.
  start_.assign(cells + 1, 0);
  ranges_.resize(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    int lo[3], hi[3];
    cell_range(boxes[k], lo, hi);
    ranges_[k] = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
    for (int l = lo[2]; l <= hi[2]; ++l)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) ++start_[index(i, j, l) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  entry_start_.resize(boxes.size() + 1);
  entry_of_.resize(items_.size());
  std::uint32_t entries = 0;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const auto& r = ranges_[k];
    const auto item = static_cast<std::uint32_t>(k);
    entry_start_[k] = entries;
    for (int l = r[2]; l <= r[5]; ++l)
      for (int j = r[1]; j <= r[4]; ++j)
        for (int i = r[0]; i <= r[3]; ++i) {
          const std::uint32_t at = fill[index(i, j, l)]++;
          items_[at] = item | (i == r[0] ? first_x : 0u) | (j == r[1] ? first_y : 0u) |
                       (l == r[2] ? first_z : 0u);
          entry_of_[entries++] = at;
        }
  }
  entry_start_[boxes.size()] = entries;
  entry_groups_.resize(groups.empty() ? 0 : items_.size());
  if (!groups.empty())
    for (std::size_t k = 0; k < boxes.size(); ++k)
      for (std::uint32_t e = entry_start_[k]; e < entry_start_[k + 1]; ++e)
        entry_groups_[entry_of_[e]] = groups[k];
  inserted_.assign(boxes.size(), 0);
  overflow_of_.assign(cells, 0);
  overflow_.clear();
  seen_.assign(std::max(seen_.size(), boxes.size()), 0);
  stamp_ = 0;
}

void CellGrid::cell_range(const Box3& box, int lo[3], int hi[3]) const {
  const int n[3] = {nx_, ny_, nz_};
  for (int k = 0; k < 3; ++k) {
    // Clamp in floating point first: boxes far outside the region land on the border cells.
    const double a = std::clamp((box.lo[k] - origin_[k]) * inverse_cell_[k], 0.0, n[k] - 1.0);
    const double b = std::clamp((box.hi[k] - origin_[k]) * inverse_cell_[k], 0.0, n[k] - 1.0);
    lo[k] = static_cast<int>(a);
    hi[k] = static_cast<int>(b);
  }
}

void CellGrid::stamp_bulk(std::uint32_t item) {
  for (std::uint32_t n = entry_start_[item]; n < entry_start_[item + 1]; ++n)
    items_[entry_of_[n]] |= stamped;
}

void CellGrid::insert(std::uint32_t item, const Box3& box) {
  if (item >= seen_.size()) seen_.resize(item + 1, 0);
  if (item >= inserted_.size()) inserted_.resize(item + 1, 0);
  const bool bulk = item < ranges_.size();
  if (!inserted_[item]) {
    inserted_[item] = 1;
    if (bulk) stamp_bulk(item);
  }
  const std::array<int, 6> r = bulk ? ranges_[item] : std::array<int, 6>{};
  int lo[3], hi[3];
  cell_range(box, lo, hi);
  for (int l = lo[2]; l <= hi[2]; ++l)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        // Only where it is not listed yet: a moonlet hit many times covers the same cells.
        // A bulk item's cells are the box of its range.
        if (bulk && r[0] <= i && i <= r[3] && r[1] <= j && j <= r[4] && r[2] <= l && l <= r[5])
          continue;
        const std::size_t c = index(i, j, l);
        if (overflow_of_[c] == 0) {
          overflow_.emplace_back();
          overflow_of_[c] = static_cast<std::uint32_t>(overflow_.size());
        }
        std::vector<std::uint32_t>& more = overflow_[overflow_of_[c] - 1];
        if (std::find(more.begin(), more.end(), item) == more.end()) more.push_back(item);
      }
}

}  // namespace ringpatch::collide
