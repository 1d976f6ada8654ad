// ringpatch/collide/brute_force.hpp — the reference collision predictor: every pair, and every
// pair with an image in the eight neighbouring (sheared) boxes, tested with the straight-line
// contact time over one drift. O(N^2); the answer the fast candidate search (issue 4) must
// reproduce exactly, and the way tests find "missed" collisions.
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::collide {

struct PredictedContact {
  double time;                        // from the start of the drift
  std::uint64_t first_id, second_id;  // first_id < second_id
  int image_x, image_y;  // the box of the second particle's image (0, 0: the patch itself)
  bool operator==(const PredictedContact&) const = default;
};

// Contacts within [0, dt] of particles drifting from their positions at `time` with their
// velocities, sorted by time (then ids). Images of box (i, j) sit at r + (i lx, j ly - i s(t))
// and move at v - (0, (3/2) i Omega lx, 0), as the sheared boundary says.
std::vector<PredictedContact> brute_force_contacts(const ParticleStore& all, const Scene& scene,
                                                   double time, double dt);

}  // namespace ringpatch::collide
