// ringpatch/collide/cell_grid.hpp — the candidate search of the collision predictor: axis-aligned
// boxes (a sphere swept along its straight drift path, Perrine (2011) §2.1) binned in a uniform
// 3-D grid (a ring is tens of radii thick: columns of the patch plane would hold whole stacks of
// particles). A box is listed in every cell it overlaps, so two boxes that overlap
// share a cell whatever their sizes: a 100 m moonlet among 1 m particles is listed in many cells,
// and the search never depends on a neighbour count (pkdgrav's n_smooth) that can miss a partner.
// Cells outside the grid are clamped to its border, so boxes that grow during the drift (after a
// collision) are still found.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "ringpatch/core/vector.hpp"

namespace ringpatch::collide {

struct Box3 {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);

  bool empty() const { return !(lo[0] <= hi[0]); }
  // The larger of the two sides in the patch plane (x, y).
  double horizontal_extent() const { return std::max(hi[0] - lo[0], hi[1] - lo[1]); }
  bool overlaps(const Box3& b) const {
    return lo[0] <= b.hi[0] && b.lo[0] <= hi[0] && lo[1] <= b.hi[1] && b.lo[1] <= hi[1] &&
           lo[2] <= b.hi[2] && b.lo[2] <= hi[2];
  }
  bool contains(const Box3& b) const {
    return lo[0] <= b.lo[0] && lo[1] <= b.lo[1] && lo[2] <= b.lo[2] && b.hi[0] <= hi[0] &&
           b.hi[1] <= hi[1] && b.hi[2] <= hi[2];
  }
  void include(const Box3& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Box3 shifted(const Vec3& d) const { return {lo + d, hi + d}; }
  Box3 grown(double by) const { return {lo.array() - by, hi.array() + by}; }
  // The box of a sphere of radius `radius` moving from a to b.
  static Box3 swept(const Vec3& a, const Vec3& b, double radius) {
    return {a.cwiseMin(b).array() - radius, a.cwiseMax(b).array() + radius};
  }
};

// Items (small integers naming boxes held by the caller) binned by the extent of their boxes:
// the bulk in one compressed array (built at once by counting), later insertions (boxes that
// changed during the drift) in per-cell overflow lists.
class CellGrid {
 public:
  // A grid over `region` with cells of about `cell` metres (at most ~64 cells per box), holding
  // item k in every cell boxes[k] overlaps.
  // Items may come in groups (`groups`, empty or one per box; `lone` for an item of none) whose
  // members never pair: for_each_later passes over them without calling f.
  static constexpr std::uint64_t lone = ~std::uint64_t{0};
  void build(const Box3& region, double cell, const std::vector<Box3>& boxes,
             const std::vector<std::uint64_t>& groups = {});
  // Lists `item` in every cell `box` overlaps (items may be listed again; queries report once).
  void insert(std::uint32_t item, const Box3& box);
  // Calls f(item) once for every item listed in a cell that `box` overlaps. The caller tests the
  // boxes themselves; f must not change the grid.
  template <class F>
  void for_each_near(const Box3& box, F&& f) {
    ++stamp_;
    const std::uint32_t* start = start_.data();
    const std::uint32_t* items = items_.data();
    const bool any_overflow = !overflow_.empty();
    for_each_cell(box, [&](std::size_t c, std::uint32_t need) {
      for (std::uint32_t k = start[c], end = start[c + 1]; k < end; ++k) {
        const std::uint32_t entry = items[k];
        if (entry & stamped)
          visit(entry & item_bits, f);
        else if ((entry & need) == need)
          f(entry & item_bits);
      }
      if (!any_overflow) return;
      const std::uint32_t more = overflow_of_[c];
      if (more != 0)
        for (std::uint32_t item : overflow_[more - 1]) visit(item, f);
    });
  }

  // As for_each_near, on the grid as built (no insertions yet), for the items after `item` not
  // of its group: each pair of bulk items once. A cell lists its items in increasing order (the
  // build's counting sort): it is read from its end down to `item`; the groups are read beside
  // the entries, so an item of the same group costs no look-up by the caller.
  template <class F>
  void for_each_later(const Box3& box, std::uint32_t item, F&& f) const {
    // The item's group: that of its first entry (every bulk item has one).
    const std::uint64_t group =
        entry_groups_.empty() ? lone : entry_groups_[entry_of_[entry_start_[item]]];
    const std::uint64_t* groups = group == lone ? nullptr : entry_groups_.data();
    const std::uint32_t* start = start_.data();
    const std::uint32_t* items = items_.data();
    for_each_cell(box, [&](std::size_t c, std::uint32_t need) {
      for (const std::uint32_t* k = items + start[c + 1]; k-- > items + start[c];) {
        if ((*k & item_bits) <= item) break;
        if ((*k & need) != need || (groups && groups[k - items] == group)) continue;
        f(*k & item_bits);
      }
    });
  }

 private:
  // Calls g(cell, need) for every cell `box` overlaps, in z, y, x order. A bulk item is met first
  // in the lowest cell it shares with the box: along each axis the box's first cell or the
  // item's own. So a cell past the box's first along an axis reports only items that begin there
  // along it (`need`: the first-cell flags an entry must carry) — the same calls, in the same
  // order, as stamping every item, without reading the stamps.
  template <class G>
  void for_each_cell(const Box3& box, G&& g) const {
    int lo[3], hi[3];
    cell_range(box, lo, hi);
    for (int l = lo[2]; l <= hi[2]; ++l)
      for (int j = lo[1]; j <= hi[1]; ++j) {
        const std::uint32_t row = (l != lo[2] ? first_z : 0u) | (j != lo[1] ? first_y : 0u);
        for (int i = lo[0]; i <= hi[0]; ++i) g(index(i, j, l), row | (i != lo[0] ? first_x : 0u));
      }
  }
  // A bulk entry: the item in the low bits; flags saying the cell is the item's first along x, y
  // or z; `stamped` once the item was inserted again (its cells are then no longer a box, and
  // its visits are told apart by stamps, like those of the overflow lists).
  static constexpr std::uint32_t first_x = 1u << 28, first_y = 1u << 29, first_z = 1u << 30,
                                 stamped = 1u << 31, item_bits = first_x - 1;
  template <class F>
  void visit(std::uint32_t item, F& f) {
    if (seen_[item] == stamp_) return;
    seen_[item] = stamp_;
    f(item);
  }
  void cell_range(const Box3& box, int lo[3], int hi[3]) const;
  std::size_t index(int i, int j, int l) const {
    return (static_cast<std::size_t>(l) * static_cast<std::size_t>(ny_) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(i);
  }
  // The bulk entries of `item` switch to stamps (it is about to be listed in more cells).
  void stamp_bulk(std::uint32_t item);
  double origin_[3] = {0, 0, 0};
  double inverse_cell_[3] = {1, 1, 1};
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> start_{0, 0};  // entries of cell c: items_[start_[c], start_[c + 1])
  std::vector<std::uint32_t> items_;
  std::vector<std::uint64_t> entry_groups_;  // the group of each entry of items_ (or none)
  std::vector<std::array<int, 6>> ranges_;   // bulk item k's cells: lo x, y, z, hi x, y, z
  // Where bulk item k's entries are: items_[entry_of_[n]] for n in [entry_start_[k], [k + 1]).
  std::vector<std::uint32_t> entry_start_, entry_of_;
  std::vector<std::uint8_t> inserted_;  // by item: listed again since the build
  // Later insertions: overflow_of_[c] is 1 + the index of cell c's list in overflow_, or 0.
  std::vector<std::uint32_t> overflow_of_{0};
  std::vector<std::vector<std::uint32_t>> overflow_;
  std::vector<std::uint32_t> seen_;
  std::uint32_t stamp_ = 0;
};

}  // namespace ringpatch::collide
