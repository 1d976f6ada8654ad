// src/collide/event_drift.cpp — time-ordered prediction and resolution of contacts during the
// drift (see the header for the algorithm).
#include "ringpatch/collide/event_drift.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include "ringpatch/collide/hard_sphere.hpp"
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
  const Mover& m = (*movers_)[a.mover];
  const ImageGeometry& g = settings_->images;
  const double dt = settings_->dt;
  const Vec3 offset = g.offset(a.image_x, a.image_y), shift = g.velocity_shift(a.image_x);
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
  partners_.push(a, {b, static_cast<std::int8_t>(ix), static_cast<std::int8_t>(iy), 0});
  partners_.push(b, {a, static_cast<std::int8_t>(-ix), static_cast<std::int8_t>(-iy), 0});
  ++candidates_;
}

void EventDrift::search(std::uint32_t m, double from) {
  const double pad = search_pad * (*movers_)[m].radius;
  for (std::uint32_t n = appearance_start_[m]; n < appearance_start_[m + 1]; ++n) {
    const std::uint32_t k = appearance_list_[n];
    const Appearance& self = appearances_[k];
    // Inside the capsule already listed and searched (a moonlet nudged by a small hit): every
    // partner the new path can reach is already a partner, or finds this one by its own search.
    if (holds(listed_[k], capsule_of(self, from, 0.0))) continue;
    const Capsule padded = capsule_of(self, from, pad);
    listed_[k] = padded;
    const Box3 box = padded.box();
    grid_.insert(k, box);
    grid_.for_each_near(box, [&](std::uint32_t f) {
      const Appearance& other = appearances_[f];
      if (other.mover == m || !meet(padded, listed_[f])) return;
      add_partner(m, other.mover, other.image_x - self.image_x, other.image_y - self.image_y);
    });
  }
}

void EventDrift::predict(std::uint32_t a, const Partner& partner) {
  std::uint32_t b = partner.mover;
  int ix = partner.image_x, iy = partner.image_y;
  const std::vector<Mover>& movers = *movers_;
  if (movers[a].id > movers[b].id) {  // canonical side: the lower id, so every rank agrees
    std::swap(a, b);
    ix = -ix;
    iy = -iy;
  }
  const Mover &p = movers[a], &q = movers[b];
  const ImageGeometry& g = settings_->images;
  const double t0 = std::max(p.since, q.since);
  const Vec3 shift = g.velocity_shift(ix);
  const Vec3 r = (q.at(t0) - p.at(t0)) + g.offset(ix, iy) + shift * t0;
  const Vec3 v = (q.velocity - p.velocity) + shift;
  const double reach = p.radius + q.radius, gap = r.squaredNorm() - reach * reach;
  const double rv = r.dot(v), v2 = v.squaredNorm();
  if (!approaching(r, v)) return;  // receding, or sliding past at a contact left by a bounce
  double t = 0;
  Outcome kind = Outcome::bounce;
  if (gap < 0) {  // overlapping already (Perrine (2011) §2.3.6)
    const bool fresh = versions_[a] == 0 && versions_[b] == 0;
    if (settings_->overlap == OverlapStrategy::backstep && fresh && v2 > 0) {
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
                    versions_[a], versions_[b], kind});
  std::push_heap(queue_.begin(), queue_.end(), Later{});
}

void EventDrift::record(std::uint32_t m, double time, std::uint64_t partner, Outcome kind) {
  const Mover& mover = (*movers_)[m];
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

void EventDrift::resolve(const Pending& e) {
  std::vector<Mover>& movers = *movers_;
  const DriftSettings& s = *settings_;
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
  // Inelastic collapse guard (the "TC model" of Luding & McNamara 1998): a pair that has
  // already collided collapse_limit times in this step bounces elastically.
  std::uint32_t* repeats = nullptr;
  for (Partner& partner : partners_[e.a])
    if (partner.mover == e.b && partner.image_x == e.image_x && partner.image_y == e.image_y)
      repeats = &partner.collisions;
  const bool collapsing = repeats && (*repeats)++ >= collapse_limit;
  const double eps_n = collapsing ? 1.0 : s.restitution(normal_speed);
  const Bounce bounced = bounce(sp, sq, n, eps_n, s.eps_t, frame_spin);
  p.velocity += bounced.dv1;
  q.velocity += bounced.dv2;
  p.spin += bounced.dspin1;
  q.spin += bounced.dspin2;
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
  for (std::uint32_t m : {e.a, e.b})
    for (const Partner& partner : partners_[m]) predict(m, partner);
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
  last_record_.assign(n, -1);
  records_.clear();
  events_.clear();
  event_movers_.clear();
  queue_.clear();
  envelope_exceeded_ = false;
  candidates_ = 0;

  std::vector<Box3> boxes(appearances_.size());
  listed_.resize(appearances_.size());
  Box3 region;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    listed_[k] = capsule_of(appearances_[k], 0, 0.0);
    boxes[k] = listed_[k].box();
    region.include(boxes[k]);
  }
  grid_.build(region, typical_extent(boxes), boxes);
  // Each pair of boxes from the lower id's side; ids copied so the loop stays in cache.
  std::vector<std::uint64_t> ids(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) ids[k] = movers[appearances_[k].mover].id;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Box3 box = boxes[k];
    const std::uint64_t id = ids[k];
    grid_.for_each_near(box, [&](std::uint32_t f) {
      if (ids[f] <= id || !box.overlaps(boxes[f]) || !meet(listed_[k], listed_[f])) return;
      const Appearance &self = appearances_[k], &other = appearances_[f];
      add_partner(self.mover, other.mover, other.image_x - self.image_x,
                  other.image_y - self.image_y);
    });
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
