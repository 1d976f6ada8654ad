// src/collide/cell_grid.cpp — the uniform grid of the candidate search.
#include "ringpatch/collide/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace ringpatch::collide {

void CellGrid::build(const Box3& region, double cell, const std::vector<Box3>& boxes) {
  const double width[2] = {std::max(region.hi[0] - region.lo[0], 0.0),
                           std::max(region.hi[1] - region.lo[1], 0.0)};
  // No more than ~4 cells per box: finer cells only cost memory and list traffic.
  const double budget = 4.0 * static_cast<double>(std::max<std::size_t>(boxes.size(), 1));
  cell = std::max(cell, std::sqrt(width[0] * width[1] / budget));
  int n[2];
  for (int k = 0; k < 2; ++k) {
    n[k] = cell > 0 ? std::clamp(static_cast<int>(width[k] / cell), 1, 1 << 15) : 1;
    origin_[k] = region.empty() ? 0.0 : region.lo[k];
    inverse_cell_[k] = width[k] > 0 ? n[k] / width[k] : 0.0;
  }
  nx_ = n[0];
  ny_ = n[1];
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  // Counting sort: sizes, offsets, then the items in place.
  start_.assign(cells + 1, 0);
  std::vector<std::array<int, 4>> ranges(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    int lo[2], hi[2];
    cell_range(boxes[k], lo, hi);
    ranges[k] = {lo[0], lo[1], hi[0], hi[1]};
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) ++start_[static_cast<std::size_t>(j) * nx_ + i + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const auto& r = ranges[k];
    for (int j = r[1]; j <= r[3]; ++j)
      for (int i = r[0]; i <= r[2]; ++i)
        items_[fill[static_cast<std::size_t>(j) * nx_ + i]++] = static_cast<std::uint32_t>(k);
  }
  overflow_.clear();
  seen_.assign(std::max(seen_.size(), boxes.size()), 0);
  stamp_ = 0;
}

void CellGrid::cell_range(const Box3& box, int lo[2], int hi[2]) const {
  const int n[2] = {nx_, ny_};
  for (int k = 0; k < 2; ++k) {
    // Clamp in floating point first: boxes far outside the region land on the border cells.
    const double a = std::clamp((box.lo[k] - origin_[k]) * inverse_cell_[k], 0.0, n[k] - 1.0);
    const double b = std::clamp((box.hi[k] - origin_[k]) * inverse_cell_[k], 0.0, n[k] - 1.0);
    lo[k] = static_cast<int>(a);
    hi[k] = static_cast<int>(b);
  }
}

void CellGrid::insert(std::uint32_t item, const Box3& box) {
  if (item >= seen_.size()) seen_.resize(item + 1, 0);
  int lo[2], hi[2];
  cell_range(box, lo, hi);
  for (int j = lo[1]; j <= hi[1]; ++j)
    for (int i = lo[0]; i <= hi[0]; ++i) {
      // Only where it is not listed yet: a moonlet hit many times covers the same cells.
      const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
      const auto first = items_.begin() + start_[c], last = items_.begin() + start_[c + 1];
      if (std::find(first, last, item) != last) continue;
      std::vector<std::uint32_t>& more = overflow_[c];
      if (std::find(more.begin(), more.end(), item) == more.end()) more.push_back(item);
    }
}

}  // namespace ringpatch::collide
