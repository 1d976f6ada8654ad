// src/collide/overlaps.cpp — overlapping pairs and their statistics.
#include "ringpatch/collide/overlaps.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::collide {

double lens_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double small = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return 4.0 / 3.0 * constants::pi * small * small * small;
  const double h = r1 + r2 - d;
  return constants::pi * h * h * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) / (12 * d);
}

void OverlapStats::add(double r1, double r2, double distance) {
  ++count;
  deepest = std::max(deepest, (r1 + r2 - distance) / std::min(r1, r2));
  overlapped_volume += lens_volume(r1, r2, distance);
}

std::vector<OverlapPair> find_overlaps(const KnownSet& known, double now, CellGrid& grid) {
  const auto& movers = known.movers;
  const auto& appearances = known.appearances;
  const ImageGeometry& g = known.images;
  auto centre = [&](const Appearance& a) -> Vec3 {
    return movers[a.mover].at(now) + g.offset(a.image_x, a.image_y) +
           g.velocity_shift(a.image_x) * now;
  };
  std::vector<Box3> boxes(appearances.size());
  Box3 region;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const double r = movers[appearances[k].mover].radius;
    boxes[k] = Box3::swept(centre(appearances[k]), centre(appearances[k]), r);
    region.include(boxes[k]);
  }
  // Cells of a typical diameter; larger spheres sit in several.
  double typical = 0;
  for (const Mover& m : movers) typical += m.radius;
  typical = movers.empty() ? 1.0 : 2 * typical / static_cast<double>(movers.size());
  grid.reset(region, typical, boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k)
    grid.insert(static_cast<std::uint32_t>(k), boxes[k]);
  std::vector<OverlapPair> pairs;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Appearance& self = appearances[k];
    const Mover& p = movers[self.mover];
    grid.for_each_near(boxes[k], [&](std::uint32_t f) {
      const Appearance& other = appearances[f];
      const Mover& q = movers[other.mover];
      if (other.mover == self.mover || p.id > q.id || !(p.local || q.local)) return;
      const Vec3 r = centre(other) - centre(self);
      // Spheres touching to round-off (after a bounce at the end of a drift) do not overlap.
      const double reach = (p.radius + q.radius) * (1 - touching_tolerance);
      if (!(r.squaredNorm() < reach * reach)) return;
      pairs.push_back(
          {self.mover, other.mover, other.image_x - self.image_x, other.image_y - self.image_y, r});
    });
  }
  // The same pair can meet through two pairs of appearances (both near a periodic boundary).
  auto key = [&](const OverlapPair& x) {
    return std::make_tuple(movers[x.a].id, movers[x.b].id, x.image_x, x.image_y);
  };
  std::sort(pairs.begin(), pairs.end(),
            [&](const OverlapPair& x, const OverlapPair& y) { return key(x) < key(y); });
  pairs.erase(
      std::unique(pairs.begin(), pairs.end(),
                  [&](const OverlapPair& x, const OverlapPair& y) { return key(x) == key(y); }),
      pairs.end());
  return pairs;
}

}  // namespace ringpatch::collide
