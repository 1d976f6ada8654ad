// ringpatch/collide/overlaps.hpp — overlapping pairs at one instant (Perrine (2011) §2.3.6): how
// to find them among a known set, and the statistics reported every step (number, deepest
// overlap, overlapped volume fraction).
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/collide/known_set.hpp"

namespace ringpatch::collide {

struct OverlapPair {
  std::uint32_t a, b;    // movers, a with the lower id
  int image_x, image_y;  // of b relative to a
  Vec3 separation;       // centre of b's image minus centre of a
};

struct OverlapStats {
  std::uint64_t count = 0;       // overlapping pairs
  double deepest = 0;            // the largest (R1 + R2 - d) / min(R1, R2)
  double overlapped_volume = 0;  // m^3, the sum of the pairs' lens volumes
  double volume_fraction = 0;    // overlapped_volume / volume of all particles (filled globally)

  void add(double r1, double r2, double distance);
};

// Volume of the intersection of spheres of radii r1, r2 whose centres are `distance` apart.
double lens_volume(double r1, double r2, double distance);

// Relative depth below which touching spheres do not count as overlapping.
inline constexpr double touching_tolerance = 1e-10;

// Every pair of appearances at the movers' current positions (time `now` of the drift) that
// overlaps and involves at least one local mover, each pair once.
std::vector<OverlapPair> find_overlaps(const KnownSet& known, double now, CellGrid& grid);

}  // namespace ringpatch::collide
