// src/collide/known_set.cpp — building a rank's known set: envelopes, interest boxes, ghosts.
//
// A particle's envelope is its sphere swept over the drift and grown by margin radii. A rank's
// interest box bounds its particles' envelopes. Every rank receives each particle that has an
// image whose envelope, grown by its own half-size, reaches the rank's interest box: enough that
// every pair that can touch a local particle is known (while particles stay in their envelopes,
// which the drift checks), plus a band so that the ghosts' own collisions are usually known too
// (collisions.cpp verifies that they were).
#include <algorithm>
#include <limits>

#include "ringpatch/collide/known_set.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::collide {
namespace {

struct GhostMessage {
  ParticleRecord particle;
  std::int32_t owner;
  double extra_reach;  // beyond its straight swept sphere (a member's turn)
};

struct BodyBoxMessage {
  std::uint64_t index;  // in the request's bodies
  double lo[3], hi[3];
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

// Building one rank's known set: the geometry of the request and the ghost exchanges.
class Gather {
 public:
  Gather(const parallel::Communicator& comm, const ParticleStore& particles, const Scene& scene,
         const KnownSetRequest& request, KnownSet& known)
      : comm_(comm),
        particles_(particles),
        request_(request),
        known_(known),
        reach_(scene.has_boundaries() ? 1 : 0),
        start_(request.backward ? -request.dt : 0.0) {
    const ShearedBoundary boundary(scene);
    known.images = {scene.lx, scene.ly, boundary.shear_offset(request.time),
                    boundary.shear_speed()};
    // (The bodies are the same on every rank: all take them or none.)
    if (request.bodies && !request.bodies->empty()) bodies_ = request.bodies;
  }

  // This rank's particles as movers, and the box of their envelopes.
  void add_locals() {
    known_.movers.reserve(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      Mover m = mover_of(particles_.record(i), true, comm_.rank());
      set_envelope(m, extra_of(i));
      interest_.include(m.envelope);
      known_.movers.push_back(m);
    }
    locals_ = known_.movers.size();
  }

  // Collective: the ghosts. A ghost much larger than this rank's particles (a moonlet spanning
  // ranks), or a member of a body, is hit by particles this rank may not know, and every hit
  // changes its later path: the interest box takes in its envelope (its body's: a body this rank
  // holds a member of from the start) and the exchange is repeated, so that its history here is
  // its history. Once: bodies reached only through that widening are completed from their
  // replicated state (BodyOwner::begin_drift) and verified like any ghost, rather than widening
  // again (in a dense ring that would march across the patch).
  void add_ghosts() {
    own_ = interest_;
    if (bodies_) {
      join_body_boxes();
      for (std::size_t k = 0; k < locals_; ++k)
        if (const std::ptrdiff_t b = body_of(known_.movers[k]); b >= 0)
          include_body(interest_, static_cast<std::size_t>(b));
    }
    double largest_local = 0;
    for (std::size_t k = 0; k < locals_; ++k)
      largest_local = std::max(largest_local, known_.movers[k].envelope.horizontal_extent());
    exchange(interest_);
    Box3 wider = interest_;
    for (std::size_t k = locals_; k < known_.movers.size(); ++k) {
      const Mover& m = known_.movers[k];
      if (const std::ptrdiff_t b = body_of(m); b >= 0) {
        include_body(wider, static_cast<std::size_t>(b));
        continue;
      }
      if (m.envelope.horizontal_extent() <= 4 * largest_local) continue;
      for (int i = -reach_; i <= reach_; ++i)
        for (int j = -reach_; j <= reach_; ++j)
          if (reaches(m.envelope, i, j, interest_)) wider.include(image_envelope(m.envelope, i, j));
    }
    const bool widened = !(wider.lo == interest_.lo && wider.hi == interest_.hi);
    if (comm_.any(widened)) {
      interest_ = wider;
      exchange(interest_);
    }
  }

  // Which images of each mover can meet this rank's envelopes: the ghosts' test.
  void add_appearances() {
    for (std::size_t k = 0; k < known_.movers.size(); ++k) {
      const Mover& m = known_.movers[k];
      for (int i = -reach_; i <= reach_; ++i)
        for (int j = -reach_; j <= reach_; ++j)
          if ((i == 0 && j == 0 && m.local) || reaches(m.envelope, i, j, interest_))
            known_.appearances.push_back({static_cast<std::uint32_t>(k),
                                          static_cast<std::int8_t>(i),
                                          static_cast<std::int8_t>(j)});
    }
  }

 private:
  const ImageGeometry& g() const { return known_.images; }
  double extra_of(std::size_t k) const {
    const std::vector<double>* extra = request_.extra_reach;
    return extra && !extra->empty() ? (*extra)[k] : 0.0;
  }
  void set_envelope(Mover& m, double extra) const {
    m.envelope = Box3::swept(m.position + m.velocity * start_,
                             m.position + m.velocity * request_.dt, m.radius)
                     .grown(request_.margin * m.radius)
                     .grown(extra);
  }
  // An image's envelope also slides with the shear while s(t) grows during the drift.
  Box3 image_envelope(const Box3& e, int i, int j) const {
    Box3 b = e.shifted(g().offset(i, j) + g().velocity_shift(i) * start_);
    b.include(e.shifted(g().offset(i, j) + g().velocity_shift(i) * request_.dt));
    return b;
  }
  bool reaches(const Box3& e, int i, int j, const Box3& box) const {
    return image_reaches(e, i, j, box, g(), start_, request_.dt);
  }

  // One exchange of ghosts for this rank's interest box (every rank passes its own).
  void exchange(const Box3& box) {
    const BoxMessage mine{{box.lo[0], box.lo[1], box.lo[2]}, {box.hi[0], box.hi[1], box.hi[2]}};
    const std::vector<BoxMessage> boxes = comm_.exchange(std::vector<std::vector<BoxMessage>>(
        static_cast<std::size_t>(comm_.size()), std::vector<BoxMessage>{mine}));
    std::vector<std::vector<GhostMessage>> outgoing(static_cast<std::size_t>(comm_.size()));
    for (std::size_t k = 0; k < locals_; ++k) {
      const Box3& e = known_.movers[k].envelope;
      for (int r = 0; r < comm_.size(); ++r) {
        if (r == comm_.rank()) continue;
        const BoxMessage& b = boxes[static_cast<std::size_t>(r)];
        const Box3 theirs{Vec3(b.lo[0], b.lo[1], b.lo[2]), Vec3(b.hi[0], b.hi[1], b.hi[2])};
        bool wanted = false;
        for (int i = -reach_; i <= reach_ && !wanted; ++i)
          for (int j = -reach_; j <= reach_ && !wanted; ++j) wanted = reaches(e, i, j, theirs);
        if (wanted)
          outgoing[static_cast<std::size_t>(r)].push_back(
              {particles_.record(k), comm_.rank(), extra_of(k)});
      }
    }
    known_.movers.resize(locals_);
    for (const GhostMessage& m : comm_.exchange(outgoing)) {
      Mover ghost = mover_of(m.particle, false, m.owner);
      set_envelope(ghost, m.extra_reach);
      known_.movers.push_back(ghost);
    }
  }

  // The body (index in the request's) a mover belongs to, or -1.
  std::ptrdiff_t body_of(const Mover& m) const {
    if (!bodies_ || m.aggregate < 0) return -1;
    const auto it =
        std::lower_bound(bodies_->begin(), bodies_->end(), m.aggregate,
                         [](const BodyCentre& c, std::int64_t id) { return c.id < id; });
    return it != bodies_->end() && it->id == m.aggregate ? it - bodies_->begin() : -1;
  }

  // Collective. Every body's box: its members' envelopes (each at its image nearest the COM),
  // joined over all ranks' members.
  void join_body_boxes() {
    std::vector<Box3> mine(bodies_->size());
    for (std::size_t k = 0; k < locals_; ++k) {
      const Mover& m = known_.movers[k];
      const std::ptrdiff_t b = body_of(m);
      if (b < 0) continue;
      const Vec3& centre = (*bodies_)[static_cast<std::size_t>(b)].centre;
      int best_i = 0, best_j = 0;
      double best = std::numeric_limits<double>::infinity();
      for (int i = -reach_; i <= reach_; ++i)
        for (int j = -reach_; j <= reach_; ++j) {
          const double d = (m.position + g().offset(i, j) - centre).squaredNorm();
          if (d < best) {
            best = d;
            best_i = i;
            best_j = j;
          }
        }
      mine[static_cast<std::size_t>(b)].include(image_envelope(m.envelope, best_i, best_j));
    }
    std::vector<BodyBoxMessage> out;
    for (std::size_t b = 0; b < mine.size(); ++b)
      if (!mine[b].empty())
        out.push_back({b,
                       {mine[b].lo[0], mine[b].lo[1], mine[b].lo[2]},
                       {mine[b].hi[0], mine[b].hi[1], mine[b].hi[2]}});
    body_box_.assign(bodies_->size(), Box3{});
    body_included_.assign(bodies_->size(), 0);
    for (const BodyBoxMessage& m : comm_.all_gather(out))
      body_box_[m.index].include(
          Box3{Vec3(m.lo[0], m.lo[1], m.lo[2]), Vec3(m.hi[0], m.hi[1], m.hi[2])});
  }

  // Adds to `box` the image of body b's box nearest this rank's own box (least growth).
  void include_body(Box3& box, std::size_t b) {
    if (body_included_[b] || body_box_[b].empty()) return;
    body_included_[b] = 1;
    Box3 best;
    double best_area = std::numeric_limits<double>::infinity();
    for (int i = -reach_; i <= reach_; ++i)
      for (int j = -reach_; j <= reach_; ++j) {
        Box3 u = own_;
        const Box3 image = image_envelope(body_box_[b], i, j);
        u.include(image);
        const double area = (u.hi[0] - u.lo[0]) * (u.hi[1] - u.lo[1]);
        if (area < best_area) {
          best_area = area;
          best = image;
        }
      }
    box.include(best);
  }

  const parallel::Communicator& comm_;
  const ParticleStore& particles_;
  const KnownSetRequest& request_;
  KnownSet& known_;
  const int reach_;
  const double start_;
  const std::vector<BodyCentre>* bodies_ = nullptr;
  std::size_t locals_ = 0;
  Box3 interest_, own_;
  std::vector<Box3> body_box_;
  std::vector<char> body_included_;
};

}  // namespace

KnownSet gather_known_set(const parallel::Communicator& comm, const ParticleStore& particles,
                          const Scene& scene, const KnownSetRequest& request) {
  KnownSet known;
  Gather gather(comm, particles, scene, request, known);
  gather.add_locals();
  if (comm.size() > 1) gather.add_ghosts();
  gather.add_appearances();
  return known;
}

}  // namespace ringpatch::collide
