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
  // Flat copies of what the inner loop reads, in appearance (memory) order.
  struct Sphere {
    double x, y, z, r;
    std::uint64_t id;
    bool local;
  };
  std::vector<Sphere> spheres(appearances.size());
  Box3 region;
  double typical = 0;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const Mover& m = movers[appearances[k].mover];
    const Vec3 c = centre(appearances[k]);
    spheres[k] = {c[0], c[1], c[2], m.radius, m.id, m.local};
    region.include(Box3::swept(c, c, m.radius));
    typical += m.radius;
  }
  // Cells of a typical diameter; larger spheres sit in several.
  typical = spheres.empty() ? 1.0 : 2 * typical / static_cast<double>(spheres.size());
  auto box = [](const Sphere& s) {
    return Box3{Vec3(s.x - s.r, s.y - s.r, s.z - s.r), Vec3(s.x + s.r, s.y + s.r, s.z + s.r)};
  };
  std::vector<Box3> boxes(spheres.size());
  for (std::size_t k = 0; k < spheres.size(); ++k) boxes[k] = box(spheres[k]);
  grid.build(region, typical, boxes);
  std::vector<OverlapPair> pairs;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const Sphere& p = spheres[k];
    grid.for_each_near(box(p), [&](std::uint32_t f) {
      const Sphere& q = spheres[f];
      if (p.id >= q.id || !(p.local || q.local)) return;  // each pair from its lower id
      const double dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
      // Spheres touching to round-off (after a bounce at the end of a drift) do not overlap.
      const double reach = (p.r + q.r) * (1 - touching_tolerance);
      if (!(dx * dx + dy * dy + dz * dz < reach * reach)) return;
      const Appearance &self = appearances[k], &other = appearances[f];
      pairs.push_back({self.mover, other.mover, other.image_x - self.image_x,
                       other.image_y - self.image_y, Vec3(dx, dy, dz)});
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
