// src/collide/event_drift.cpp — time-ordered prediction and resolution of contacts during the
// drift (see the header for the algorithm).
#include "ringpatch/collide/event_drift.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include <gsl/gsl_poly.h>

#include "ringpatch/collide/hard_sphere.hpp"
#include "ringpatch/core/disjoint_sets.hpp"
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
  return BodyPlace::of(a, 0, 0).same_body_image(BodyPlace::of(b, ix, iy));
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
    // velocity from where it is now, grown by how far the turn can take it (its arm times the
    // body's turn).
    const MemberReach reach = bodies_->reach(m, from);
    const Vec3 start = m.position + offset + shift * from;
    const Vec3 velocity = reach.velocity - g.velocity_shift(m.box_x) + shift;
    return {start, start + velocity * (dt - from), m.radius + reach.arm * reach.turn + pad};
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
      bodies_->partnered(k, static_cast<std::uint32_t>(m.body));
  }
  // Due at once; without bodies no prediction is ever kept, and the pair needs no bound.
  const std::uint32_t pair = bodies_ ? kept_.add_pair(side_of(a), side_of(b)) : 0;
  partners_.push(a,
                 {b, pair, static_cast<std::int8_t>(ix), static_cast<std::int8_t>(iy), 0, false});
  partners_.push(b,
                 {a, pair, static_cast<std::int8_t>(-ix), static_cast<std::int8_t>(-iy), 0, false});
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
    if (body >= 0)  // no longer with its body's listing
      bodies_->listed_alone(m, static_cast<std::uint32_t>(body));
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
  if (curved && p.body == q.body) {  // the same rigid body through a periodic image
    check_own_image(p, q, ix, iy, t0);
    return;
  }
  if (bodies_) kept_.forget(partner.pair);
  // Every way out below leaves the pair due in its bodies' queues (a pair of free movers is in
  // none).
  struct Tally {
    EventDrift* drift;
    std::uint32_t a, b, pair;
    bool queued;
    ~Tally() {
      if (queued)
        drift->kept_.tally(pair, drift->side_of(a), drift->side_of(b), false, drift->touch_epoch_);
    }
  } tally{this, a, b, partner.pair, bodies_ != nullptr && curved};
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
    const double horizon = settings_->dt - t0;
    const double tau = curved_contact(r, v, curvature, gap, closing, horizon);
    if (!(tau <= horizon)) {  // no contact in this drift: how far the pair stays from one
      const double round_off = 1e-9 * (mp.position.norm() + mq.position.norm() +
                                       g.offset(ix, iy).norm() + shift.norm() * settings_->dt);
      kept_.keep(partner.pair, side_of(a), side_of(b),
                 expansion_clearance(r, v, curvature, reach, horizon) - round_off);
      return;
    }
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

double EventDrift::curved_contact(const Vec3& r, const Vec3& v, const Vec3& curvature, double gap,
                                  bool closing, double horizon) const {
  // Members of rotating bodies: |r + v t + q t^2 / 2| = reach (Perrine (2011) §2.2, §2.3.5),
  // the quadratic by default, the full quartic on request (docs/physics.md, "Collisions").
  const double rv = r.dot(v), a2 = v.squaredNorm() + r.dot(curvature);
  double tau = std::numeric_limits<double>::infinity();
  if (!closing && a2 >= 0) return tau;  // receding and not curving back
  if (quartic_) {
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
    if (disc < 0) return tau;
    const double qq = -0.5 * (2 * rv + std::copysign(std::sqrt(disc), rv));
    for (double root : {qq / a2, qq != 0 ? gap / qq : -1.0})
      if (root >= 0) tau = std::min(tau, root);  // 0: touching and closing now
  }
  return tau;
}

void EventDrift::check_own_image(const Mover& p, const Mover& q, int ix, int iy, double t0) const {
  // The same rigid body through a periodic image: it has grown across the patch.
  const ImageGeometry& g = settings_->images;
  const Vec3 shift = g.velocity_shift(ix);
  const Vec3 r = (q.position - p.position) + g.offset(ix, iy) + shift * t0;
  if (r.norm() < p.radius + q.radius) {
    throw Error(ExitCode::config, "aggregate " + std::to_string(p.aggregate) +
                                      bodies_->describe(static_cast<std::uint32_t>(p.body)) +
                                      " touches its own periodic image (members " +
                                      std::to_string(p.id) + " and " + std::to_string(q.id) +
                                      " through image (" + std::to_string(ix - q.box_x + p.box_x) +
                                      ", " + std::to_string(iy - q.box_y + p.box_y) +
                                      ")): it spans the patch; enlarge patch.lx and patch.ly");
  }
}

void EventDrift::record(std::uint32_t m, double time, std::uint64_t partner, Outcome kind) {
  if (!settings_->keep_histories) return;
  // A member's state is its body's (the same bits whichever way the event reached it).
  const Mover& mover = current(m);
  record(m, time, partner, kind,
         mover.is_member() ? body_record(static_cast<std::uint32_t>(mover.body))
                           : std::array<Vec3, 3>{mover.velocity, mover.position, Vec3::Zero()});
}

std::array<Vec3, 3> EventDrift::body_record(std::uint32_t b) const {
  const BodyMotion now = bodies_->motion(b);
  return {now.centre, now.velocity, now.space_spin};
}

void EventDrift::record(std::uint32_t m, double time, std::uint64_t partner, Outcome kind,
                        const std::array<Vec3, 3>& state) {
  const std::int64_t previous = last_record_[m];
  std::uint64_t h =
      previous >= 0 ? records_[static_cast<std::size_t>(previous)].hash : (*movers_)[m].id;
  h = mix(h, bits(time));
  h = mix(h, partner);
  h = mix(h, static_cast<std::uint64_t>(kind));
  for (const Vec3& v : state)
    for (int k = 0; k < 3; ++k) h = mix(h, bits(v[k]));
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
  if (bodies_ && (sticking_ || movers[e.a].is_member() || movers[e.b].is_member())) {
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
  start(movers, appearances, settings);
  Box3 region;
  const std::vector<Box3> boxes = list_capsules(region);
  start_bodies();
  find_pairs(region, boxes);
  if (settings.energy_ledger) {
    const EnergyShare start_share = drift_energy(0.0);
    ledger_.start_free = start_share.free;
    ledger_.start_members = start_share.members;
    ledger_.start_internal = start_share.internal;
  }
  if (settings.overlap == OverlapStrategy::adjust) adjust_overlaps();
  for (std::uint32_t a = 0; a < movers.size(); ++a)
    for (const Partner& p : partners_[a])
      if (movers[a].id < movers[p.mover].id) predict(a, p);
  process_events();
  if (bodies_) finish_bodies();
  if (settings.energy_ledger) {
    const EnergyShare end = drift_energy(settings.dt);
    ledger_.end_free = end.free;
    ledger_.end_members = end.members;
    ledger_.end_internal = end.internal;
    ledger_.drifts = 1;
  }
}

void EventDrift::start(std::vector<Mover>& movers, const std::vector<Appearance>& appearances,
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
  synced_.assign(n, 0);  // members start where their bodies place them (state 0)
  const std::uint32_t body_count = bodies_ ? bodies_->body_count() : 0;
  body_state_.assign(body_count, 0);
  next_state_ = 0;
  body_stamp_.clear();
  body_kept_.clear();
  kept_.start(body_count);
  if (bodies_) bodies_->begin(*this);
  quartic_ = bodies_ && bodies_->quartic();
  refines_ = bodies_ && bodies_->refines();
  sticking_ = bodies_ && bodies_->sticking();
  verifies_ = bodies_ && bodies_->verifies();
  last_record_.assign(n, -1);
  records_.clear();
  start_aggregate_.clear();
  if (settings.keep_histories)
    for (const Mover& m : movers) start_aggregate_.push_back(m.aggregate);
  events_.clear();
  event_movers_.clear();
  queue_.clear();
  envelope_exceeded_ = false;
  candidates_ = 0;
  ledger_ = EnergyLedger{};
  ledger_stamp_.assign(n, 0);
  ledger_body_stamp_.assign(body_count, 0);
  ledger_epoch_ = 0;
}

std::vector<Box3> EventDrift::list_capsules(Box3& region) {
  std::vector<Box3> boxes(appearances_.size());
  listed_.resize(appearances_.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    // Members with the pad of a search: their bodies start listed (BodyModel::start_listing), so
    // that even the first event on a body needs no search of its members.
    const Mover& m = (*movers_)[appearances_[k].mover];
    listed_[k] = capsule_of(appearances_[k], 0, m.is_member() ? search_pad * m.radius : 0.0);
    boxes[k] = listed_[k].box();
    region.include(boxes[k]);
  }
  return boxes;
}

void EventDrift::start_bodies() {
  member_curvature_.assign(movers_->size(), Vec3::Zero());
  const std::uint32_t body_count = bodies_ ? bodies_->body_count() : 0;
  for (std::uint32_t b = 0; b < body_count; ++b) {
    if (!bodies_->alive(b)) continue;
    bodies_->start_listing(b, 0.0);
    kept_.track(b, bodies_->motion(b), body_state_[b], settings_->dt);
    const std::vector<std::uint32_t>& members = bodies_->movers_of(b);
    for (std::size_t k = 0; k < members.size(); ++k)
      member_curvature_[members[k]] = bodies_->curvature(b, k);
  }
}

void EventDrift::find_pairs(const Box3& region, const std::vector<Box3>& boxes) {
  // Members of one body in its own image are most of a member's neighbours: the grid passes
  // over them by their places, read beside its entries. Ids are copied so the loop stays in
  // cache.
  std::vector<std::uint64_t> places(boxes.size()), ids(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Appearance& a = appearances_[k];
    const Mover& m = (*movers_)[a.mover];
    places[k] = BodyPlace::of(m, a.image_x, a.image_y).group();
    ids[k] = m.id;
  }
  grid_.build(region, typical_extent(boxes), boxes, places);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Box3 box = boxes[k];
    const std::uint64_t id = ids[k];
    grid_.for_each_later(box, static_cast<std::uint32_t>(k), [&](std::uint32_t f) {
      // A mover never pairs with its own image.
      if (ids[f] == id || !box.overlaps(boxes[f]) || !meet(listed_[k], listed_[f])) return;
      const Appearance &self = appearances_[k], &other = appearances_[f];
      const int ix = other.image_x - self.image_x, iy = other.image_y - self.image_y;
      add_partner(self.mover, other.mover, ix, iy);
    });
  }
}

void EventDrift::process_events() {
  const std::size_t n = movers_->size();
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
    if (ledger_body_stamp_.size() <= b) ledger_body_stamp_.resize(bodies_->body_count(), 0);
    if (ledger_body_stamp_[b] == ledger_epoch_) continue;
    ledger_body_stamp_[b] = ledger_epoch_;
    add_body_energy(static_cast<std::uint32_t>(b), share);
  }
  return share;
}

void EventDrift::add_body_energy(std::uint32_t b, EnergyShare& share) {
  const BodyEnergy energy = bodies_->energy(b, shear_rate());
  share.internal += energy.internal;
  share.members += energy.members;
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
    for (std::uint32_t b = 0; b < bodies_->body_count(); ++b) {
      if (!bodies_->alive(b)) continue;
      // A body known to several ranks counts on the one holding its lowest-id member.
      if ((*movers_)[bodies_->lowest_member(b)].local) add_body_energy(b, share);
    }
  return share;
}

// ---- Rigid aggregates (Perrine (2011) §2.2, §2.3.5; body_model.hpp) ----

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

void EventDrift::sync(std::uint32_t k) const {
  Mover& m = (*movers_)[k];
  if (!m.is_member()) return;
  const auto b = static_cast<std::size_t>(m.body);
  if (synced_[k] == body_state_[b]) return;
  bodies_->place(m, member_curvature_[k]);
  synced_[k] = body_state_[b];
}

bool EventDrift::is_current(std::uint32_t k) const {
  return synced_[k] == body_state_[static_cast<std::size_t>((*movers_)[k].body)];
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
    return m.is_member() ? bodies_->exact_position(m, t) : m.at(t);
  };
  const Mover &p = (*movers_)[e.a], &q = (*movers_)[e.b];
  const Vec3 r = centre(q) - centre(p) + image_at(e.image_x, e.image_y, t);
  return r.norm() - (p.radius + q.radius);
}

bool EventDrift::jam(const Pending& e, Partner* pair) {
  // A pair still meeting after twice the guard's count in this step is jammed between others
  // (a sphere squeezed between two closing bodies: each plastic contact moves the heavy bodies
  // only by m/M, so the events would run to ~M/m per decade of speed). It is left to overlap for
  // the rest of the step; the census counts it and the overlap strategy separates it.
  // The pair's entry (its counters) stays put until the searches at the end add partners.
  if (!pair || pair->collisions < 2 * collapse_limit) return false;
  // Counted once per pair, and on both sides never predicted again in this step: predicting
  // it again after every event on its bodies would only queue events that do nothing.
  pair->jammed = true;
  for (Partner& mirror : partners_[e.b])
    if (mirror.mover == e.a && mirror.image_x == -e.image_x && mirror.image_y == -e.image_y)
      mirror.jammed = true;
  if ((*movers_)[e.a].local) ++bodies_->counters.jammed;
  return true;
}

bool EventDrift::refine_contact(const Pending& e, double& t) {
  // Perrine (2011) §2.3.6 footnote 5: the predicted time is only as good as the expansion;
  // revise it on the exact paths (bodies integrated on copies) until the spheres just touch.
  const std::vector<Mover>& movers = *movers_;
  const double reach = movers[e.a].radius + movers[e.b].radius, tolerance = 1e-8 * reach;
  const double g = exact_gap(e, t);
  if (g > tolerance && e.revisions < max_revisions) {
    // Not touching yet: predict again from the exact state at t.
    if (movers[e.a].local) ++bodies_->counters.refinements;
    move_to(e.a, t);
    move_to(e.b, t);
    for (const Partner& partner : partners_[e.a])
      if (partner.mover == e.b && partner.image_x == e.image_x && partner.image_y == e.image_y)
        predict(e.a, partner, e.revisions + 1);
    return false;
  }
  if (!(g < -tolerance)) return true;
  // Overlapping: bracket between the pair's last exact time and t (Illinois false position).
  double lo = std::max(current(e.a).since, current(e.b).since), hi = t;
  double g_lo = exact_gap(e, lo), g_hi = g;
  if (!(g_lo > 0)) return true;
  if (movers[e.a].local) ++bodies_->counters.refinements;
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
  return true;
}

void EventDrift::resolve_with_bodies(const Pending& e) {
  Partner* pair = pair_of(e);
  if (jam(e, pair)) return;
  double t = e.time;
  const bool curved = (*movers_)[e.a].is_member() || (*movers_)[e.b].is_member();
  if (curved && refines_ && e.kind == Outcome::bounce && !refine_contact(e, t)) return;
  move_to(e.a, t);
  move_to(e.b, t);
  Mover &p = current(e.a), &q = current(e.b);
  const DriftSettings& s = *settings_;
  const Vec3 shift = s.images.velocity_shift(e.image_x);
  const Vec3 r = (q.position - p.position) + s.images.offset(e.image_x, e.image_y) + shift * t;
  const double distance = r.norm();
  const Vec3 n = distance > 0 ? Vec3(r / distance) : Vec3::UnitX();
  const Assessment assessed = bodies_->assess(p, q, n, shift, pair && pair->settled);
  if (!assessed.closing) {
    if (p.local)
      ++bodies_->counters.misses;  // the exact paths do not meet here (the expansion's error)
    return;
  }
  BodyEvent event{{e.a, e.b}, {}, {}, e.kind};
  // The energy ledger: the pair's bodies (or spheres) before; after, every mover touched.
  const LedgerKind contact = p.is_member() && q.is_member()   ? LedgerKind::body_body
                             : p.is_member() || q.is_member() ? LedgerKind::free_body
                                                              : LedgerKind::free_bounce;
  const EnergyShare energy_before =
      s.energy_ledger ? energy_of(event.touched.data(), event.touched.size(), t) : EnergyShare{};
  react(e, pair, assessed, p, q, n, shift, t, event);
  if (s.energy_ledger)
    enter(event.kind == Outcome::merge        ? LedgerKind::merge
          : event.kind == Outcome::liberation ? LedgerKind::liberation
                                              : contact,
          e.a, energy_before, energy_of(event.touched.data(), event.touched.size(), t));
  finish_event(e, t, assessed.normal_speed, event);
}

void EventDrift::react(const Pending& e, Partner* pair, const Assessment& assessed, Mover& p,
                       Mover& q, const Vec3& n, const Vec3& shift, double t, BodyEvent& event) {
  if (pair && assessed.decides) pair->settled = true;
  // Each event is counted once, by the rank owning its first (lower id) mover.
  const bool counted = p.local;
  if (assessed.decision == Decision::merge) {
    event.kind = Outcome::merge;
    event.moved_bodies.push_back(bodies_->merge(e.a, e.b, e.image_x, e.image_y, t));
    if (counted) ++bodies_->counters.merges;
    return;
  }
  auto add = [&](const std::vector<std::uint32_t>& more) {
    event.touched.insert(event.touched.end(), more.begin(), more.end());
  };
  if (assessed.decision == Decision::liberate) {
    event.kind = Outcome::liberation;
    // The freed members and one member of each remaining part come back; each part's other
    // members are touched through its body (touch_members: its surface when the listing holds).
    auto free_from_body = [&](std::uint32_t m) {
      const std::vector<std::uint32_t> some = bodies_->liberate(m, t, event.fresh);
      if (counted) ++bodies_->counters.liberations;
      add(some);
      for (std::uint32_t k : some)
        if ((*movers_)[k].is_member())
          event.moved_bodies.push_back(static_cast<std::uint32_t>((*movers_)[k].body));
    };
    if (p.is_member()) free_from_body(e.a);
    if (q.is_member()) free_from_body(e.b);
  }
  // A sphere wedged in a body's pocket touches several members at once; bouncing elastically
  // (the guard of the hard-sphere drift, or Borderies below v*) it would rattle there forever
  // at one instant. Past the guard's count the contact is plastic: resting contact.
  const double eps_n = restitution_of(pair, assessed.normal_speed, 0.0);
  if (!p.is_member() && !q.is_member()) {
    const DriftSettings& s = *settings_;
    const Vec3 frame_spin = s.hill ? Vec3(0, 0, s.omega) : Vec3::Zero();
    const Sphere sp{p.mass, p.radius, p.velocity, p.spin};
    const Sphere sq{q.mass, q.radius, q.velocity + shift, q.spin};
    const Bounce bounced = bounce(sp, sq, n, eps_n, s.eps_t, frame_spin);
    p.velocity += bounced.dv1;
    q.velocity += bounced.dv2;
    p.spin += bounced.dspin1;
    q.spin += bounced.dspin2;
    return;
  }
  if (event.kind == e.kind) event.kind = Outcome::rigid_bounce;
  current(e.a);  // a liberation re-assembled their bodies
  current(e.b);
  bodies_->rigid_bounce(p, q, n, shift, eps_n, event.moved_bodies);
}

void EventDrift::finish_event(const Pending& e, double t, double normal_speed, BodyEvent& event) {
  std::vector<std::uint32_t>& touched = event.touched;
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
  const std::vector<std::uint32_t> changed_bodies = bodies_changed_by(event, t);
  touch_members(changed_bodies, touched);
  for (std::uint32_t k : touched) settle_touched(k, e, t, event.kind);
  if (settings_->keep_histories) record_untouched(changed_bodies, e, t, event.kind);
  const std::vector<Mover>& movers = *movers_;
  events_.push_back(
      {t, movers[e.a].id, movers[e.b].id, normal_speed, event.kind, e.image_x, e.image_y});
  event_movers_.push_back({e.a, e.b});
  // A member whose new path stays inside the capsule it was listed with has every partner it
  // can reach (a big body barely changes when it is hit); only pairs across a split are new.
  std::sort(event.fresh.begin(), event.fresh.end());
  search_touched(touched, changed_bodies, event.fresh, t);
  // A pair of two touched movers is predicted once, from the side of the lower mover index
  // (predict computes it from the lower id's side either way): ~10% fewer predictions.
  for (std::uint32_t k : touched)
    for (const Partner& partner : partners_[k])
      if (partner.mover > k || touch_stamp_[partner.mover] != touch_epoch_)
        predict_touched(k, partner);
}

PairSide EventDrift::side_of(std::uint32_t k) const {
  const Mover& m = (*movers_)[k];
  const auto body = static_cast<std::size_t>(m.body);
  const std::uint64_t state =
      m.is_member() && body < body_state_.size() ? body_state_[body] : ~std::uint64_t{0};
  return {k, m.body, state, touch_stamp_[k] == touch_epoch_};
}

void EventDrift::predict_touched(std::uint32_t k, const Partner& partner) {
  const PairSide mine = side_of(k), theirs = side_of(partner.mover);
  if (!kept_.stands(partner.pair, mine, theirs)) {
    predict(k, partner);
    return;
  }
  kept_.tally(partner.pair, mine, theirs, true, touch_epoch_);
  if ((*movers_)[k].local) ++bodies_->counters.predictions_kept;
  if (!verifies_) return;
  // Tests: predict anyway; a queued contact is one the bound spared wrongly. The pair keeps the
  // bound it had, so that the test sees the changes add up as they do without it.
  const KeptPredictions::PairBound kept = kept_.bound(partner.pair);
  const std::size_t queued = queue_.size();
  predict(k, partner);
  if (queue_.size() != queued) ++bodies_->counters.prediction_violations;
  kept_.bound(partner.pair) = kept;
}

void EventDrift::members_due(std::uint32_t b, bool all, std::vector<std::uint32_t>& out) {
  if (all) {  // every pair is visited below and queued again
    kept_.restart(b, touch_epoch_);
    bodies_->members_to_touch(b, true, out);
    return;
  }
  bodies_->members_to_touch(b, false, out);
  const std::size_t from = out.size();
  kept_.take_due(b, out);
  // Members that left the body since they were queued are its no longer.
  const std::vector<Mover>& movers = *movers_;
  out.erase(std::remove_if(
                out.begin() + static_cast<std::ptrdiff_t>(from), out.end(),
                [&](std::uint32_t k) { return movers[k].body != static_cast<std::int32_t>(b); }),
            out.end());
}

void EventDrift::verify_untouched(std::uint32_t b) {
  member_scratch_.clear();
  bodies_->members_to_touch(b, true, member_scratch_);
  const std::vector<Mover>& movers = *movers_;
  for (std::uint32_t k : member_scratch_) {
    if (touch_stamp_[k] == touch_epoch_ || movers[k].body != static_cast<std::int32_t>(b)) continue;
    for (const Partner& partner : partners_[k]) {
      if (partner.jammed || touch_stamp_[partner.mover] == touch_epoch_) continue;
      if (same_image_of_body(movers[k], movers[partner.mover], partner.image_x, partner.image_y))
        continue;
      if (kept_.stands(partner.pair, side_of(k), side_of(partner.mover)))
        ++bodies_->counters.predictions_kept;
      else
        ++bodies_->counters.prediction_violations;
    }
  }
}

std::vector<std::uint32_t> EventDrift::bodies_changed_by(const BodyEvent& event, double t) {
  // The bodies whose COM velocity may have changed are those of the touched members (each once,
  // by a stamp), and their members' stray per metre of arm (BodyModel::turn).
  const std::vector<Mover>& movers = *movers_;
  const std::size_t count = bodies_->body_count();
  std::vector<std::uint32_t> changed;
  body_stamp_.resize(count, 0);
  body_turn_.resize(count, 0.0);
  for (std::uint32_t k : event.touched)
    if (movers[k].is_member()) {
      const auto b = static_cast<std::uint32_t>(movers[k].body);
      if (body_stamp_[b] == touch_epoch_) continue;
      body_stamp_[b] = touch_epoch_;
      changed.push_back(b);
    }
  body_moved_.resize(count, 0);
  for (std::uint32_t b : event.moved_bodies) {
    body_moved_[b] = touch_epoch_;
    if (body_stamp_[b] == touch_epoch_) continue;
    body_stamp_[b] = touch_epoch_;
    changed.push_back(b);
  }
  body_kept_.resize(count, 0);
  for (std::uint32_t b : changed) {
    bodies_->motion_changed(b, t);
    kept_.track(b, bodies_->motion(b), body_state_[b], settings_->dt);
    body_turn_[b] = bodies_->turn(b, t);
    if (bodies_->still_listed(b, t)) body_kept_[b] = touch_epoch_;
  }
  return changed;
}

void EventDrift::touch_members(const std::vector<std::uint32_t>& changed_bodies,
                               std::vector<std::uint32_t>& touched) {
  // The members of the bodies that moved. When the listing holds, a listed member without
  // partners has no prediction to renew and a path inside its listed capsule and envelope:
  // nothing to do. So only the members with partners and those outside the listing are touched:
  // O(surface) per event instead of O(members). With histories (several ranks) the others still
  // take the event into their histories (record_untouched: O(1) each, no prediction).
  //
  // Of the members with partners only those with a pair due are touched (members_due): the
  // others keep their predictions (prediction_bound.hpp) and have no contact queued.
  spared_bodies_.clear();
  for (std::uint32_t b : changed_bodies) {
    if (body_moved_[b] != touch_epoch_) continue;
    const bool listed = body_kept_[b] == touch_epoch_ && bodies_->listing_within_envelopes(b);
    auto take = [&](std::uint32_t k) {
      if (touch_stamp_[k] == touch_epoch_) return;
      touch_stamp_[k] = touch_epoch_;
      touched.push_back(k);
    };
    member_scratch_.clear();
    if (!listed) {
      kept_.restart(b, touch_epoch_);
      for (std::uint32_t k : bodies_->movers_of(b)) take(k);
      continue;
    }
    const bool all = !kept_.spares(b, body_state_[b]);
    members_due(b, all, member_scratch_);
    for (std::uint32_t k : member_scratch_) take(k);
    if (!all) spared_bodies_.push_back(b);
  }
  if (verifies_)
    for (std::uint32_t b : spared_bodies_) verify_untouched(b);
}

void EventDrift::settle_touched(std::uint32_t k, const Pending& e, double t, Outcome kind) {
  const DriftSettings& s = *settings_;
  const Mover& as_listed = (*movers_)[k];
  if (as_listed.is_member()) {
    // Listed with its body, whose listing holds: its path lies in its listed capsule, which
    // lies in its envelope (the listing is within the envelopes); members' P_y is unused (their
    // body's is). Only its predictions are out of date: O(1), without reading its state.
    const auto b = static_cast<std::size_t>(as_listed.body);
    if (body_kept_[b] == touch_epoch_ &&
        bodies_->listed_with_body(k, static_cast<std::uint32_t>(b))) {
      ++versions_[k];
      if (s.keep_histories) {  // its body's state stands for its own
        const std::vector<Mover>& movers = *movers_;
        record(k, t, k == e.a ? movers[e.b].id : movers[e.a].id, kind,
               body_record(static_cast<std::uint32_t>(b)));
      }
      return;
    }
  }
  Mover& m = current(k);
  m.momentum_y =
      s.hill ? momentum_y_after_event(m.velocity[0], m.velocity[1], m.position[0], t, s.dt, s.omega)
             : m.velocity[1];
  if (m.local) {
    double stray = 0;
    Vec3 end = m.at(s.dt);
    if (m.is_member()) {
      const auto b = static_cast<std::uint32_t>(m.body);
      stray = bodies_->arm_length(m) * body_turn_[b];
      end = m.position + (bodies_->velocity(b) - s.images.velocity_shift(m.box_x)) * (s.dt - t);
    }
    if (!m.envelope.contains(Box3::swept(m.position, end, m.radius + stray)))
      envelope_exceeded_ = true;
  }
  ++versions_[k];
  const std::vector<Mover>& movers = *movers_;
  record(k, t, k == e.a ? movers[e.b].id : movers[e.a].id, kind);
}

void EventDrift::record_untouched(const std::vector<std::uint32_t>& changed_bodies,
                                  const Pending& e, double t, Outcome kind) {
  // The members an event on their body spared: its state stands for theirs, as in settle_touched.
  const std::uint64_t partner = (*movers_)[e.a].id;  // neither of them is e.a or e.b (touched)
  for (std::uint32_t b : changed_bodies) {
    if (body_moved_[b] != touch_epoch_) continue;
    const std::array<Vec3, 3> state = body_record(b);
    for (std::uint32_t k : bodies_->movers_of(b))
      if (touch_stamp_[k] != touch_epoch_) record(k, t, partner, kind, state);
  }
}

void EventDrift::finish_bodies() {
  for (std::uint32_t b = 0; b < bodies_->body_count(); ++b) {
    if (!bodies_->alive(b)) continue;
    bodies_->advance(b, settings_->dt);
    body_changed(b);
    for (std::uint32_t k : bodies_->movers_of(b)) sync(k);  // every mover exact at dt
  }
}

bool EventDrift::listed_inside_envelope(std::uint32_t m, double slack) const {
  bool inside = false;
  for (std::uint32_t n = appearance_start_[m]; n < appearance_start_[m + 1]; ++n) {
    const Appearance& a = appearances_[appearance_list_[n]];
    if (a.image_x == 0 && a.image_y == 0)
      inside = (*movers_)[m].envelope.contains(listed_[appearance_list_[n]].box().grown(slack));
  }
  return inside;
}

std::uint64_t EventDrift::outside_listed(std::uint32_t m, double t) const {
  std::uint64_t outside = 0;
  for (std::uint32_t n = appearance_start_[m]; n < appearance_start_[m + 1]; ++n) {
    const std::uint32_t a = appearance_list_[n];
    if (!holds(listed_[a], capsule_of(appearances_[a], t, 0.0))) ++outside;
  }
  return outside;
}

void EventDrift::search_touched(const std::vector<std::uint32_t>& touched,
                                const std::vector<std::uint32_t>& bodies,
                                const std::vector<std::uint32_t>& fresh, double t) {
  auto is_fresh = [&](std::uint32_t k) {
    return std::binary_search(fresh.begin(), fresh.end(), k);
  };
  for (std::uint32_t k : touched)
    if (!(*movers_)[k].is_member()) search(k, t, is_fresh(k));
  // Every member of a touched body is touched: its listing says which need a search.
  for (std::uint32_t b : bodies)
    bodies_->search_after_event(b, body_kept_[b] == touch_epoch_, fresh, t);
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
  // An event on a rigid body moves every member: the movers that were in one body at any time
  // of the drift (at its start, or joined by a merge) count as one (union-find; a liberation
  // does not part them, which only verifies more).
  DisjointSets<std::uint32_t> bodies(movers.size());
  {
    std::vector<std::pair<std::int64_t, std::uint32_t>> members;
    for (std::uint32_t m = 0; m < start_aggregate_.size(); ++m)
      if (start_aggregate_[m] >= 0) members.emplace_back(start_aggregate_[m], m);
    std::sort(members.begin(), members.end());
    for (std::size_t k = 1; k < members.size(); ++k)
      if (members[k].first == members[k - 1].first)
        bodies.unite(members[k - 1].second, members[k].second);
    for (std::size_t k = 0; k < events_.size(); ++k)
      if (events_[k].outcome == Outcome::merge)
        bodies.unite(event_movers_[k].first, event_movers_[k].second);
  }
  std::vector<double> node(movers.size(), -std::numeric_limits<double>::infinity());
  for (std::uint32_t m = 0; m < movers.size(); ++m)
    if (movers[m].local) node[bodies.find(m)] = settings_->dt;
  // Backwards through the events: a state that fed an event on a path that matters matters too.
  for (std::size_t k = events_.size(); k-- > 0;) {
    const std::uint32_t a = bodies.find(event_movers_[k].first),
                        b = bodies.find(event_movers_[k].second);
    const double t = events_[k].time;
    if (node[a] >= t || node[b] >= t) {
      node[a] = std::max(node[a], t);
      node[b] = std::max(node[b], t);
    }
  }
  std::vector<double> influence(movers.size());
  for (std::uint32_t m = 0; m < movers.size(); ++m) influence[m] = node[bodies.find(m)];
  return influence;
}

std::uint64_t EventDrift::history_hash(std::uint32_t m, double until) const {
  std::int64_t k = last_record_[m];
  while (k >= 0 && records_[static_cast<std::size_t>(k)].time > until)
    k = records_[static_cast<std::size_t>(k)].previous;
  return k >= 0 ? records_[static_cast<std::size_t>(k)].hash : 0;
}

}  // namespace ringpatch::collide
