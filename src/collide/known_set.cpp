// src/collide/known_set.cpp — building a rank's known set: envelopes, interest boxes, ghosts.
//
// A particle's envelope is its sphere swept over the drift and grown by margin radii. A rank's
// interest box bounds its particles' envelopes. Every rank receives each particle that has an
// image whose envelope, grown by its own half-size, reaches the rank's interest box: enough that
// every pair that can touch a local particle is known (while particles stay in their envelopes,
// which the drift checks), plus a band so that the ghosts' own collisions are usually known too
// (collisions.cpp verifies that they were).
#include <algorithm>

#include "ringpatch/collide/known_set.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::collide {
namespace {

struct GhostMessage {
  ParticleRecord particle;
  std::int32_t owner;
};

struct BoxMessage {
  double lo[3], hi[3];
};

Mover mover_of(const ParticleRecord& r, bool local, int owner) {
  Mover m;
  m.id = r.id;
  m.mass = r.mass;
  m.radius = r.radius;
  m.position = Vec3(r.position[0], r.position[1], r.position[2]);
  m.velocity = Vec3(r.velocity[0], r.velocity[1], r.velocity[2]);
  m.spin = Vec3(r.spin[0], r.spin[1], r.spin[2]);
  m.momentum_y = r.momentum_y;
  m.aggregate = r.aggregate_id;
  m.local = local;
  m.owner = owner;
  return m;
}

// Whether the image in box (i, j) of envelope e, grown by half its larger horizontal side (where
// partners of similar size may be), reaches `box`. The image slides along y at -(3/2) i Omega lx
// over the drift [start, dt]; the radial (x) test comes first, since most envelopes are far from a
// radial boundary.
bool image_reaches(const Box3& e, int i, int j, const Box3& box, const ImageGeometry& g,
                   double start, double dt) {
  const double dx = i * g.lx, dy = g.offset(i, j)[1];
  const double slide = -i * g.shear_speed;
  const double slide_lo = std::min(slide * start, slide * dt);
  const double slide_hi = std::max(slide * start, slide * dt);
  const double half =
      0.5 * std::max(e.hi[0] - e.lo[0], (e.hi[1] - e.lo[1]) + (slide_hi - slide_lo));
  return e.lo[0] + dx - half <= box.hi[0] && box.lo[0] <= e.hi[0] + dx + half &&
         e.lo[1] + dy + slide_lo - half <= box.hi[1] &&
         box.lo[1] <= e.hi[1] + dy + slide_hi + half && e.lo[2] - half <= box.hi[2] &&
         box.lo[2] <= e.hi[2] + half;
}

}  // namespace

KnownSet gather_known_set(const parallel::Communicator& comm, const ParticleStore& particles,
                          const Scene& scene, const KnownSetRequest& request) {
  KnownSet known;
  const ShearedBoundary boundary(scene);
  known.images = {scene.lx, scene.ly, boundary.shear_offset(request.time), boundary.shear_speed()};
  const ImageGeometry& g = known.images;
  const int reach = scene.has_boundaries() ? 1 : 0;
  const double start = request.backward ? -request.dt : 0.0;

  auto set_envelope = [&](Mover& m) {
    m.envelope =
        Box3::swept(m.position + m.velocity * start, m.position + m.velocity * request.dt, m.radius)
            .grown(request.margin * m.radius);
  };
  // An image's envelope also slides with the shear while s(t) grows during the drift.
  auto image_envelope = [&](const Box3& e, int i, int j) {
    Box3 b = e.shifted(g.offset(i, j) + g.velocity_shift(i) * start);
    b.include(e.shifted(g.offset(i, j) + g.velocity_shift(i) * request.dt));
    return b;
  };

  known.movers.reserve(particles.size());
  Box3 interest;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    Mover m = mover_of(particles.record(i), true, comm.rank());
    set_envelope(m);
    if (request.extra_reach && !request.extra_reach->empty())
      m.envelope = m.envelope.grown((*request.extra_reach)[i]);
    interest.include(m.envelope);
    known.movers.push_back(m);
  }

  if (comm.size() > 1) {
    const std::size_t locals = known.movers.size();
    // One exchange of ghosts for this rank's interest box (every rank passes its own).
    auto exchange_ghosts = [&](const Box3& box) {
      const BoxMessage mine{{box.lo[0], box.lo[1], box.lo[2]}, {box.hi[0], box.hi[1], box.hi[2]}};
      const std::vector<BoxMessage> boxes = comm.exchange(std::vector<std::vector<BoxMessage>>(
          static_cast<std::size_t>(comm.size()), std::vector<BoxMessage>{mine}));
      std::vector<std::vector<GhostMessage>> outgoing(static_cast<std::size_t>(comm.size()));
      for (std::size_t k = 0; k < locals; ++k) {
        const Box3& e = known.movers[k].envelope;
        for (int r = 0; r < comm.size(); ++r) {
          if (r == comm.rank()) continue;
          const BoxMessage& b = boxes[static_cast<std::size_t>(r)];
          const Box3 theirs{Vec3(b.lo[0], b.lo[1], b.lo[2]), Vec3(b.hi[0], b.hi[1], b.hi[2])};
          bool wanted = false;
          for (int i = -reach; i <= reach && !wanted; ++i)
            for (int j = -reach; j <= reach && !wanted; ++j)
              wanted = image_reaches(e, i, j, theirs, g, start, request.dt);
          if (wanted)
            outgoing[static_cast<std::size_t>(r)].push_back({particles.record(k), comm.rank()});
        }
      }
      known.movers.resize(locals);
      for (const GhostMessage& m : comm.exchange(outgoing)) {
        Mover ghost = mover_of(m.particle, false, m.owner);
        set_envelope(ghost);
        known.movers.push_back(ghost);
      }
    };
    exchange_ghosts(interest);
    // A ghost much larger than this rank's particles (a moonlet spanning ranks) is hit by
    // particles this rank does not know, and every hit changes its later path: widen the
    // interest box by its envelope and exchange again, so its history here is its history.
    double largest_local = 0;
    for (std::size_t k = 0; k < locals; ++k) {
      const Box3& e = known.movers[k].envelope;
      largest_local = std::max(largest_local, e.horizontal_extent());
    }
    Box3 wider = interest;
    for (std::size_t k = locals; k < known.movers.size(); ++k) {
      const Box3& e = known.movers[k].envelope;
      if (e.horizontal_extent() <= 4 * largest_local) continue;
      for (int i = -reach; i <= reach; ++i)
        for (int j = -reach; j <= reach; ++j)
          if (image_reaches(e, i, j, interest, g, start, request.dt))
            wider.include(image_envelope(e, i, j));
    }
    const bool widened = !(wider.lo == interest.lo && wider.hi == interest.hi);
    if (comm.any(widened)) {
      interest = wider;
      exchange_ghosts(interest);
    }
  }

  // Which images of each mover can meet this rank's envelopes: the ghosts' test.
  for (std::size_t k = 0; k < known.movers.size(); ++k) {
    const Mover& m = known.movers[k];
    for (int i = -reach; i <= reach; ++i)
      for (int j = -reach; j <= reach; ++j)
        if ((i == 0 && j == 0 && m.local) ||
            image_reaches(m.envelope, i, j, interest, g, start, request.dt))
          known.appearances.push_back({static_cast<std::uint32_t>(k), static_cast<std::int8_t>(i),
                                       static_cast<std::int8_t>(j)});
  }
  return known;
}

}  // namespace ringpatch::collide
