// ringpatch/collide/brute_force.hpp — the reference collision predictors: every pair, and every
// pair with an image in the eight neighbouring (sheared) boxes, tested with the straight-line
// contact time over one drift. O(N^2); the answers the fast candidate search and the
// event-driven drift must reproduce exactly, and the way tests find "missed" collisions.
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/collide/event_drift.hpp"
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

// The reference event-driven drift: repeatedly the earliest contact among all pairs and their
// images in the eight neighbouring boxes (straight paths from each particle's last event),
// resolved with the same bounce and P_y update as EventDrift. O(N^2) per event. The particles'
// velocities are drift velocities; on return they hold the state at the end of the drift.
// Overlapping pairs that approach bounce at once, as in EventDrift with overlap = "repel".
std::vector<CollisionEvent> brute_force_drift(ParticleStore& all, const Scene& scene, double time,
                                              const DriftSettings& settings);

}  // namespace ringpatch::collide
