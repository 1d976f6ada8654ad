// ringpatch/collide/known_set.hpp — what one rank knows during a collision search: its own
// particles and copies of other ranks' (ghosts) as Movers, and the Appearances (a mover itself or
// one of its periodic images) through which they can meet; the image geometry of the sheared
// periodic boundaries (docs/physics.md, "Sheared periodic boundaries").
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/collide/cell_grid.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/core/vector.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::collide {

// A particle during the drift. `position` is where it is at drift time `since` (seconds from the
// start of the drift; negative after a backstep); it moves at the constant `velocity` until its
// next event.
struct Mover {
  std::uint64_t id = 0;
  double mass = 0, radius = 0;
  Vec3 position = Vec3::Zero();
  double since = 0;
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();  // space frame
  double momentum_y = 0;
  bool local = true;       // owned by this rank (ghosts are copies)
  std::int32_t owner = 0;  // the rank that owns it
  Box3 envelope;           // where it may go during the drift; leaving it asks for a wider search
  // Members of rigid aggregates (body_model.hpp): the body (its slot in the drift's BodyModel),
  // the member's index in it and the periodic box it sits in relative to the body's COM. A
  // member's `position` and `velocity` are exact at `since` (its body's time); between events it
  // moves on a curved path, which `at` only approximates to first order.
  std::int32_t body = -1, member = -1;
  std::int8_t box_x = 0, box_y = 0;
  std::int64_t aggregate = -1;  // AggregateIDs value (-1 free)

  bool is_member() const { return body >= 0; }
  Vec3 at(double t) const { return position + velocity * (t - since); }
};

// One appearance of a mover in the search: the mover itself (0, 0) or its image in box (i, j).
struct Appearance {
  std::uint32_t mover;
  std::int8_t image_x, image_y;
};

// The geometry of images: offsets at the start of the drift and the shear of radial images.
struct ImageGeometry {
  double lx = 0, ly = 0;
  double shear_offset = 0;  // s(t) at the start of the drift
  double shear_speed = 0;   // (3/2) Omega lx (0 without shear)
  Vec3 offset(int i, int j) const { return {i * lx, j * ly - i * shear_offset, 0.0}; }
  Vec3 velocity_shift(int i) const { return {0.0, -i * shear_speed, 0.0}; }
};

struct KnownSet {
  std::vector<Mover> movers;  // the local ones first
  std::vector<Appearance> appearances;
  ImageGeometry images;
};

// A rigid body's centre of mass at the start of the drift (every rank holds every body's), by
// AggregateIDs value: the frame in which its members' envelopes are joined into one box.
struct BodyCentre {
  std::int64_t id;
  Vec3 centre;
};

struct KnownSetRequest {
  double time = 0;        // start of the drift (sets the shear offset of the images)
  double dt = 0;          // length of the drift (0: particles at rest, for overlap searches)
  double margin = 0;      // envelopes reach this many radii beyond the swept sphere
  bool backward = false;  // envelopes also cover the path over [-dt, 0] (backstep)
  // Per particle (store order) or empty: how far beyond its straight swept sphere a particle may
  // stray (members of rotating aggregates move on curved paths).
  const std::vector<double>* extra_reach = nullptr;
  // Sorted by id, or null: the rigid bodies. A rank then knows each body it meets whole — every
  // member and every particle that can reach any of them — since an event anywhere on a body
  // moves all of it.
  const std::vector<BodyCentre>* bodies = nullptr;
};

// Collective. This rank's particles as movers (same order), then every other rank's particle one
// of whose images' envelopes comes near this rank's (a ghost), and the appearances of all of them
// that can meet this rank's envelopes. With one rank only the periodic images are added.
KnownSet gather_known_set(const parallel::Communicator& comm, const ParticleStore& particles,
                          const Scene& scene, const KnownSetRequest& request);

}  // namespace ringpatch::collide
