// src/collide/event_drift.cpp — time-ordered prediction and resolution of contacts during the
// drift (see the header for the algorithm).
#include "ringpatch/collide/event_drift.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include <gsl/gsl_poly.h>

#include "ringpatch/aggregate/rigid_impact.hpp"
#include "ringpatch/collide/hard_sphere.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/integrate/leapfrog.hpp"

namespace ringpatch::collide {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser of h + v: a change anywhere changes the whole hash.
  std::uint64_t z = h + 0x9e3779b97f4a7c15ULL + v;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The median x-y extent of the boxes: the grid's cell size (boxes much larger than a cell, such
// as a moonlet's, are listed in many cells; much smaller ones share cells).
double typical_extent(const std::vector<Box3>& boxes) {
  if (boxes.empty()) return 1.0;
  std::vector<double> extent(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) extent[k] = boxes[k].horizontal_extent();
  auto middle = extent.begin() + static_cast<std::ptrdiff_t>(extent.size() / 2);
  std::nth_element(extent.begin(), middle, extent.end());
  return *middle;
}

}  // namespace

// Whether b's appearance in image (ix, iy) relative to a is b's place in a's own body (member
// positions are in the frames of their boxes relative to the COM: the body's own image of b is
// box_b - box_a), rather than a periodic image of the body.
bool EventDrift::same_image_of_body(const Mover& a, const Mover& b, int ix, int iy) {
  return a.body >= 0 && a.body == b.body && ix == b.box_x - a.box_x && iy == b.box_y - a.box_y;
}

bool EventDrift::Later::operator()(const Pending& x, const Pending& y) const {
  return std::tie(x.time, x.first_id, x.second_id, x.image_x, x.image_y, x.kind) >
         std::tie(y.time, y.first_id, y.second_id, y.image_x, y.image_y, y.kind);
}

namespace {

// Squared distance between segments p0-p1 and q0-q1 (Ericson 2005, Real-Time Collision
// Detection §5.1.9).
double segment_distance2(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) return r.squaredNorm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denominator = a * e - b * b;
      s = denominator > 0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + d1 * s) - (q0 + d2 * t)).squaredNorm();
}

}  // namespace

EventDrift::Capsule EventDrift::capsule_of(const Appearance& a, double from, double pad) const {
  const Mover& m = current(a.mover);
  const ImageGeometry& g = settings_->images;
  const double dt = settings_->dt;
  const Vec3 offset = g.offset(a.image_x, a.image_y), shift = g.velocity_shift(a.image_x);
  if (m.is_member()) {
    // A member moves with its body's COM and turns about it: the straight line at the COM's
    // velocity from where it is now, grown by how far the turn can take it (DriftBodies::stray).
    const DriftBody& d = bodies_->bodies[static_cast<std::size_t>(m.body)];
    const Vec3 start = m.position + offset + shift * from;
    const Vec3 velocity = d.body.velocity - g.velocity_shift(m.box_x) + shift;
    return {start, start + velocity * (dt - from),
            m.radius + bodies_->stray(d, static_cast<std::size_t>(m.member), from) + pad};
  }
  return {m.at(from) + offset + shift * from, m.at(dt) + offset + shift * dt, m.radius + pad};
}

bool EventDrift::meet(const Capsule& a, const Capsule& b) {
  // A hair of slack, so that round-off never drops a pair that touches with nothing to spare.
  const double reach = (a.radius + b.radius) * (1 + 1e-9);
  return a.box().overlaps(b.box()) && segment_distance2(a.from, a.to, b.from, b.to) < reach * reach;
}

bool EventDrift::holds(const Capsule& outer, const Capsule& inner) {
  // A capsule is convex: it holds another of a radius no larger if it holds both end spheres.
  const double room = outer.radius - inner.radius;
  return room >= 0 &&
         segment_distance2(inner.from, inner.from, outer.from, outer.to) <= room * room &&
         segment_distance2(inner.to, inner.to, outer.from, outer.to) <= room * room;
}

void EventDrift::add_partner(std::uint32_t a, std::uint32_t b, int ix, int iy) {
  for (const Partner& p : partners_[a])
    if (p.mover == b && p.image_x == ix && p.image_y == iy) return;
  for (std::uint32_t k : {a, b}) {
    const Mover& m = (*movers_)[k];
    if (m.is_member() && partners_.empty(k))
      partnered_of(static_cast<std::uint32_t>(m.body)).push_back(k);
  }
  partners_.push(a, {b, static_cast<std::int8_t>(ix), static_cast<std::int8_t>(iy), 0, false});
  partners_.push(b, {a, static_cast<std::int8_t>(-ix), static_cast<std::int8_t>(-iy), 0, false});
  ++candidates_;
}

void EventDrift::search(std::uint32_t m, double from, bool renew) {
  const double pad = search_pad * (*movers_)[m].radius;
  const std::int32_t body = (*movers_)[m].body;
  for (std::uint32_t n = appearance_start_[m]; n < appearance_start_[m + 1]; ++n) {
    const std::uint32_t k = appearance_list_[n];
    const Appearance& self = appearances_[k];
    // Inside the capsule already listed and searched (a moonlet nudged by a small hit): every
    // partner the new path can reach is already a partner, or finds this one by its own search.
    if (!renew && holds(listed_[k], capsule_of(self, from, 0.0))) continue;
    const Capsule padded = capsule_of(self, from, pad);
    listed_[k] = padded;
    listed_epoch_[m] = 0;  // listed on its own: no longer with its body's listing
    if (body >= 0) mark_loose(m, static_cast<std::uint32_t>(body));
    const Box3 box = padded.box();
    grid_.insert(k, box);
    grid_.for_each_near(box, [&](std::uint32_t f) {
      const Appearance& other = appearances_[f];
      if (other.mover == m) return;
      const int ix = other.image_x - self.image_x, iy = other.image_y - self.image_y;
      // Members of one body never meet, except through a periodic image (which is an error).
      if (body >= 0 && same_image_of_body((*movers_)[m], (*movers_)[other.mover], ix, iy)) return;
      if (!meet(padded, listed_[f])) return;
      add_partner(m, other.mover, ix, iy);
    });
  }
}

void EventDrift::predict(std::uint32_t a, const Partner& partner, std::uint32_t revisions) {
  if (partner.jammed) return;
  std::uint32_t b = partner.mover;
  int ix = partner.image_x, iy = partner.image_y;
  const std::vector<Mover>& movers = *movers_;
  if (movers[a].id > movers[b].id) {  // canonical side: the lower id, so every rank agrees
    std::swap(a, b);
    ix = -ix;
    iy = -iy;
  }
  // Members of one body in its own image never meet (pairs of two bodies that merged): decided
  // before current() places either mover (bodies and boxes are always up to date).
  if (same_image_of_body(movers[a], movers[b], ix, iy)) return;
  const Mover &p = current(a), &q = current(b);
  const ImageGeometry& g = settings_->images;
  const double t0 = std::max(p.since, q.since);
  const Vec3 shift = g.velocity_shift(ix);
  const bool curved = p.is_member() || q.is_member();
  if (curved && p.body == q.body) {
    // The same rigid body through a periodic image: it has grown across the patch.
    const Vec3 r = (q.position - p.position) + g.offset(ix, iy) + shift * t0;
    if (r.norm() < p.radius + q.radius) {
      const DriftBody& d = bodies_->bodies[static_cast<std::size_t>(p.body)];
      throw Error(ExitCode::config, "aggregate " + std::to_string(p.aggregate) + " (" +
                                        std::to_string(d.body.members.size()) + " members, " +
                                        std::to_string(2 * d.body.enclosing_radius) +
                                        " m across) touches its own periodic image (members " +
                                        std::to_string(p.id) + " and " + std::to_string(q.id) +
                                        " through image (" +
                                        std::to_string(ix - q.box_x + p.box_x) + ", " +
                                        std::to_string(iy - q.box_y + p.box_y) +
                                        ")): it spans the patch; enlarge patch.lx and patch.ly");
    }
    return;
  }
  const Motion mp = motion_at(p, t0), mq = motion_at(q, t0);
  const Vec3 r = (mq.position - mp.position) + g.offset(ix, iy) + shift * t0;
  const Vec3 v = (mq.velocity - mp.velocity) + shift;
  const Vec3 curvature = mq.acceleration - mp.acceleration;
  const double reach = p.radius + q.radius, gap = r.squaredNorm() - reach * reach;
  const double rv = r.dot(v), v2 = v.squaredNorm();
  const bool closing = approaching(r, v);
  double t = 0;
  Outcome kind = Outcome::bounce;
  if (curved && gap >= 0) {
    // Members of rotating bodies: |r + v t + q t^2 / 2| = reach (Perrine (2011) §2.2, §2.3.5),
    // the quadratic by default, the full quartic on request (docs/physics.md, "Collisions").
    const double a2 = v2 + r.dot(curvature), horizon = settings_->dt - t0;
    if (!closing && a2 >= 0) return;  // receding and not curving back
    double tau = std::numeric_limits<double>::infinity();
    if (bodies_->quartic) {
      const double c[5] = {gap, 2 * rv, a2, v.dot(curvature), 0.25 * curvature.squaredNorm()};
      double z[8];
      gsl_poly_complex_workspace* w = gsl_poly_complex_workspace_alloc(5);
      const int status = gsl_poly_complex_solve(c, 5, w, z);
      gsl_poly_complex_workspace_free(w);
      if (status == 0)
        for (int k = 0; k < 4; ++k)
          if (std::abs(z[2 * k + 1]) <= 1e-9 * std::abs(z[2 * k]) && z[2 * k] >= 0)
            tau = std::min(tau, z[2 * k]);
    } else if (std::abs(a2) * horizon < 1e-12 * std::abs(rv)) {
      if (rv < 0) tau = gap / (-2 * rv);
    } else {
      const double disc = 4 * rv * rv - 4 * a2 * gap;
      if (disc < 0) return;
      const double qq = -0.5 * (2 * rv + std::copysign(std::sqrt(disc), rv));
      for (double root : {qq / a2, qq != 0 ? gap / qq : -1.0})
        if (root >= 0) tau = std::min(tau, root);  // 0: touching and closing now
    }
    if (!(tau <= horizon)) return;
    t = t0 + tau;
  } else if (!closing) {
    return;              // receding, or sliding past at a contact left by a bounce
  } else if (gap < 0) {  // overlapping already (Perrine (2011) §2.3.6)
    const bool fresh = versions_[a] == 0 && versions_[b] == 0;
    if (settings_->overlap == OverlapStrategy::backstep && fresh && v2 > 0 && !curved) {
      // The earlier root of |r + v t| = reach: when the pair touched, moving back on its path.
      const double root = std::sqrt(rv * rv - v2 * gap);
      const double back = rv < 0 ? gap / (-rv + root) : (-rv - root) / v2;
      t = back >= -settings_->dt ? t0 + back : t0;
      kind = back >= -settings_->dt ? Outcome::backstep : Outcome::overlap_bounce;
    } else {
      // Approaching while overlapping (or touching to round-off): bounce now, never pass through.
      t = t0;
      kind = Outcome::overlap_bounce;
    }
  } else {
    const auto contact = contact_time(r, v, reach);
    if (!contact) return;
    t = t0 + *contact;
    if (t > settings_->dt) return;
  }
  queue_.push_back({t, p.id, q.id, a, b, static_cast<std::int8_t>(ix), static_cast<std::int8_t>(iy),
                    versions_[a], versions_[b], kind, revisions});
  std::push_heap(queue_.begin(), queue_.end(), Later{});
}

void EventDrift::record(std::uint32_t m, double time, std::uint64_t partner, Outcome kind) {
  if (!settings_->keep_histories) return;
  const Mover& mover = current(m);
  const std::int64_t previous = last_record_[m];
  std::uint64_t h = previous >= 0 ? records_[static_cast<std::size_t>(previous)].hash : mover.id;
  h = mix(h, bits(time));
  h = mix(h, partner);
  h = mix(h, static_cast<std::uint64_t>(kind));
  for (int k = 0; k < 3; ++k) h = mix(h, bits(mover.velocity[k]));
  for (int k = 0; k < 3; ++k) h = mix(h, bits(mover.position[k]));
  last_record_[m] = static_cast<std::int64_t>(records_.size());
  records_.push_back({time, h, previous});
}

EventDrift::Partner* EventDrift::pair_of(const Pending& e) {
  for (Partner& partner : partners_[e.a])
    if (partner.mover == e.b && partner.image_x == e.image_x && partner.image_y == e.image_y)
      return &partner;
  return nullptr;
}

double EventDrift::restitution_of(Partner* pair, double normal_speed, double collapsed) {
  // Inelastic collapse guard (the "TC model" of Luding & McNamara 1998): a pair that has
  // already collided collapse_limit times in this step bounces with `collapsed` instead.
  const bool collapsing = pair && pair->collisions++ >= collapse_limit;
  return collapsing ? collapsed : settings_->restitution(normal_speed);
}

void EventDrift::resolve(const Pending& e) {
  std::vector<Mover>& movers = *movers_;
  const DriftSettings& s = *settings_;
  if (bodies_ && (bodies_->rules.enabled || movers[e.a].is_member() || movers[e.b].is_member())) {
    resolve_with_bodies(e);
    return;
  }
  Mover &p = movers[e.a], &q = movers[e.b];
  const double t = e.time;
  p.position = p.at(t);
  p.since = t;
  q.position = q.at(t);
  q.since = t;
  const Vec3 shift = s.images.velocity_shift(e.image_x);
  const Vec3 r = (q.position - p.position) + s.images.offset(e.image_x, e.image_y) + shift * t;
  const double distance = r.norm();
  const Vec3 n = distance > 0 ? Vec3(r / distance) : Vec3::UnitX();
  const Vec3 frame_spin = s.hill ? Vec3(0, 0, s.omega) : Vec3::Zero();
  const Sphere sp{p.mass, p.radius, p.velocity, p.spin};
  const Sphere sq{q.mass, q.radius, q.velocity + shift, q.spin};
  const double normal_speed = std::abs(contact_velocity(sp, sq, n, frame_spin).dot(n));
  const double eps_n = restitution_of(pair_of(e), normal_speed);
  const Bounce bounced = bounce(sp, sq, n, eps_n, s.eps_t, frame_spin);
  const double shear = shear_rate();
  const EnergyShare before{s.energy_ledger
                               ? random_energy(p.mass, p.position, p.velocity, shear) +
                                     random_energy(q.mass, q.position, q.velocity, shear)
                               : 0.0,
                           0.0};
  p.velocity += bounced.dv1;
  q.velocity += bounced.dv2;
  p.spin += bounced.dspin1;
  q.spin += bounced.dspin2;
  if (s.energy_ledger)
    enter(LedgerKind::free_bounce, e.a, before,
          {random_energy(p.mass, p.position, p.velocity, shear) +
               random_energy(q.mass, q.position, q.velocity, shear),
           0.0});
  for (Mover* m : {&p, &q}) {
    // Perrine (2011) eq. (2.2): P_y consistent with the new drift velocity from here on.
    m->momentum_y = s.hill ? momentum_y_after_event(m->velocity[0], m->velocity[1], m->position[0],
                                                    t, s.dt, s.omega)
                           : m->velocity[1];
    if (m->local && !m->envelope.contains(Box3::swept(m->position, m->at(s.dt), m->radius)))
      envelope_exceeded_ = true;
  }
  ++versions_[e.a];
  ++versions_[e.b];
  record(e.a, t, q.id, e.kind);
  record(e.b, t, p.id, e.kind);
  events_.push_back({t, p.id, q.id, normal_speed, e.kind, e.image_x, e.image_y});
  event_movers_.push_back({e.a, e.b});
  search(e.a, t);
  search(e.b, t);
  // The pair's own entries (every image) are predicted once, from a's side.
  for (const Partner& partner : partners_[e.a]) predict(e.a, partner);
  for (const Partner& partner : partners_[e.b])
    if (partner.mover != e.a) predict(e.b, partner);
}

void EventDrift::adjust_overlaps() {
  // Perrine (2011) §2.3.6 "adjust position": move each overlapping pair apart along the line of
  // centres until it just touches (the centre of mass stays put), one pass in id order.
  std::vector<Mover>& movers = *movers_;
  const DriftSettings& s = *settings_;
  struct Pair {
    std::uint64_t first_id, second_id;
    std::uint32_t a;
    Partner partner;
  };
  std::vector<Pair> pairs;
  for (std::uint32_t a = 0; a < movers.size(); ++a)
    for (const Partner& p : partners_[a])
      if (movers[a].id < movers[p.mover].id)
        pairs.push_back({movers[a].id, movers[p.mover].id, a, p});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return std::tie(x.first_id, x.second_id, x.partner.image_x, x.partner.image_y) <
           std::tie(y.first_id, y.second_id, y.partner.image_x, y.partner.image_y);
  });
  std::vector<std::uint32_t> moved;
  for (const Pair& pair : pairs) {
    Mover &p = movers[pair.a], &q = movers[pair.partner.mover];
    // Not for aggregates: moving one member would push it into its own body (§2.3.6).
    if (p.is_member() || q.is_member()) continue;
    const Vec3 r =
        (q.position - p.position) + s.images.offset(pair.partner.image_x, pair.partner.image_y);
    const double distance = r.norm(), reach = p.radius + q.radius;
    if (!(distance < reach)) continue;
    const Vec3 n = distance > 0 ? Vec3(r / distance) : Vec3::UnitX();
    const double total = p.mass + q.mass, depth = reach - distance;
    p.position -= (q.mass / total) * depth * n;
    q.position += (p.mass / total) * depth * n;
    for (Mover* m : {&p, &q}) {
      if (s.hill)
        m->momentum_y = momentum_y_after_event(m->velocity[0], m->velocity[1], m->position[0], 0,
                                               s.dt, s.omega);
      if (m->local && !m->envelope.contains(Box3::swept(m->position, m->at(s.dt), m->radius)))
        envelope_exceeded_ = true;
    }
    record(pair.a, 0, q.id, Outcome::adjust);
    record(pair.partner.mover, 0, p.id, Outcome::adjust);
    events_.push_back(
        {0.0, p.id, q.id, 0.0, Outcome::adjust, pair.partner.image_x, pair.partner.image_y});
    event_movers_.push_back({pair.a, pair.partner.mover});
    moved.push_back(pair.a);
    moved.push_back(pair.partner.mover);
  }
  for (std::uint32_t m : moved) search(m, 0);
}

void EventDrift::run(std::vector<Mover>& movers, const std::vector<Appearance>& appearances,
                     const DriftSettings& settings) {
  movers_ = &movers;
  settings_ = &settings;
  bodies_ = settings.bodies;
  const std::size_t n = movers.size();
  appearances_ = appearances;
  partners_.reset(n);
  appearance_start_.assign(n + 1, 0);
  for (const Appearance& a : appearances_) ++appearance_start_[a.mover + 1];
  for (std::size_t m = 0; m < n; ++m) appearance_start_[m + 1] += appearance_start_[m];
  appearance_list_.resize(appearances_.size());
  {
    std::vector<std::uint32_t> fill(appearance_start_.begin(), appearance_start_.end() - 1);
    for (std::size_t k = 0; k < appearances_.size(); ++k)
      appearance_list_[fill[appearances_[k].mover]++] = static_cast<std::uint32_t>(k);
  }
  versions_.assign(n, 0);
  touch_stamp_.assign(n, 0);
  touch_epoch_ = 0;
  listed_epoch_.assign(n, 0);
  synced_.assign(n, 0);  // members start where their bodies place them (state 0)
  body_state_.assign(bodies_ ? bodies_->bodies.size() : 0, 0);
  next_state_ = 0;
  listings_.assign(bodies_ ? bodies_->bodies.size() : 0, Listing{});
  body_stamp_.clear();
  body_kept_.clear();
  next_epoch_ = 1;
  last_record_.assign(n, -1);
  records_.clear();
  events_.clear();
  event_movers_.clear();
  queue_.clear();
  envelope_exceeded_ = false;
  candidates_ = 0;
  ledger_ = EnergyLedger{};
  ledger_stamp_.assign(n, 0);
  ledger_body_stamp_.assign(bodies_ ? bodies_->bodies.size() : 0, 0);
  ledger_epoch_ = 0;
  own_inertia_.clear();

  std::vector<Box3> boxes(appearances_.size());
  listed_.resize(appearances_.size());
  Box3 region;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    // Members with the pad of a search: their bodies start listed (Listing), so that even the
    // first event on a body needs no search of its members.
    const Mover& m = movers[appearances_[k].mover];
    listed_[k] = capsule_of(appearances_[k], 0, m.is_member() ? search_pad * m.radius : 0.0);
    boxes[k] = listed_[k].box();
    region.include(boxes[k]);
  }
  partnered_.assign(bodies_ ? bodies_->bodies.size() : 0, {});
  loose_.assign(bodies_ ? bodies_->bodies.size() : 0, {});
  in_loose_.assign(n, 0);
  member_curvature_.assign(n, Vec3::Zero());
  if (bodies_)
    for (std::uint32_t b = 0; b < bodies_->bodies.size(); ++b) {
      const DriftBody& d = bodies_->bodies[b];
      if (!d.alive) continue;
      start_listing(b, 0.0);
      const Vec3 w = d.body.patch_spin(bodies_->frame_rate);
      for (std::size_t k = 0; k < d.movers.size(); ++k)
        member_curvature_[d.movers[k]] = w.cross(w.cross(Vec3(d.body.arm(k))));
    }
  grid_.build(region, typical_extent(boxes), boxes);
  // Each pair of boxes from the lower id's side; ids and each appearance's place in its body (the
  // body and its image box there) copied so the loop stays in cache. Members of one body in its
  // own image are most of a member's neighbours: they are passed over before the capsule test.
  struct Place {
    std::uint64_t id;
    std::int32_t body;
    std::int32_t box_x, box_y;
  };
  std::vector<Place> places(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Appearance& a = appearances_[k];
    const Mover& m = movers[a.mover];
    places[k] = {m.id, m.body, m.box_x - a.image_x, m.box_y - a.image_y};
  }
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Box3 box = boxes[k];
    const Place self_place = places[k];
    grid_.for_each_near(box, [&](std::uint32_t f) {
      const Place& other_place = places[f];
      // same_image_of_body: b - a = box_b - box_a, with each appearance's image taken out.
      if (other_place.id <= self_place.id ||
          (self_place.body >= 0 && other_place.body == self_place.body &&
           other_place.box_x == self_place.box_x && other_place.box_y == self_place.box_y) ||
          !box.overlaps(boxes[f]) || !meet(listed_[k], listed_[f]))
        return;
      const Appearance &self = appearances_[k], &other = appearances_[f];
      const int ix = other.image_x - self.image_x, iy = other.image_y - self.image_y;
      add_partner(self.mover, other.mover, ix, iy);
    });
  }
  if (settings.energy_ledger) {
    const EnergyShare start = drift_energy(0.0);
    ledger_.start_free = start.free;
    ledger_.start_members = start.members;
    ledger_.start_internal = start.internal;
  }
  if (settings.overlap == OverlapStrategy::adjust) adjust_overlaps();
  for (std::uint32_t a = 0; a < n; ++a)
    for (const Partner& p : partners_[a])
      if (movers[a].id < movers[p.mover].id) predict(a, p);
  while (!queue_.empty()) {
    std::pop_heap(queue_.begin(), queue_.end(), Later{});
    const Pending e = queue_.back();
    queue_.pop_back();
    if (versions_[e.a] != e.version_a || versions_[e.b] != e.version_b) continue;
    resolve(e);
    if (events_.size() > event_limit_per_mover * n + 100000) {
      const CollisionEvent& last = events_.back();
      throw Error(
          ExitCode::internal,
          "the collision drift resolved " + std::to_string(events_.size()) + " events among " +
              std::to_string(n) + " particles in one step without ending (last: particles " +
              std::to_string(last.first) + " and " + std::to_string(last.second) +
              " at drift time " + std::to_string(last.time) + " s); please report this state");
    }
  }
  if (bodies_) finish_bodies();
  if (settings.energy_ledger) {
    const EnergyShare end = drift_energy(settings.dt);
    ledger_.end_free = end.free;
    ledger_.end_members = end.members;
    ledger_.end_internal = end.internal;
    ledger_.drifts = 1;
  }
}

// ---- The energy ledger (energy_ledger.hpp) ----

EventDrift::EnergyShare EventDrift::energy_of(const std::uint32_t* set, std::size_t count,
                                              double t) {
  ++ledger_epoch_;
  EnergyShare share;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t k = set[i];
    if (ledger_stamp_[k] == ledger_epoch_) continue;
    ledger_stamp_[k] = ledger_epoch_;
    const Mover& m = (*movers_)[k];  // free movers as they are; members through their body
    if (!m.is_member()) {
      share.free += random_energy(m.mass, m.at(t), m.velocity, shear_rate());
      continue;
    }
    const auto b = static_cast<std::size_t>(m.body);
    if (ledger_body_stamp_.size() <= b) ledger_body_stamp_.resize(bodies_->bodies.size(), 0);
    if (ledger_body_stamp_[b] == ledger_epoch_) continue;
    ledger_body_stamp_[b] = ledger_epoch_;
    add_body_energy(static_cast<std::uint32_t>(b), share);
  }
  return share;
}

void EventDrift::add_body_energy(std::uint32_t b, EnergyShare& share) {
  const DriftBody& d = bodies_->bodies[b];
  if (own_inertia_.size() <= b) own_inertia_.resize(bodies_->bodies.size(), {0, 0.0});
  std::pair<std::size_t, double>& cached = own_inertia_[b];
  if (cached.first != d.body.members.size()) cached = {d.body.members.size(), own_inertia(d.body)};
  const double internal =
      internal_random_energy(d.body, shear_rate(), bodies_->frame_rate, cached.second);
  share.internal += internal;
  share.members +=
      random_energy(d.body.mass, d.body.centre, d.body.velocity, shear_rate()) + internal;
}

void EventDrift::enter(LedgerKind kind, std::uint32_t first, const EnergyShare& before,
                       const EnergyShare& after) {
  if (!(*movers_)[first].local) return;  // counted by the rank of the lower id, as the events
  const auto k = static_cast<std::size_t>(kind);
  ++ledger_.events[k];
  ledger_.free[k] += after.free - before.free;
  ledger_.members[k] += after.members - before.members;
  ledger_.internal[k] += after.internal - before.internal;
}

EventDrift::EnergyShare EventDrift::drift_energy(double t) {
  EnergyShare share;
  for (const Mover& m : *movers_)
    if (m.local && !m.is_member())
      share.free += random_energy(m.mass, m.at(t), m.velocity, shear_rate());
  if (bodies_)
    for (std::uint32_t b = 0; b < bodies_->bodies.size(); ++b)
      if (bodies_->bodies[b].alive) add_body_energy(b, share);
  return share;
}

// ---- Rigid aggregates (Perrine (2011) §2.2, §2.3.5; drift_bodies.hpp) ----

EventDrift::Motion EventDrift::motion_at(const Mover& m, double t) const {
  if (!m.is_member()) return {m.at(t), m.velocity, Vec3::Zero()};
  // The centripetal acceleration of the rigid rotation: Richardson et al. (2009)'s q, computed
  // when the mover was placed (place: the body's arm and patch spin at the mover's time).
  const Vec3& q = member_curvature_[static_cast<std::size_t>(&m - movers_->data())];
  const double tau = t - m.since;
  return {m.position + m.velocity * tau + 0.5 * tau * tau * q, m.velocity + tau * q, q};
}

void EventDrift::body_changed(std::uint32_t b) {
  if (body_state_.size() <= b) body_state_.resize(b + 1, 0);
  body_state_[b] = ++next_state_;
}

const Mover& EventDrift::current(std::uint32_t k) const {
  Mover& m = (*movers_)[k];
  if (!m.is_member()) return m;
  const auto b = static_cast<std::size_t>(m.body);
  if (synced_[k] == body_state_[b]) return m;
  place(m, bodies_->bodies[b]);
  synced_[k] = body_state_[b];
  return m;
}

void EventDrift::place(Mover& m, const DriftBody& d) const {
  const auto k = static_cast<std::size_t>(&m - movers_->data());
  const Vec3 arm = d.body.arm(static_cast<std::size_t>(m.member));
  const Vec3 space_spin = d.body.space_spin();
  const Vec3 patch_spin = space_spin - Vec3(0, 0, bodies_->frame_rate);
  m.position = d.body.centre + arm - image_at(m.box_x, m.box_y, d.since);
  m.velocity = d.body.velocity + patch_spin.cross(arm) - settings_->images.velocity_shift(m.box_x);
  m.spin = space_spin;
  m.since = d.since;
  member_curvature_[k] = patch_spin.cross(patch_spin.cross(arm));
}

void EventDrift::move_to(std::uint32_t mover, double t) {
  Mover& m = (*movers_)[mover];
  if (m.is_member()) {
    bodies_->advance(static_cast<std::uint32_t>(m.body), t);
    body_changed(static_cast<std::uint32_t>(m.body));
  } else {
    m.position = m.at(t);
    m.since = t;
  }
}

double EventDrift::exact_gap(const Pending& e, double t) const {
  // Where each sphere really is at t: bodies integrated from their current state (on copies).
  auto centre = [&](const Mover& m) -> Vec3 {
    if (!m.is_member()) return m.at(t);
    const DriftBody& d = bodies_->bodies[static_cast<std::size_t>(m.body)];
    aggregate::RigidBody attitude;  // orientation and spin only: no members copied
    attitude.moments = d.body.moments;
    attitude.orientation = d.body.orientation;
    attitude.spin = d.body.spin;
    bodies_->rotation->advance(attitude, t - d.since, Vec3::Zero(), bodies_->frame_rate);
    return d.body.centre + d.body.velocity * (t - d.since) +
           attitude.orientation * d.body.members[static_cast<std::size_t>(m.member)].offset -
           image_at(m.box_x, m.box_y, t);
  };
  const Mover &p = (*movers_)[e.a], &q = (*movers_)[e.b];
  const Vec3 r = centre(q) - centre(p) + image_at(e.image_x, e.image_y, t);
  return r.norm() - (p.radius + q.radius);
}

void EventDrift::resolve_with_bodies(const Pending& e) {
  std::vector<Mover>& movers = *movers_;
  const DriftSettings& s = *settings_;
  DriftBodies& bodies = *bodies_;
  // A pair still meeting after twice the guard's count in this step is jammed between others
  // (a sphere squeezed between two closing bodies: each plastic contact moves the heavy bodies
  // only by m/M, so the events would run to ~M/m per decade of speed). It is left to overlap for
  // the rest of the step; the census counts it and the overlap strategy separates it.
  // The pair's entry (its counters) stays put until the searches at the end add partners.
  Partner* pair = pair_of(e);
  if (pair && pair->collisions >= 2 * collapse_limit) {
    // Counted once per pair, and on both sides never predicted again in this step: predicting
    // it again after every event on its bodies would only queue events that do nothing.
    pair->jammed = true;
    for (Partner& mirror : partners_[e.b])
      if (mirror.mover == e.a && mirror.image_x == -e.image_x && mirror.image_y == -e.image_y)
        mirror.jammed = true;
    ++bodies.jammed;
    return;
  }
  double t = e.time;
  const bool curved = movers[e.a].is_member() || movers[e.b].is_member();
  if (curved && bodies.refine && e.kind == Outcome::bounce) {
    // Perrine (2011) §2.3.6 footnote 5: the predicted time is only as good as the expansion;
    // revise it on the exact paths (bodies integrated on copies) until the spheres just touch.
    const double reach = movers[e.a].radius + movers[e.b].radius, tolerance = 1e-8 * reach;
    const double g = exact_gap(e, t);
    if (g > tolerance && e.revisions < max_revisions) {
      // Not touching yet: predict again from the exact state at t.
      ++bodies.refinements;
      move_to(e.a, t);
      move_to(e.b, t);
      for (const Partner& partner : partners_[e.a])
        if (partner.mover == e.b && partner.image_x == e.image_x && partner.image_y == e.image_y)
          predict(e.a, partner, e.revisions + 1);
      return;
    }
    if (g < -tolerance) {
      // Overlapping: bracket between the pair's last exact time and t (Illinois false position).
      double lo = std::max(current(e.a).since, current(e.b).since), hi = t;
      double g_lo = exact_gap(e, lo), g_hi = g;
      if (g_lo > 0) {
        ++bodies.refinements;
        int side = 0;
        for (int k = 0; k < 40 && g_lo > tolerance; ++k) {
          const double mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
          const double g_mid = exact_gap(e, mid);
          if (g_mid >= 0) {
            lo = mid;
            g_lo = g_mid;
            if (side == -1) g_hi *= 0.5;
            side = -1;
          } else {
            hi = mid;
            g_hi = g_mid;
            if (side == 1) g_lo *= 0.5;
            side = 1;
          }
        }
        t = lo;  // touching to the tolerance, never overlapping
      }
    }
  }
  move_to(e.a, t);
  move_to(e.b, t);
  Mover &p = current(e.a), &q = current(e.b);
  const Vec3 shift = s.images.velocity_shift(e.image_x);
  const Vec3 r = (q.position - p.position) + s.images.offset(e.image_x, e.image_y) + shift * t;
  const double distance = r.norm();
  const Vec3 n = distance > 0 ? Vec3(r / distance) : Vec3::UnitX();
  // The rigid body (or free sphere) on each side, with the contact point's velocity.
  auto side = [&](const Mover& m, const Vec3& to_contact, const Vec3& velocity_shift) {
    aggregate::ImpactBody body;
    if (!m.is_member()) {
      body.mass = m.mass;
      body.arm = to_contact;
      body.point_velocity = m.velocity + velocity_shift;
      return body;
    }
    const DriftBody& d = bodies.bodies[static_cast<std::size_t>(m.body)];
    body.mass = d.body.mass;
    body.inverse_inertia = d.body.inverse_inertia();
    body.arm = d.body.arm(static_cast<std::size_t>(m.member)) + to_contact;
    body.point_velocity =
        m.velocity + d.body.patch_spin(bodies.frame_rate).cross(to_contact) + velocity_shift;
    return body;
  };
  aggregate::ImpactBody bp = side(p, p.radius * n, Vec3::Zero());
  aggregate::ImpactBody bq = side(q, -q.radius * n, shift);
  const double un = (bq.point_velocity - bp.point_velocity).dot(n);
  if (!(un < 0)) {
    ++bodies.misses;  // the exact paths do not meet here (the expansion's error)
    return;
  }
  const double normal_speed = -un;
  const double scale = bodies.rules.scale(p.mass, p.radius, q.mass, q.radius);
  const double impact_speed =
      bodies.rules.impact_speed(q.velocity + shift - p.velocity, normal_speed);
  const bool bonded = p.is_member() || q.is_member();
  std::vector<std::uint32_t> touched{e.a, e.b};
  // The energy ledger: the pair's bodies (or spheres) before; after, every mover touched.
  const LedgerKind contact = p.is_member() && q.is_member()   ? LedgerKind::body_body
                             : p.is_member() || q.is_member() ? LedgerKind::free_body
                                                              : LedgerKind::free_bounce;
  const EnergyShare energy_before =
      s.energy_ledger ? energy_of(touched.data(), touched.size(), t) : EnergyShare{};
  std::vector<std::uint32_t> fresh;  // movers to search afresh (liberate)
  Outcome kind = e.kind;
  auto add = [&](const std::vector<std::uint32_t>& more) {
    touched.insert(touched.end(), more.begin(), more.end());
  };
  // Bodies whose motion changed: which of their members are touched is decided below, once it is
  // known whether their listings hold.
  std::vector<std::uint32_t> moved_bodies;
  auto add_body = [&](std::uint32_t b) { moved_bodies.push_back(b); };
  // pair_decisions = "once_per_step": a pair sticks or breaks at its first impact of the step;
  // touching again within the step (a sliding contact, or the freed member against its old
  // neighbours) it bounces, so a member freed by a grazing hit cannot re-stick and be freed again
  // at one instant. "every_contact" (Perrine (2011) §2.2) decides each contact by the limits; the
  // jammed-pair guard above still ends such a cycle.
  const bool decides =
      bodies.rules.enabled && (bodies.rules.every_contact || !(pair && pair->settled));
  if (pair && decides) pair->settled = true;
  if (decides && impact_speed < bodies.rules.merge_limit * scale) {
    kind = Outcome::merge;
    add_body(merge(e.a, e.b, e.image_x, e.image_y, t));
  } else {
    if (decides && bonded && impact_speed > bodies.rules.frag_limit * scale) {
      kind = Outcome::liberation;
      if (p.is_member()) add(liberate(e.a, t, fresh));
      if (q.is_member()) add(liberate(e.b, t, fresh));
    }
    // A sphere wedged in a body's pocket touches several members at once; bouncing elastically
    // (the guard of the hard-sphere drift, or Borderies below v*) it would rattle there forever
    // at one instant. Past the guard's count the contact is plastic: resting contact.
    const double eps_n = restitution_of(pair, normal_speed, 0.0);
    if (!p.is_member() && !q.is_member()) {
      const Vec3 frame_spin = s.hill ? Vec3(0, 0, s.omega) : Vec3::Zero();
      const Sphere sp{p.mass, p.radius, p.velocity, p.spin};
      const Sphere sq{q.mass, q.radius, q.velocity + shift, q.spin};
      const Bounce bounced = bounce(sp, sq, n, eps_n, s.eps_t, frame_spin);
      p.velocity += bounced.dv1;
      q.velocity += bounced.dv2;
      p.spin += bounced.dspin1;
      q.spin += bounced.dspin2;
    } else {
      // Frictionless non-central impact (Perrine (2011) §2.2, Richardson et al. 2009).
      if (kind == e.kind) kind = Outcome::rigid_bounce;
      current(e.a);  // a liberation re-assembled their bodies
      current(e.b);
      bp = side(p, p.radius * n, Vec3::Zero());
      bq = side(q, -q.radius * n, shift);
      const aggregate::Impulse j = aggregate::rigid_impact(bp, bq, n, eps_n);
      auto apply = [&](Mover& m, const Vec3& dv, const Vec3& dspin) {
        if (!m.is_member()) {
          m.velocity += dv;
          return;
        }
        const auto b = static_cast<std::uint32_t>(m.body);
        aggregate::RigidBody& body = bodies.bodies[b].body;
        body.velocity += dv;
        body.spin = body.orientation.transpose() * (body.space_spin() + dspin);
        body_changed(b);  // members follow when read (current)
        add_body(b);
      };
      apply(p, j.dv1, j.dspin1);
      apply(q, j.dv2, j.dspin2);
    }
  }
  if (s.energy_ledger)
    enter(kind == Outcome::merge        ? LedgerKind::merge
          : kind == Outcome::liberation ? LedgerKind::liberation
                                        : contact,
          e.a, energy_before, energy_of(touched.data(), touched.size(), t));
  // Bookkeeping of every mover whose path changed: P_y (eq. (2.2)), envelope, history, events.
  // Each mover once (a stamp per mover, in the order first touched: no sort of a body's members).
  ++touch_epoch_;
  std::size_t kept = 0;
  for (std::uint32_t k : touched)
    if (touch_stamp_[k] != touch_epoch_) {
      touch_stamp_[k] = touch_epoch_;
      touched[kept++] = k;
    }
  touched.resize(kept);
  // The bodies whose COM velocity may have changed are those of the touched members (each once,
  // by a stamp), and their members' stray per metre of arm (DriftBodies::turn).
  std::vector<std::uint32_t> changed_bodies;
  body_stamp_.resize(bodies.bodies.size(), 0);
  body_turn_.resize(bodies.bodies.size(), 0.0);
  for (std::uint32_t k : touched)
    if (movers[k].is_member()) {
      const auto b = static_cast<std::uint32_t>(movers[k].body);
      if (body_stamp_[b] == touch_epoch_) continue;
      body_stamp_[b] = touch_epoch_;
      changed_bodies.push_back(b);
    }
  body_moved_.resize(bodies.bodies.size(), 0);
  for (std::uint32_t b : moved_bodies) {
    body_moved_[b] = touch_epoch_;
    if (body_stamp_[b] == touch_epoch_) continue;
    body_stamp_[b] = touch_epoch_;
    changed_bodies.push_back(b);
  }
  body_kept_.resize(bodies.bodies.size(), 0);
  for (std::uint32_t b : changed_bodies) {
    aggregate::RigidBody& body = bodies.bodies[b].body;
    body.momentum_y = s.hill ? momentum_y_after_event(body.velocity[0], body.velocity[1],
                                                      body.centre[0], t, s.dt, s.omega)
                             : body.velocity[1];
    body_turn_[b] = bodies.turn(bodies.bodies[b], t);
    if (still_listed(b, t)) body_kept_[b] = touch_epoch_;
  }
  // The members of the bodies that moved. When the listing holds (and no histories are kept), a
  // listed member without partners has no prediction to renew and a path inside its listed
  // capsule and envelope: nothing to do. So only the members with partners and those outside
  // the listing are touched: O(surface) per event instead of O(members).
  auto take = [&](std::uint32_t k) {
    if (touch_stamp_[k] == touch_epoch_) return;
    touch_stamp_[k] = touch_epoch_;
    touched.push_back(k);
  };
  for (std::uint32_t b : changed_bodies) {
    if (body_moved_[b] != touch_epoch_) continue;
    const bool listed =
        !s.keep_histories && body_kept_[b] == touch_epoch_ && listings_[b].within_envelopes;
    if (!listed) {
      for (std::uint32_t k : bodies.bodies[b].movers) take(k);
      continue;
    }
    for (std::uint32_t k : partnered_of(b)) take(k);
    for (std::uint32_t k : loose_of(b))
      if (listed_epoch_[k] != listings_[b].epoch) take(k);
  }
  for (std::uint32_t k : touched) {
    const Mover& as_listed = movers[k];
    if (as_listed.is_member() && !s.keep_histories) {
      // Listed with its body, whose listing holds: its path lies in its listed capsule, which
      // lies in its envelope (Listing::within_envelopes); members' P_y is unused (their body's
      // is). Only its predictions are out of date: O(1), without reading its state.
      const auto b = static_cast<std::size_t>(as_listed.body);
      if (body_kept_[b] == touch_epoch_ && listings_[b].within_envelopes &&
          listed_epoch_[k] == listings_[b].epoch) {
        ++versions_[k];
        continue;
      }
    }
    Mover& m = current(k);
    m.momentum_y = s.hill ? momentum_y_after_event(m.velocity[0], m.velocity[1], m.position[0], t,
                                                   s.dt, s.omega)
                          : m.velocity[1];
    if (m.local) {
      double stray = 0;
      Vec3 end = m.at(s.dt);
      if (m.is_member()) {
        const DriftBody& d = bodies.bodies[static_cast<std::size_t>(m.body)];
        stray = d.body.arm(static_cast<std::size_t>(m.member)).norm() *
                body_turn_[static_cast<std::size_t>(m.body)];
        end = m.position + (d.body.velocity - s.images.velocity_shift(m.box_x)) * (s.dt - t);
      }
      if (!m.envelope.contains(Box3::swept(m.position, end, m.radius + stray)))
        envelope_exceeded_ = true;
    }
    ++versions_[k];
    record(k, t, k == e.a ? q.id : p.id, kind);
  }
  events_.push_back({t, p.id, q.id, normal_speed, kind, e.image_x, e.image_y});
  event_movers_.push_back({e.a, e.b});
  // A member whose new path stays inside the capsule it was listed with has every partner it
  // can reach (a big body barely changes when it is hit); only pairs across a split are new.
  std::sort(fresh.begin(), fresh.end());
  search_touched(touched, changed_bodies, fresh, t);
  // A pair of two touched movers is predicted once, from the side of the lower mover index
  // (predict computes it from the lower id's side either way): ~10% fewer predictions.
  for (std::uint32_t k : touched)
    for (const Partner& partner : partners_[k])
      if (partner.mover > k || touch_stamp_[partner.mover] != touch_epoch_) predict(k, partner);
}

std::uint32_t EventDrift::merge(std::uint32_t a, std::uint32_t b, int ix, int iy, double t) {
  // The host is the larger body of the pair (a's on a tie), or a's new body when both are free;
  // everything joins it in its own frame: the guest side sits in the box
  // K = box_host + (image of the guest seen from the host) - box_guest of that frame (Perrine
  // (2011) §2.3.2 without position #2). The host's members keep their indices and boxes; the
  // guest's are appended (aggregate::absorb: O(1) sums, one 3x3 product per member).
  std::vector<Mover>& movers = *movers_;
  DriftBodies& bodies = *bodies_;
  const double omega = bodies.frame_rate;
  auto size_of = [&](const Mover& m) {
    return m.is_member() ? bodies.bodies[static_cast<std::size_t>(m.body)].movers.size() : 1;
  };
  const bool a_hosts = size_of(movers[a]) >= size_of(movers[b]);
  const std::uint32_t h = a_hosts ? a : b, g = a_hosts ? b : a;
  const int rx = a_hosts ? ix : -ix, ry = a_hosts ? iy : -iy;
  const Mover &host = movers[h], &guest = movers[g];
  const int kx = host.box_x + rx - guest.box_x, ky = host.box_y + ry - guest.box_y;
  const Vec3 offset = image_at(kx, ky, t), vshift = settings_->images.velocity_shift(kx);
  const std::int64_t id = host.is_member() && guest.is_member()
                              ? std::min(host.aggregate, guest.aggregate)
                              : (host.is_member() ? host.aggregate : bodies.next_id++);
  auto join = [&](std::uint32_t k, int box_x, int box_y, std::uint32_t slot, std::size_t index) {
    Mover& m = movers[k];
    m.body = static_cast<std::int32_t>(slot);
    m.member = static_cast<std::int32_t>(index);
    m.box_x = static_cast<std::int8_t>(box_x);
    m.box_y = static_cast<std::int8_t>(box_y);
    m.aggregate = id;
    bodies.bodies[slot].movers.push_back(k);
  };
  std::uint32_t slot;
  if (!host.is_member()) {  // two free spheres (then a hosts): a new body
    slot = static_cast<std::uint32_t>(bodies.bodies.size());
    bodies.bodies.emplace_back();
    const aggregate::MemberState first{host.id,       host.mass,     host.radius,
                                       host.position, host.velocity, host.spin};
    const aggregate::MemberState second{
        guest.id,  guest.mass, guest.radius, guest.position + offset, guest.velocity + vshift,
        guest.spin};
    DriftBody& made = bodies.bodies[slot];
    made.body = aggregate::assemble({first, second}, omega, id);
    made.since = t;
    made.alive = true;
    join(h, 0, 0, slot, 0);
    join(g, kx, ky, slot, 1);
    for (std::uint32_t k : {h, g}) joined(k, slot);
    body_changed(slot);
    ++bodies.merges;
    return slot;
  }
  slot = static_cast<std::uint32_t>(host.body);
  DriftBody& merged = bodies.bodies[slot];
  // The host keeps its listing, carried onto the merged body (the guest's members are not in it
  // and are searched on their own until the body is listed again).
  const Vec3 centre_before = merged.body.centre;
  const Mat3 orientation_before = merged.body.orientation;
  merged.body.id = id;
  if (!guest.is_member()) {
    aggregate::absorb(merged.body,
                      {guest.id, guest.mass, guest.radius, guest.position + offset,
                       guest.velocity + vshift, guest.spin},
                      omega);
    join(g, kx, ky, slot, merged.movers.size());
    joined(g, slot);
  } else {
    DriftBody& other = bodies.bodies[static_cast<std::size_t>(guest.body)];
    aggregate::RigidBody moved = std::move(other.body);
    moved.centre += offset;
    moved.velocity += vshift;
    aggregate::absorb(merged.body, moved, omega);
    other.alive = false;
    const std::vector<std::uint32_t> guests = std::move(other.movers);
    other.movers.clear();
    for (std::uint32_t k : loose_of(static_cast<std::uint32_t>(guest.body))) in_loose_[k] = 0;
    loose_of(static_cast<std::uint32_t>(guest.body)).clear();
    partnered_of(static_cast<std::uint32_t>(guest.body)).clear();
    for (std::uint32_t k : guests) {
      join(k, movers[k].box_x + kx, movers[k].box_y + ky, slot, merged.movers.size());
      joined(k, slot);
    }
  }
  listing_of(slot) =
      carried(listing_of(slot), centre_before, orientation_before, merged.body, 0, 0, t);
  merged.since = t;
  body_changed(slot);
  ++bodies.merges;
  return slot;
}

std::vector<std::uint32_t> EventDrift::liberate(std::uint32_t mover, double t,
                                                std::vector<std::uint32_t>& fresh) {
  // The member leaves with its rigid-body velocity and the body's spin; the rest of the body
  // falls into its connected groups or stays one body (aggregates.remainder, aggregate::break_up).
  std::vector<Mover>& movers = *movers_;
  DriftBodies& bodies = *bodies_;
  const auto slot = static_cast<std::uint32_t>(movers[mover].body);
  const std::uint64_t state = body_state_[slot];  // the freed leave from the old body's places
  // Moved out (no copy of its members): the slot is reused below, and is dead until then.
  const DriftBody old = std::move(bodies.bodies[slot]);
  bodies.bodies[slot].alive = false;
  const Listing previous = listing_of(slot);
  for (std::uint32_t k : loose_of(slot)) in_loose_[k] = 0;
  loose_of(slot).clear();
  partnered_of(slot).clear();
  ++bodies.liberations;
  aggregate::Breakup parts = aggregate::break_up(
      old.body, {static_cast<std::size_t>(movers[mover].member)}, bodies.frame_rate, bodies.next_id,
      bodies.rules.one_body ? config::Remainder::one_body : config::Remainder::connected_pieces);
  // old.movers[k] is the mover of the old body's member k (the members' movers keep their
  // positions: synced at t).
  // Pairs across the split were never partners: every freed member and every part but the
  // largest (the one that keeps the old id) is searched afresh; the largest part's pairs with
  // them are found from their side.
  for (std::size_t p = 0; p < parts.parts.size(); ++p)
    if (parts.parts[p].id != old.body.id)
      for (std::size_t k : parts.parts_from[p]) fresh.push_back(old.movers[k]);
  for (std::size_t j = 0; j < parts.freed.size(); ++j) {
    const aggregate::MemberState& freed = parts.freed[j];
    const std::uint32_t index = old.movers[parts.freed_from[j]];
    fresh.push_back(index);
    Mover& m = movers[index];
    if (synced_[index] != state) place(m, old);
    m.body = m.member = -1;
    m.aggregate = -1;
    m.velocity = freed.velocity - settings_->images.velocity_shift(m.box_x);
    m.spin = freed.spin;
    m.box_x = m.box_y = 0;
    listed_epoch_[index] = 0;
  }
  for (std::size_t p = 0; p < parts.parts.size(); ++p) {
    std::uint32_t target = slot;
    if (bodies.bodies[slot].alive) {
      target = static_cast<std::uint32_t>(bodies.bodies.size());
      bodies.bodies.emplace_back();
    }
    DriftBody& d = bodies.bodies[target];
    d.body = std::move(parts.parts[p]);
    // The part that keeps the id keeps the listing; the others are listed afresh.
    listing_of(target) = d.body.id == old.body.id ? carried(previous, old.body.centre,
                                                            old.body.orientation, d.body, 0, 0, t)
                                                  : Listing{};
    d.since = t;
    d.alive = true;
    d.movers.clear();
    for (std::size_t k = 0; k < d.body.members.size(); ++k) {
      const std::uint32_t index = old.movers[parts.parts_from[p][k]];
      Mover& m = movers[index];
      m.body = static_cast<std::int32_t>(target);
      m.member = static_cast<std::int32_t>(k);
      m.aggregate = d.body.id;
      d.movers.push_back(index);
      if (!partners_.empty(index)) partnered_of(target).push_back(index);
      if (listed_epoch_[index] != listing_of(target).epoch) mark_loose(index, target);
    }
    body_changed(target);
  }
  return {old.movers.begin(), old.movers.end()};
}

void EventDrift::finish_bodies() {
  for (std::uint32_t b = 0; b < bodies_->bodies.size(); ++b) {
    if (!bodies_->bodies[b].alive) continue;
    bodies_->advance(b, settings_->dt);
    body_changed(b);
    for (std::uint32_t k : bodies_->bodies[b].movers) current(k);  // every mover exact at dt
  }
}

// ---- Listings of whole bodies (event_drift.hpp: Listing) ----
//
// Member k listed at time T with the body at (C, v, Lambda, turn m) has the capsule from
// P_k(T) along v - shift(box) to the end of the drift, radius R_k + |a_k| m + pad_k. At a later
// t, with the body at (C', v', Lambda', m'), its new capsule starts at P_k(t) with radius
// R_k + |o_k| m'. Both end spheres lie inside the old capsule (EventDrift::holds) when
//   |C' - C - v (t - T)| + |Lambda' - Lambda| |o_k| + |v' - v| (dt - t) <= room
//     = |a_k| m + pad_k - |o_k| m',
// and |a_k| >= |o_k| - |C - listed centre| (re-assemblies move the COM, not the members). So one
// test with the smallest pad and the largest arm (enclosing radius) covers every member.

EventDrift::Listing& EventDrift::listing_of(std::uint32_t body) {
  if (listings_.size() <= body) listings_.resize(body + 1);
  return listings_[body];
}

std::vector<std::uint32_t>& EventDrift::partnered_of(std::uint32_t body) {
  if (partnered_.size() <= body) partnered_.resize(body + 1);
  return partnered_[body];
}

std::vector<std::uint32_t>& EventDrift::loose_of(std::uint32_t body) {
  if (loose_.size() <= body) loose_.resize(body + 1);
  return loose_[body];
}

void EventDrift::mark_loose(std::uint32_t mover, std::uint32_t body) {
  if (in_loose_[mover]) return;
  in_loose_[mover] = 1;
  loose_of(body).push_back(mover);
}

void EventDrift::joined(std::uint32_t mover, std::uint32_t body) {
  // Listed with another body or on its own: outside this body's listing.
  if (!partners_.empty(mover)) partnered_of(body).push_back(mover);
  mark_loose(mover, body);
}

void EventDrift::list_body(std::uint32_t b, double t) {
  for (std::uint32_t m : bodies_->bodies[b].movers) search(m, t, true);
  start_listing(b, t);
}

void EventDrift::start_listing(std::uint32_t b, double t) {
  const DriftBody& d = bodies_->bodies[b];
  for (std::uint32_t k : loose_of(b)) in_loose_[k] = 0;
  loose_of(b).clear();
  Listing& listing = listing_of(b);
  listing = {
      next_epoch_++,       t,  d.body.centre, d.body.velocity, d.body.orientation, d.body.centre,
      bodies_->turn(d, t), 0.0};
  double smallest = std::numeric_limits<double>::infinity();
  listing.within_envelopes = true;
  const double round_off = position_round_off(d);
  for (std::uint32_t m : d.movers) {
    listed_epoch_[m] = listing.epoch;
    const Mover& mover = (*movers_)[m];
    smallest = std::min(smallest, mover.radius);
    if (!mover.local || !listing.within_envelopes) continue;
    // Its own place (image (0, 0)): the capsule the envelope test of an event sweeps.
    bool inside = false;
    for (std::uint32_t n = appearance_start_[m]; n < appearance_start_[m + 1]; ++n) {
      const Appearance& a = appearances_[appearance_list_[n]];
      if (a.image_x == 0 && a.image_y == 0)
        inside = mover.envelope.contains(listed_[appearance_list_[n]].box().grown(round_off));
    }
    listing.within_envelopes = inside;
  }
  listing.smallest_pad = search_pad * smallest;
}

double EventDrift::position_round_off(const DriftBody& d) const {
  // Positions are sums of terms up to the patch's size: their round-off, with room to spare.
  const ImageGeometry& g = settings_->images;
  return 1e-9 *
         (d.body.centre.norm() + d.body.enclosing_radius + g.lx + g.ly + std::abs(g.shear_offset));
}

bool EventDrift::still_listed(std::uint32_t b, double t) const {
  if (b >= listings_.size() || listings_[b].epoch == 0) return false;
  const Listing& listing = listings_[b];
  const DriftBody& d = bodies_->bodies[b];
  const double drift =
      (d.body.centre - listing.centre - listing.velocity * (t - listing.time)).norm();
  const double steer = (d.body.velocity - listing.velocity).norm() * (settings_->dt - t);
  // Frobenius norm: a bound on |(Lambda' - Lambda) o| / |o| for any matrices.
  const double turned = (d.body.orientation - listing.orientation).norm();
  const double excess = std::max(0.0, bodies_->turn(d, t) + turned - listing.turn);
  const double recentred = (listing.centre - listing.listed_centre).norm() * listing.turn;
  const double round_off = position_round_off(d);
  return drift + steer + recentred + excess * d.body.enclosing_radius + round_off <=
         listing.smallest_pad;
}

EventDrift::Listing EventDrift::carried(const Listing& listing, const Vec3& centre_before,
                                        const Mat3& orientation_before,
                                        const aggregate::RigidBody& after, int frame_x, int frame_y,
                                        double t) const {
  Listing out = listing;
  if (out.epoch == 0) return out;
  // Into `after`'s frame: there the listed members sit frame boxes further.
  const Vec3 then = image_at(frame_x, frame_y, listing.time);
  out.centre += then;
  out.listed_centre += then;
  out.velocity += settings_->images.velocity_shift(frame_x);
  // A member at C + L o before is at C* + L* o* after: o = L^T (C* - C + L* o*).
  const Mat3 back = out.orientation * orientation_before.transpose();
  out.centre += back * (after.centre - (centre_before + image_at(frame_x, frame_y, t)));
  out.orientation = back * after.orientation;
  return out;
}

void EventDrift::search_touched(const std::vector<std::uint32_t>& touched,
                                const std::vector<std::uint32_t>& bodies,
                                const std::vector<std::uint32_t>& fresh, double t) {
  auto is_fresh = [&](std::uint32_t k) {
    return std::binary_search(fresh.begin(), fresh.end(), k);
  };
  for (std::uint32_t k : touched)
    if (!(*movers_)[k].is_member()) search(k, t, is_fresh(k));
  for (std::uint32_t b : bodies) {  // every member of a touched body is touched
    const DriftBody& d = bodies_->bodies[b];
    if (body_kept_[b] != touch_epoch_) {  // still_listed said no
      list_body(b, t);
      continue;
    }
    // Members that joined since the listing are searched on their own; many: list the body.
    const std::uint64_t epoch = listings_[b].epoch;
    std::size_t loose = 0;
    for (std::uint32_t m : loose_of(b)) loose += listed_epoch_[m] != epoch;
    if (loose > 16 + d.movers.size() / 8) {
      list_body(b, t);
      continue;
    }
    // The loose list grows while its members are searched (they stay loose): by index.
    std::vector<std::uint32_t>& list = loose_of(b);
    for (std::size_t k = 0; k < list.size(); ++k)
      if (listed_epoch_[list[k]] != epoch) search(list[k], t, is_fresh(list[k]));
    ++bodies_->listings_kept;
    if (bodies_->verify_listings)  // tests: the bound's claim, member by member
      for (std::uint32_t m : d.movers)
        for (std::uint32_t n = appearance_start_[m]; n < appearance_start_[m + 1]; ++n) {
          const std::uint32_t a = appearance_list_[n];
          if (!holds(listed_[a], capsule_of(appearances_[a], t, 0.0)))
            ++bodies_->listing_violations;
        }
  }
}

std::vector<OverlapPair> EventDrift::final_overlaps() const {
  const std::vector<Mover>& movers = *movers_;
  const ImageGeometry& g = settings_->images;
  const double dt = settings_->dt;
  std::vector<OverlapPair> out;
  for (std::uint32_t a = 0; a < movers.size(); ++a) {
    const Mover& p = movers[a];
    for (const Partner& partner : partners_[a]) {
      const Mover& q = movers[partner.mover];
      if (p.id > q.id || !(p.local || q.local)) continue;
      const Vec3 r = (q.at(dt) - p.at(dt)) + g.offset(partner.image_x, partner.image_y) +
                     g.velocity_shift(partner.image_x) * dt;
      const double reach = (p.radius + q.radius) * (1 - touching_tolerance);
      if (r.squaredNorm() < reach * reach)
        out.push_back({a, partner.mover, partner.image_x, partner.image_y, r});
    }
  }
  return out;
}

std::vector<double> EventDrift::influence_times(const std::vector<Mover>& movers) const {
  std::vector<double> influence(movers.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t m = 0; m < movers.size(); ++m)
    if (movers[m].local) influence[m] = settings_->dt;
  // Backwards through the events: a state that fed an event on a path that matters matters too.
  for (std::size_t k = events_.size(); k-- > 0;) {
    const auto [a, b] = event_movers_[k];
    const double t = events_[k].time;
    if (influence[a] >= t || influence[b] >= t) {
      influence[a] = std::max(influence[a], t);
      influence[b] = std::max(influence[b], t);
    }
  }
  return influence;
}

std::uint64_t EventDrift::history_hash(std::uint32_t m, double until) const {
  std::int64_t k = last_record_[m];
  while (k >= 0 && records_[static_cast<std::size_t>(k)].time > until)
    k = records_[static_cast<std::size_t>(k)].previous;
  return k >= 0 ? records_[static_cast<std::size_t>(k)].hash : 0;
}

}  // namespace ringpatch::collide
