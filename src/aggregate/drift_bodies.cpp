// src/aggregate/drift_bodies.cpp — the rigid aggregates in the collision drift: forward
// integration, listings, merge, liberation and the rigid bounce (Perrine (2011) §2.2, §2.3.5).
#include "ringpatch/aggregate/drift_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ringpatch/aggregate/body_energy.hpp"
#include "ringpatch/aggregate/rigid_impact.hpp"
#include "ringpatch/collide/energy_ledger.hpp"
#include "ringpatch/collide/event_drift.hpp"
#include "ringpatch/integrate/leapfrog.hpp"

namespace ringpatch::aggregate {

using collide::Mover;

void DriftBodies::begin(collide::DriftAccess& drift) {
  drift_ = &drift;
  images_ = &drift.settings().images;
  const std::size_t n = drift.movers().size();
  listed_epoch_.assign(n, 0);
  listings_.assign(bodies.size(), Listing{});
  next_epoch_ = 1;
  partnered_.assign(bodies.size(), {});
  loose_.assign(bodies.size(), {});
  in_loose_.assign(n, 0);
  own_inertia_.clear();
}

std::string DriftBodies::describe(std::uint32_t b) const {
  const DriftBody& d = bodies[b];
  return " (" + std::to_string(d.body.members.size()) + " members, " +
         std::to_string(2 * d.body.enclosing_radius()) + " m across)";
}

double DriftBodies::arm_length(const Mover& m) const {
  return bodies[static_cast<std::size_t>(m.body)]
      .body.arm(static_cast<std::size_t>(m.member))
      .norm();
}

collide::MemberReach DriftBodies::reach(const Mover& m, double from) const {
  const DriftBody& d = bodies[static_cast<std::size_t>(m.body)];
  return {d.body.velocity, d.body.arm(static_cast<std::size_t>(m.member)).norm(), turn(d, from)};
}

void DriftBodies::place(Mover& m, Vec3& curvature) const {
  place(m, bodies[static_cast<std::size_t>(m.body)], curvature);
}

void DriftBodies::place(Mover& m, const DriftBody& d, Vec3& curvature) const {
  const Vec3 arm = d.body.arm(static_cast<std::size_t>(m.member));
  const Vec3 space_spin = d.body.space_spin();
  const Vec3 patch_spin = space_spin - Vec3(0, 0, frame_rate);
  m.position = d.body.centre + arm - image_at(m.box_x, m.box_y, d.since);
  m.velocity = d.body.velocity + patch_spin.cross(arm) - images_->velocity_shift(m.box_x);
  m.spin = space_spin;
  m.since = d.since;
  curvature = patch_spin.cross(patch_spin.cross(arm));
}

Vec3 DriftBodies::curvature(std::uint32_t b, std::size_t member) const {
  const DriftBody& d = bodies[b];
  const Vec3 w = d.body.patch_spin(frame_rate);
  return w.cross(w.cross(Vec3(d.body.arm(member))));
}

void DriftBodies::advance(std::uint32_t b, double t) {
  DriftBody& d = bodies[b];
  const double span = t - d.since;
  if (span <= 0) return;
  d.body.centre += d.body.velocity * span;
  rotation->advance(d.body, span, Vec3::Zero(), frame_rate);
  d.since = t;
}

Vec3 DriftBodies::exact_position(const Mover& m, double t) const {
  const DriftBody& d = bodies[static_cast<std::size_t>(m.body)];
  RigidBody attitude;  // orientation and spin only: no members copied
  attitude.moments = d.body.moments;
  attitude.orientation = d.body.orientation;
  attitude.spin = d.body.spin;
  rotation->advance(attitude, t - d.since, Vec3::Zero(), frame_rate);
  return d.body.centre + d.body.velocity * (t - d.since) +
         attitude.orientation * d.body.offset(static_cast<std::size_t>(m.member)) -
         image_at(m.box_x, m.box_y, t);
}

void DriftBodies::motion_changed(std::uint32_t b, double t) {
  const collide::DriftSettings& s = drift_->settings();
  RigidBody& body = bodies[b].body;
  body.momentum_y = s.hill ? momentum_y_after_event(body.velocity[0], body.velocity[1],
                                                    body.centre[0], t, s.dt, s.omega)
                           : body.velocity[1];
}

collide::BodyEnergy DriftBodies::energy(std::uint32_t b, double shear_rate) {
  const DriftBody& d = bodies[b];
  if (own_inertia_.size() <= b) own_inertia_.resize(bodies.size(), {0, 0.0});
  std::pair<std::size_t, double>& cached = own_inertia_[b];
  if (cached.first != d.body.members.size()) cached = {d.body.members.size(), own_inertia(d.body)};
  const double internal = internal_random_energy(d.body, shear_rate, frame_rate, cached.second);
  return {
      collide::random_energy(d.body.mass, d.body.centre, d.body.velocity, shear_rate) + internal,
      internal};
}

// ---- Listings of whole bodies (Listing) ----
//
// Member k listed at time T with the body at (C, v, Lambda, turn m) has the capsule from
// P_k(T) along v - shift(box) to the end of the drift, radius R_k + |a_k| m + pad_k. At a later
// t, with the body at (C', v', Lambda', m'), its new capsule starts at P_k(t) with radius
// R_k + |o_k| m'. Both end spheres lie inside the old capsule (EventDrift's holds test) when
//   |C' - C - v (t - T)| + |Lambda' - Lambda| |o_k| + |v' - v| (dt - t) <= room
//     = |a_k| m + pad_k - |o_k| m',
// and |a_k| >= |o_k| - |C - listed centre| (re-assemblies move the COM, not the members). So one
// test with the smallest pad and the largest arm (enclosing radius) covers every member.

DriftBodies::Listing& DriftBodies::listing_of(std::uint32_t body) {
  if (listings_.size() <= body) listings_.resize(body + 1);
  return listings_[body];
}

std::vector<std::uint32_t>& DriftBodies::partnered_of(std::uint32_t body) {
  if (partnered_.size() <= body) partnered_.resize(body + 1);
  return partnered_[body];
}

std::vector<std::uint32_t>& DriftBodies::loose_of(std::uint32_t body) {
  if (loose_.size() <= body) loose_.resize(body + 1);
  return loose_[body];
}

void DriftBodies::mark_loose(std::uint32_t mover, std::uint32_t body) {
  if (in_loose_[mover]) return;
  in_loose_[mover] = 1;
  loose_of(body).push_back(mover);
}

void DriftBodies::joined(std::uint32_t mover, std::uint32_t body) {
  // Listed with another body or on its own: outside this body's listing.
  if (drift_->has_partners(mover)) partnered_of(body).push_back(mover);
  mark_loose(mover, body);
}

void DriftBodies::forget_lists(std::uint32_t body) {
  for (std::uint32_t k : loose_of(body)) in_loose_[k] = 0;
  loose_of(body).clear();
  partnered_of(body).clear();
}

void DriftBodies::listed_alone(std::uint32_t mover, std::uint32_t b) {
  listed_epoch_[mover] = 0;  // listed on its own: no longer with its body's listing
  mark_loose(mover, b);
}

void DriftBodies::partnered(std::uint32_t mover, std::uint32_t b) {
  partnered_of(b).push_back(mover);
}

bool DriftBodies::listing_within_envelopes(std::uint32_t b) const {
  return listings_[b].within_envelopes;
}

bool DriftBodies::listed_with_body(std::uint32_t mover, std::uint32_t b) const {
  return listings_[b].within_envelopes && listed_epoch_[mover] == listings_[b].epoch;
}

void DriftBodies::members_to_touch(std::uint32_t b, bool with_partners,
                                   std::vector<std::uint32_t>& out) {
  if (with_partners) {
    const std::vector<std::uint32_t>& partnered = partnered_of(b);
    out.insert(out.end(), partnered.begin(), partnered.end());
  }
  for (std::uint32_t k : loose_of(b))
    if (listed_epoch_[k] != listings_[b].epoch) out.push_back(k);
}

void DriftBodies::list_body(std::uint32_t b, double t) {
  for (std::uint32_t m : bodies[b].movers) drift_->search(m, t, true);
  start_listing(b, t);
}

void DriftBodies::start_listing(std::uint32_t b, double t) {
  const DriftBody& d = bodies[b];
  for (std::uint32_t k : loose_of(b)) in_loose_[k] = 0;
  loose_of(b).clear();
  Listing& listing = listing_of(b);
  listing = {next_epoch_++, t,  d.body.centre, d.body.velocity, d.body.orientation, d.body.centre,
             turn(d, t),    0.0};
  double smallest = std::numeric_limits<double>::infinity();
  listing.within_envelopes = true;
  const double round_off = position_round_off(d);
  const std::vector<Mover>& movers = drift_->movers();
  for (std::uint32_t m : d.movers) {
    listed_epoch_[m] = listing.epoch;
    const Mover& mover = movers[m];
    smallest = std::min(smallest, mover.radius);
    if (!mover.local || !listing.within_envelopes) continue;
    // Its own place (image (0, 0)): the capsule the envelope test of an event sweeps.
    listing.within_envelopes = drift_->listed_inside_envelope(m, round_off);
  }
  listing.smallest_pad = collide::EventDrift::search_pad * smallest;
}

double DriftBodies::position_round_off(const DriftBody& d) const {
  // Positions are sums of terms up to the patch's size: their round-off, with room to spare.
  const collide::ImageGeometry& g = drift_->settings().images;
  return 1e-9 * (d.body.centre.norm() + d.body.enclosing_radius() + g.lx + g.ly +
                 std::abs(g.shear_offset));
}

bool DriftBodies::still_listed(std::uint32_t b, double t) const {
  if (b >= listings_.size() || listings_[b].epoch == 0) return false;
  const Listing& listing = listings_[b];
  const DriftBody& d = bodies[b];
  const double drift =
      (d.body.centre - listing.centre - listing.velocity * (t - listing.time)).norm();
  const double steer = (d.body.velocity - listing.velocity).norm() * (dt - t);
  // Frobenius norm: a bound on |(Lambda' - Lambda) o| / |o| for any matrices.
  const double turned = (d.body.orientation - listing.orientation).norm();
  const double excess = std::max(0.0, turn(d, t) + turned - listing.turn);
  const double recentred = (listing.centre - listing.listed_centre).norm() * listing.turn;
  const double round_off = position_round_off(d);
  return drift + steer + recentred + excess * d.body.enclosing_radius() + round_off <=
         listing.smallest_pad;
}

DriftBodies::Listing DriftBodies::carried(const Listing& listing, const Vec3& centre_before,
                                          const Mat3& orientation_before, const RigidBody& after,
                                          int frame_x, int frame_y, double t) const {
  Listing out = listing;
  if (out.epoch == 0) return out;
  // Into `after`'s frame: there the listed members sit frame boxes further.
  const Vec3 then = image_at(frame_x, frame_y, listing.time);
  out.centre += then;
  out.listed_centre += then;
  out.velocity += drift_->settings().images.velocity_shift(frame_x);
  // A member at C + L o before is at C* + L* o* after: o = L^T (C* - C + L* o*).
  const Mat3 back = out.orientation * orientation_before.transpose();
  out.centre += back * (after.centre - (centre_before + image_at(frame_x, frame_y, t)));
  out.orientation = back * after.orientation;
  return out;
}

void DriftBodies::search_after_event(std::uint32_t b, bool kept,
                                     const std::vector<std::uint32_t>& fresh, double t) {
  auto is_fresh = [&](std::uint32_t k) {
    return std::binary_search(fresh.begin(), fresh.end(), k);
  };
  const DriftBody& d = bodies[b];
  if (!kept) {  // still_listed said no
    list_body(b, t);
    return;
  }
  // Members that joined since the listing are searched on their own; many: list the body.
  const std::uint64_t epoch = listings_[b].epoch;
  std::size_t loose = 0;
  for (std::uint32_t m : loose_of(b)) loose += listed_epoch_[m] != epoch;
  if (loose > 16 + d.movers.size() / 8) {
    list_body(b, t);
    return;
  }
  // The loose list grows while its members are searched (they stay loose): by index.
  std::vector<std::uint32_t>& list = loose_of(b);
  for (std::size_t k = 0; k < list.size(); ++k)
    if (listed_epoch_[list[k]] != epoch) drift_->search(list[k], t, is_fresh(list[k]));
  ++counters.listings_kept;
  if (verify_listings)  // tests: the bound's claim, member by member
    for (std::uint32_t m : d.movers) counters.listing_violations += drift_->outside_listed(m, t);
}

// ---- What a contact does ----

namespace {

// The rigid body (or free sphere) on one side of a contact, with the contact point's velocity.
ImpactBody impact_side(const std::vector<DriftBody>& bodies, double frame_rate, const Mover& m,
                       const Vec3& to_contact, const Vec3& velocity_shift) {
  ImpactBody body;
  if (!m.is_member()) {
    body.mass = m.mass;
    body.arm = to_contact;
    body.point_velocity = m.velocity + velocity_shift;
    return body;
  }
  const DriftBody& d = bodies[static_cast<std::size_t>(m.body)];
  body.mass = d.body.mass;
  body.inverse_inertia = d.body.inverse_inertia();
  body.arm = d.body.arm(static_cast<std::size_t>(m.member)) + to_contact;
  body.point_velocity =
      m.velocity + d.body.patch_spin(frame_rate).cross(to_contact) + velocity_shift;
  return body;
}

}  // namespace

collide::Assessment DriftBodies::assess(const Mover& p, const Mover& q, const Vec3& n,
                                        const Vec3& shift, bool settled) const {
  const ImpactBody bp = impact_side(bodies, frame_rate, p, p.radius * n, Vec3::Zero());
  const ImpactBody bq = impact_side(bodies, frame_rate, q, -q.radius * n, shift);
  const double un = (bq.point_velocity - bp.point_velocity).dot(n);
  collide::Assessment out;
  if (!(un < 0)) return out;  // the exact paths do not meet here (the expansion's error)
  out.closing = true;
  out.normal_speed = -un;
  const double scale = rules.scale(p.mass, p.radius, q.mass, q.radius);
  const double impact_speed = rules.impact_speed(q.velocity + shift - p.velocity, out.normal_speed);
  const bool bonded = p.is_member() || q.is_member();
  // pair_decisions = "once_per_step": a pair sticks or breaks at its first impact of the step;
  // touching again within the step (a sliding contact, or the freed member against its old
  // neighbours) it bounces, so a member freed by a grazing hit cannot re-stick and be freed again
  // at one instant. "every_contact" (Perrine (2011) §2.2) decides each contact by the limits; the
  // event drift's jammed-pair guard still ends such a cycle.
  out.decides = rules.enabled && (rules.every_contact || !settled);
  if (out.decides && impact_speed < rules.merge_limit * scale)
    out.decision = collide::Decision::merge;
  else if (out.decides && bonded && impact_speed > rules.frag_limit * scale)
    out.decision = collide::Decision::liberate;
  return out;
}

void DriftBodies::rigid_bounce(Mover& p, Mover& q, const Vec3& n, const Vec3& shift, double eps_n,
                               std::vector<std::uint32_t>& moved) {
  // Frictionless non-central impact (Perrine (2011) §2.2, Richardson et al. 2009).
  const ImpactBody bp = impact_side(bodies, frame_rate, p, p.radius * n, Vec3::Zero());
  const ImpactBody bq = impact_side(bodies, frame_rate, q, -q.radius * n, shift);
  const Impulse j = rigid_impact(bp, bq, n, eps_n);
  auto apply = [&](Mover& m, const Vec3& dv, const Vec3& dspin) {
    if (!m.is_member()) {
      m.velocity += dv;
      return;
    }
    const auto b = static_cast<std::uint32_t>(m.body);
    RigidBody& body = bodies[b].body;
    body.velocity += dv;
    body.spin = body.orientation.transpose() * (body.space_spin() + dspin);
    drift_->body_changed(b);  // members follow when read (current)
    moved.push_back(b);
  };
  apply(p, j.dv1, j.dspin1);
  apply(q, j.dv2, j.dspin2);
}

std::uint32_t DriftBodies::merge(std::uint32_t a, std::uint32_t b, int ix, int iy, double t) {
  // The host is the larger body of the pair (a's on a tie), or a's new body when both are free;
  // everything joins it in its own frame: the guest side sits in the box
  // K = box_host + (image of the guest seen from the host) - box_guest of that frame (Perrine
  // (2011) §2.3.2 without position #2). The host's members keep their indices and boxes; the
  // guest's are appended (aggregate::absorb: O(1) sums, one 3x3 product per member).
  std::vector<Mover>& movers = drift_->movers();
  const double omega = frame_rate;
  auto size_of = [&](const Mover& m) {
    return m.is_member() ? bodies[static_cast<std::size_t>(m.body)].movers.size() : 1;
  };
  const bool a_hosts = size_of(movers[a]) >= size_of(movers[b]);
  const std::uint32_t h = a_hosts ? a : b, g = a_hosts ? b : a;
  const int rx = a_hosts ? ix : -ix, ry = a_hosts ? iy : -iy;
  const Mover &host = movers[h], &guest = movers[g];
  const int kx = host.box_x + rx - guest.box_x, ky = host.box_y + ry - guest.box_y;
  const Vec3 offset = image_at(kx, ky, t), vshift = drift_->settings().images.velocity_shift(kx);
  const std::int64_t id = host.is_member() && guest.is_member()
                              ? std::min(host.aggregate, guest.aggregate)
                              : (host.is_member() ? host.aggregate : next_id++);
  auto join = [&](std::uint32_t k, int box_x, int box_y, std::uint32_t slot, std::size_t index) {
    Mover& m = movers[k];
    m.body = static_cast<std::int32_t>(slot);
    m.member = static_cast<std::int32_t>(index);
    m.box_x = static_cast<std::int8_t>(box_x);
    m.box_y = static_cast<std::int8_t>(box_y);
    m.aggregate = id;
    bodies[slot].movers.push_back(k);
  };
  std::uint32_t slot;
  if (!host.is_member()) {  // two free spheres (then a hosts): a new body
    slot = static_cast<std::uint32_t>(bodies.size());
    bodies.emplace_back();
    const MemberState first{host.id,       host.mass,     host.radius,
                            host.position, host.velocity, host.spin};
    const MemberState second{
        guest.id,  guest.mass, guest.radius, guest.position + offset, guest.velocity + vshift,
        guest.spin};
    DriftBody& made = bodies[slot];
    made.body = assemble({first, second}, omega, id);
    made.since = t;
    made.alive = true;
    join(h, 0, 0, slot, 0);
    join(g, kx, ky, slot, 1);
    for (std::uint32_t k : {h, g}) joined(k, slot);
    drift_->body_changed(slot);
    return slot;
  }
  slot = static_cast<std::uint32_t>(host.body);
  DriftBody& merged = bodies[slot];
  // The host keeps its listing, carried onto the merged body (the guest's members are not in it
  // and are searched on their own until the body is listed again).
  const Vec3 centre_before = merged.body.centre;
  const Mat3 orientation_before = merged.body.orientation;
  merged.body.id = id;
  const std::size_t host_count = merged.body.members.size();
  if (!guest.is_member()) {
    own_inertia_changed(slot, host_count, host_count + 1,
                        0.4 * guest.mass * guest.radius * guest.radius);
    absorb(merged.body,
           {guest.id, guest.mass, guest.radius, guest.position + offset, guest.velocity + vshift,
            guest.spin},
           omega);
    join(g, kx, ky, slot, merged.movers.size());
    joined(g, slot);
  } else {
    DriftBody& other = bodies[static_cast<std::size_t>(guest.body)];
    RigidBody moved = std::move(other.body);
    own_inertia_changed(slot, host_count, host_count + moved.members.size(), own_inertia(moved));
    moved.centre += offset;
    moved.velocity += vshift;
    absorb(merged.body, moved, omega);
    other.alive = false;
    const std::vector<std::uint32_t> guests = std::move(other.movers);
    other.movers.clear();
    forget_lists(static_cast<std::uint32_t>(guest.body));
    for (std::uint32_t k : guests) {
      join(k, movers[k].box_x + kx, movers[k].box_y + ky, slot, merged.movers.size());
      joined(k, slot);
    }
  }
  listing_of(slot) =
      carried(listing_of(slot), centre_before, orientation_before, merged.body, 0, 0, t);
  merged.since = t;
  drift_->body_changed(slot);
  return slot;
}

std::vector<std::uint32_t> DriftBodies::liberate(std::uint32_t mover, double t,
                                                 std::vector<std::uint32_t>& fresh) {
  // The member leaves with its rigid-body velocity and the body's spin; the rest of the body
  // falls into its connected groups or stays one body (aggregates.remainder, break_up).
  std::vector<Mover>& movers = drift_->movers();
  const auto slot = static_cast<std::uint32_t>(movers[mover].body);
  const RigidBody& body = bodies[slot].body;
  const auto member = static_cast<std::size_t>(movers[mover].member);
  if (detachable(body, member) && (rules.one_body || stays_connected_without(body, {member})))
    return detach_member(mover, t, fresh);
  own_inertia_changed(slot, body.members.size(), 0, 0.0);  // the slot is re-filled below
  // Moved out (no copy of its members): the slot is reused below, and is dead until then.
  const DriftBody old = std::move(bodies[slot]);
  bodies[slot].alive = false;
  const Listing previous = listing_of(slot);
  forget_lists(slot);
  Breakup parts =
      break_up(old.body, {static_cast<std::size_t>(movers[mover].member)}, frame_rate, next_id,
               rules.one_body ? config::Remainder::one_body : config::Remainder::connected_pieces);
  // old.movers[k] is the mover of the old body's member k (the members' movers keep their
  // positions: synced at t).
  // Pairs across the split were never partners: every freed member and every part but the
  // largest (the one that keeps the old id) is searched afresh; the largest part's pairs with
  // them are found from their side.
  for (std::size_t p = 0; p < parts.parts.size(); ++p)
    if (parts.parts[p].id != old.body.id)
      for (std::size_t k : parts.parts_from[p]) fresh.push_back(old.movers[k]);
  for (std::size_t j = 0; j < parts.freed.size(); ++j) {
    const MemberState& freed = parts.freed[j];
    const std::uint32_t index = old.movers[parts.freed_from[j]];
    fresh.push_back(index);
    Mover& m = movers[index];
    // The freed leave from the old body's places (the slot's state is still the old body's).
    if (!drift_->is_current(index)) place(m, old, drift_->curvature(index));
    set_free(index, freed);
  }
  for (std::size_t p = 0; p < parts.parts.size(); ++p) {
    std::uint32_t target = slot;
    if (bodies[slot].alive) {
      target = static_cast<std::uint32_t>(bodies.size());
      bodies.emplace_back();
    }
    DriftBody& d = bodies[target];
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
      if (drift_->has_partners(index)) partnered_of(target).push_back(index);
      if (listed_epoch_[index] != listing_of(target).epoch) mark_loose(index, target);
    }
    drift_->body_changed(target);
  }
  // The freed members and each part's first member, in the old body's order: the ledger reaches
  // every part through one member, and the parts' other members need touching only where they
  // have partners or lie outside their listing.
  std::vector<std::size_t> firsts(parts.freed_from.begin(), parts.freed_from.end());
  for (const std::vector<std::size_t>& from : parts.parts_from) firsts.push_back(from.front());
  std::sort(firsts.begin(), firsts.end());
  std::vector<std::uint32_t> some;
  some.reserve(firsts.size());
  for (std::size_t k : firsts) some.push_back(old.movers[k]);
  return some;
}

std::vector<std::uint32_t> DriftBodies::detach_member(std::uint32_t mover, double t,
                                                      std::vector<std::uint32_t>& fresh) {
  // The body stays one: it keeps its slot, id and listing; the last member takes the leaving
  // one's index (aggregate::detach), so the event costs O(1), not O(members).
  std::vector<Mover>& movers = drift_->movers();
  Mover& m = movers[mover];
  const auto slot = static_cast<std::uint32_t>(m.body);
  DriftBody& d = bodies[slot];
  const auto k = static_cast<std::size_t>(m.member);
  // It leaves from its place on the body at t.
  if (!drift_->is_current(mover)) place(m, d, drift_->curvature(mover));
  const Vec3 centre_before = d.body.centre;
  const Mat3 orientation_before = d.body.orientation;
  const std::size_t count = d.body.members.size();
  own_inertia_changed(slot, count, count - 1, -0.4 * m.mass * m.radius * m.radius);
  // What break_up returns: the freed member and the rest's first member, in member order.
  const std::uint32_t rest_first = d.movers[k == 0 ? 1 : 0];
  const MemberState freed = detach(d.body, k, frame_rate);
  listing_of(slot) = carried(listing_of(slot), centre_before, orientation_before, d.body, 0, 0, t);
  d.movers[k] = d.movers.back();
  d.movers.pop_back();
  if (k < d.movers.size()) movers[d.movers[k]].member = static_cast<std::int32_t>(k);
  d.since = t;
  std::vector<std::uint32_t>& partnered = partnered_of(slot);
  partnered.erase(std::remove(partnered.begin(), partnered.end(), mover), partnered.end());
  if (in_loose_[mover]) {
    std::vector<std::uint32_t>& loose = loose_of(slot);
    loose.erase(std::remove(loose.begin(), loose.end(), mover), loose.end());
    in_loose_[mover] = 0;
  }
  set_free(mover, freed);
  fresh.push_back(mover);
  drift_->body_changed(slot);
  return k == 0 ? std::vector<std::uint32_t>{mover, rest_first}
                : std::vector<std::uint32_t>{rest_first, mover};
}

void DriftBodies::set_free(std::uint32_t mover, const MemberState& freed) {
  Mover& m = drift_->movers()[mover];
  m.body = m.member = -1;
  m.aggregate = -1;
  m.velocity = freed.velocity - drift_->settings().images.velocity_shift(m.box_x);
  m.spin = freed.spin;
  m.box_x = m.box_y = 0;
  listed_epoch_[mover] = 0;
}

void DriftBodies::own_inertia_changed(std::uint32_t b, std::size_t before, std::size_t after,
                                      double change) {
  if (b >= own_inertia_.size()) return;
  std::pair<std::size_t, double>& cached = own_inertia_[b];
  if (cached.first == before && after > 0)
    cached = {after, cached.second + change};
  else
    cached.first = 0;  // no body has no members: summed afresh when next asked
}

}  // namespace ringpatch::aggregate
