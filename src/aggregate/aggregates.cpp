// src/aggregate/aggregates.cpp — the aggregate module in the step (see the header for the
// pipeline; Perrine (2011) §2.2, §2.3).
#include "ringpatch/aggregate/aggregates.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <map>

#include "ringpatch/core/error.hpp"

namespace ringpatch::aggregate {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

AggregateSettings AggregateSettings::from(const config::Settings& settings) {
  const config::Settings::aggregates_keys& c = settings.aggregates;
  AggregateSettings s;
  s.strength = {c.strength_tensile, c.strength_shear, c.strength_exponent};
  s.rules = StickingRules::from(settings);
  s.refine_contacts = c.refine_contacts;
  s.quartic = c.prediction == config::Prediction::quartic;
  s.rotation_tolerance = c.rotation_tolerance;
  return s;
}

Aggregates::Aggregates(const Scene& scene, const parallel::Communicator& comm,
                       const AggregateSettings& settings)
    : scene_(scene),
      comm_(comm),
      boundary_(scene),
      frame_rate_(scene.has_hill_terms() ? scene.omega : 0.0),
      tides_(scene.has_hill_terms() ? TidalField{scene.omega, scene.omega_z} : TidalField{}),
      strength_(settings.strength),
      rules_(settings.rules),
      refine_(settings.refine_contacts),
      quartic_(settings.quartic),
      rotation_(std::make_unique<RotationIntegrator>(settings.rotation_tolerance)) {}

void Aggregates::index_particles(const ParticleStore& p) {
  std::uint64_t largest = 0;
  for (std::uint64_t id : p.id) largest = std::max(largest, id);
  for (const RigidBody& b : bodies_)
    for (const Member& m : b.members) largest = std::max(largest, m.id);
  index_of_id_.assign(largest + 1, npos);
  for (std::size_t i = 0; i < p.size(); ++i) index_of_id_[p.id[i]] = i;
}

void Aggregates::adopt(ParticleStore& local, double time, const AggregateTable* stored) {
  // Every rank builds every body, from all ranks' members.
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < local.size(); ++i)
    if (local.aggregate_id[i] >= 0) mine.push_back(local.record(i));
  ParticleStore p;
  for (const ParticleRecord& r : comm_.all_gather(mine)) p.append(r);
  p.sort_by_id();
  bodies_.clear();
  index_particles(p);
  std::map<std::int64_t, std::vector<std::size_t>> groups;  // id -> particle indices
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.aggregate_id[i] >= 0) groups[p.aggregate_id[i]].push_back(i);
  std::map<std::int64_t, const RigidBody*> known;
  if (stored)
    for (const RigidBody& b : stored->bodies) known[b.id] = &b;
  next_id_ = stored ? stored->next_id : 0;
  for (auto& [id, members] : groups) {
    next_id_ = std::max(next_id_, id + 1);  // members are in id order: p is
    if (members.size() < 2) continue;       // a lone particle is free (set below)
    const auto found = known.find(id);
    if (found != known.end() && found->second->members.size() == members.size()) {
      // Exact: offsets, attitude and spin as stored; masses and radii are the particles'.
      RigidBody b = *found->second;
      bool same = true;
      for (Member& m : b.members) {
        if (index_of(m.id) == npos || p.aggregate_id[index_of(m.id)] != id) {
          same = false;
          break;
        }
        m.mass = p.mass[index_of(m.id)];
        m.radius = p.radius[index_of(m.id)];
        b.stored_reach = std::max(b.stored_reach, m.offset.norm() + m.radius);
      }
      if (same) {
        bodies_.push_back(std::move(b));
        continue;
      }
    }
    // Members only (an initial file without /Aggregates members): unwrap along contacts — each
    // member at the image of it that touches a member already placed, starting from the first
    // (members of an aggregate touch, and a contact is far shorter than the patch); a member
    // touching none goes to its image nearest the first.
    const int reach = scene_.has_boundaries() ? 1 : 0;
    std::vector<MemberState> states;
    std::vector<bool> placed(members.size(), false);
    auto image_of = [&](std::size_t k, int bx, int by) {
      const std::size_t i = members[k];
      return MemberState{p.id[i],
                         p.mass[i],
                         p.radius[i],
                         p.position_of(i) + boundary_.image_offset(bx, by, time),
                         p.velocity_of(i) + boundary_.image_velocity_shift(bx),
                         Vec3(p.spin[0][i], p.spin[1][i], p.spin[2][i])};
    };
    auto nearest_image = [&](std::size_t k, const Vec3& to) {
      MemberState best = image_of(k, 0, 0);
      for (int bx = -reach; bx <= reach; ++bx)
        for (int by = -reach; by <= reach; ++by) {
          const MemberState s = image_of(k, bx, by);
          if ((s.position - to).norm() < (best.position - to).norm()) best = s;
        }
      return best;
    };
    states.push_back(image_of(0, 0, 0));
    placed[0] = true;
    for (std::size_t next = 0; next < states.size(); ++next) {
      for (std::size_t k = 0; k < members.size(); ++k) {
        if (placed[k]) continue;
        const MemberState s = nearest_image(k, states[next].position);
        const double contact = (s.radius + states[next].radius) * (1 + touching_tolerance);
        if ((s.position - states[next].position).norm() <= contact) {
          states.push_back(s);
          placed[k] = true;
        }
      }
      if (next + 1 == states.size())
        for (std::size_t k = 0; k < members.size(); ++k)
          if (!placed[k]) {
            states.push_back(nearest_image(k, states[0].position));
            placed[k] = true;
            break;
          }
    }
    RigidBody b = assemble(states, frame_rate_, id);
    // A stored row without members gives the spin (inertial, in the row's body axes); otherwise
    // the members' velocities give it.
    if (found != known.end() && found->second->members.empty() && stored->spins_given)
      b.spin = b.orientation.transpose() * found->second->space_spin();
    b.momentum_y = b.velocity[1] + 2 * frame_rate_ * b.centre[0];
    bodies_.push_back(std::move(b));
  }
  wrap_centres(time, nullptr, 0);  // COMs into the patch
  loads_.assign(bodies_.size(), BodyLoad{});
  index_particles(local);
  std::fill(local.aggregate_id.begin(), local.aggregate_id.end(), -1);
  place_members(local, time, false);
}

ParticleStore Aggregates::centres() const {
  ParticleStore c;
  c.resize(bodies_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const RigidBody& body = bodies_[b];
    c.id[b] = b;
    c.aggregate_id[b] = body.id;
    c.mass[b] = body.mass;
    c.radius[b] = body.enclosing_radius();
    for (int k = 0; k < 3; ++k) {
      c.position[k][b] = body.centre[k];
      c.velocity[k][b] = body.velocity[k];
      c.spin[k][b] = 0;
    }
    c.momentum_y[b] = body.momentum_y;
  }
  return c;
}

void Aggregates::take_centres(const ParticleStore& c) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    RigidBody& body = bodies_[b];
    body.centre = c.position_of(b);
    body.velocity = c.velocity_of(b);
    body.momentum_y = c.momentum_y[b];
  }
}

Aggregates::Wrapped Aggregates::wrap_point(const Vec3& unwrapped, const Vec3& velocity,
                                           double time) const {
  const auto [bx, by] = boundary_.box_of(unwrapped, time);
  Wrapped w{unwrapped - boundary_.image_offset(bx, by, time),
            velocity - boundary_.image_velocity_shift(bx), bx, by, 0.0};
  w.momentum_y = w.velocity[1] + 2 * frame_rate_ * w.position[0];
  return w;
}

void Aggregates::place_members(ParticleStore& p, double time, bool drifting) {
  for (const RigidBody& b : bodies_) {
    const Vec3 w = b.patch_spin(frame_rate_), spin = b.space_spin();
    for (std::size_t k = 0; k < b.members.size(); ++k) {
      const std::size_t i = index_of(b.members[k].id);
      if (i == npos) continue;  // another rank's
      const Vec3 arm = b.arm(k);
      const Wrapped m = wrap_point(b.centre + arm, b.velocity + w.cross(arm), time);
      for (int c = 0; c < 3; ++c) {
        p.position[c][i] = m.position[c];
        p.velocity[c][i] = m.velocity[c];
        p.spin[c][i] = spin[c];
      }
      p.aggregate_id[i] = b.id;
      // At a step boundary the velocity is physical: P_y = v_y + 2 Omega x. During the drift the
      // members' P_y is not used (their body's is).
      if (!drifting) p.momentum_y[i] = m.momentum_y;
    }
  }
}

void Aggregates::kick(bool opening) {
  // The COMs through the particles' own leapfrog kernels, then half the torque on L.
  ParticleStore c = centres();
  if (opening)
    opening_kick(c, scene_, com_accelerations_);
  else
    closing_kick(c, scene_, com_accelerations_);
  take_centres(c);
  const double h = 0.5 * scene_.dt;
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    bodies_[b].set_angular_momentum(bodies_[b].angular_momentum() + h * loads_[b].torque);
}

void Aggregates::after_opening_kick(ParticleStore& p, double time) {
  if (bodies_.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  index_particles(p);
  kick(true);
  place_members(p, time, true);
  totals_.seconds += seconds_since(start);
}

void Aggregates::drift(ParticleStore& p, double time, double dt) {
  ringpatch::drift(p, dt);
  if (bodies_.empty()) return;
  for (RigidBody& b : bodies_) {
    b.centre += b.velocity * dt;
    rotation_->advance(b, dt, Vec3::Zero(), frame_rate_);
  }
  place_members(p, time + dt, true);
}

collide::BodyModel& Aggregates::begin_drift(std::vector<collide::Mover>& movers, double time,
                                            double dt) {
  drifting_ = DriftBodies{};
  DriftBodies& view = drifting_;
  view.frame_rate = frame_rate_;
  view.dt = dt;
  view.next_id = next_id_;
  view.rules = rules_;
  view.refine = refine_;
  view.quartic_prediction = quartic_;
  view.verify_listings = verify_listings_;
  view.rotation = rotation_.get();
  // The members among the movers (this rank's and ghosts), by id; the bodies they belong to.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> member_movers;
  std::vector<std::int64_t> present;
  for (std::uint32_t k = 0; k < movers.size(); ++k)
    if (movers[k].aggregate >= 0) {
      member_movers.emplace_back(movers[k].id, k);
      present.push_back(movers[k].aggregate);
    }
  std::sort(member_movers.begin(), member_movers.end());
  std::sort(present.begin(), present.end());
  present.erase(std::unique(present.begin(), present.end()), present.end());
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (!std::binary_search(present.begin(), present.end(), bodies_[b].id)) continue;
    DriftBody d;
    d.body = bodies_[b];
    const Vec3 w = d.body.patch_spin(frame_rate_);
    for (std::size_t k = 0; k < d.body.members.size(); ++k) {
      const Member& member = d.body.members[k];
      const auto it = std::lower_bound(member_movers.begin(), member_movers.end(),
                                       std::make_pair(member.id, std::uint32_t{0}));
      std::uint32_t index;
      if (it != member_movers.end() && it->first == member.id) {
        index = it->second;
      } else {
        // Another rank's member this rank was not sent (far from its particles): placed from the
        // body, with no appearance in the search (owner -1: its history is checked through the
        // members that were sent).
        index = static_cast<std::uint32_t>(movers.size());
        collide::Mover phantom;
        phantom.id = member.id;
        phantom.mass = member.mass;
        phantom.radius = member.radius;
        phantom.spin = d.body.space_spin();
        phantom.local = false;
        phantom.owner = -1;
        movers.push_back(phantom);
      }
      collide::Mover& m = movers[index];
      const Vec3 arm = d.body.arm(k);
      const Wrapped placed = wrap_point(d.body.centre + arm, d.body.velocity + w.cross(arm), time);
      m.body = static_cast<std::int32_t>(view.bodies.size());
      m.member = static_cast<std::int32_t>(k);
      m.box_x = static_cast<std::int8_t>(placed.box_x);
      m.box_y = static_cast<std::int8_t>(placed.box_y);
      m.aggregate = d.body.id;
      m.position = placed.position;
      m.velocity = placed.velocity;
      d.movers.push_back(index);
    }
    view.bodies.push_back(std::move(d));
  }
  return view;
}

const std::vector<collide::BodyCentre>& Aggregates::body_centres() {
  centres_.clear();
  for (const RigidBody& b : bodies_) centres_.push_back({b.id, b.centre});
  return centres_;
}

const std::vector<double>& Aggregates::extra_reach(const ParticleStore& p, double dt) {
  // A member leaves its straight drift path (at its own rigid velocity) by the turn of its arm
  // twice over: once as the drift's stray (DriftBodies::turn), once for its rotational velocity (3
  // turns, at most across the arm's sphere and back).
  index_particles(p);
  extra_reach_.assign(p.size(), 0.0);
  for (const RigidBody& b : bodies_) {
    const double turn = 1.5 * b.patch_spin(frame_rate_).norm() * dt;
    for (std::size_t k = 0; k < b.members.size(); ++k)
      if (index_of(b.members[k].id) != npos)
        extra_reach_[index_of(b.members[k].id)] = b.arm(k).norm() * std::min(3.0, 2 * turn);
  }
  return extra_reach_;
}

namespace {

// What a rank reports after the drift, as one stream of 64-bit words (one collective): its
// counters, then its bodies, each a header and its members.
class Words {
 public:
  explicit Words(std::vector<std::uint64_t>* out) : out_(out) {}
  Words(const std::vector<std::uint64_t>& in, std::size_t at) : in_(&in), at_(at) {}
  void put(std::uint64_t v) { out_->push_back(v); }
  void put(double v) { out_->push_back(std::bit_cast<std::uint64_t>(v)); }
  void put(const Vec3& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  }
  std::uint64_t word() { return (*in_)[at_++]; }
  double real() { return std::bit_cast<double>(word()); }
  Vec3 vec() {
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = real();
    return v;
  }
  bool done() const { return at_ >= in_->size(); }

 private:
  std::vector<std::uint64_t>* out_ = nullptr;
  const std::vector<std::uint64_t>* in_ = nullptr;
  std::size_t at_ = 0;
};

constexpr std::size_t counter_words = 9;

void put_body(Words& w, const RigidBody& b) {
  w.put(static_cast<std::uint64_t>(b.id));
  w.put(static_cast<std::uint64_t>(b.members.size()));
  w.put(b.mass);
  w.put(b.momentum_y);
  w.put(b.stored_reach);
  w.put(b.centre);
  w.put(b.velocity);
  w.put(b.moments);
  w.put(b.spin);
  for (int c = 0; c < 3; ++c) w.put(Vec3(b.orientation.col(c)));
  for (const Member& m : b.members) {
    w.put(m.id);
    w.put(m.offset);
    w.put(m.mass);
    w.put(m.radius);
  }
}

RigidBody take_body(Words& w) {
  RigidBody b;
  b.id = static_cast<std::int64_t>(w.word());
  b.members.resize(w.word());
  b.mass = w.real();
  b.momentum_y = w.real();
  b.stored_reach = w.real();
  b.centre = w.vec();
  b.velocity = w.vec();
  b.moments = w.vec();
  b.spin = w.vec();
  for (int c = 0; c < 3; ++c) b.orientation.col(c) = w.vec();
  for (Member& m : b.members) {
    m.id = w.word();
    m.offset = w.vec();
    m.mass = w.real();
    m.radius = w.real();
  }
  return b;
}

}  // namespace

void Aggregates::end_drift(const std::vector<collide::Mover>& movers, ParticleStore& p) {
  DriftBodies& result = drifting_;
  // Each event was counted by one rank (the owner of its lower id); every body comes from one
  // rank, the owner of its lowest-id member, which knew the body whole and every event on it
  // (verified).
  std::vector<std::uint64_t> mine;
  Words out(&mine);
  const collide::BodyCounters& c = result.counters;
  for (std::uint64_t v :
       {c.merges, c.liberations, c.refinements, c.misses, c.jammed, c.listings_kept,
        c.listing_violations, c.predictions_kept, c.prediction_violations})
    out.put(v);
  std::vector<const RigidBody*> reported;
  for (DriftBody& d : result.bodies) {
    if (!d.alive) continue;
    if (movers[d.movers[lowest_member(d.body)]].owner != comm_.rank()) continue;
    d.body.settle_offsets();  // bodies are settled between drifts (and so in files)
    reported.push_back(&d.body);
  }
  out.put(static_cast<std::uint64_t>(reported.size()));
  for (const RigidBody* b : reported) put_body(out, *b);
  const std::vector<std::uint64_t> all = comm_.all_gather(mine);
  result = DriftBodies{};
  bodies_.clear();
  std::uint64_t counted[counter_words] = {};
  for (Words in(all, 0); !in.done();) {  // rank after rank
    for (std::uint64_t& v : counted) v += in.word();
    for (std::uint64_t n = in.word(); n > 0; --n) bodies_.push_back(take_body(in));
  }
  totals_.merges += counted[0];
  totals_.liberations += counted[1];
  totals_.refinements += counted[2];
  totals_.misses += counted[3];
  totals_.jammed += counted[4];
  totals_.listings_kept += counted[5];
  totals_.listing_violations += counted[6];
  totals_.predictions_kept += counted[7];
  totals_.prediction_violations += counted[8];
  // Bodies made in this drift carry provisional ids (each rank numbered its own): their ids are
  // given here in the order of their lowest member id, the same on every rank count.
  std::vector<std::pair<std::uint64_t, std::size_t>> made;
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    if (bodies_[b].id >= next_id_)
      made.emplace_back(bodies_[b].members[lowest_member(bodies_[b])].id, b);
  std::sort(made.begin(), made.end());
  for (const auto& [lowest, b] : made) bodies_[b].id = next_id_++;
  std::sort(bodies_.begin(), bodies_.end(),
            [](const RigidBody& x, const RigidBody& y) { return x.id < y.id; });
  std::fill(p.aggregate_id.begin(), p.aggregate_id.end(), -1);
  index_particles(p);
  for (const RigidBody& b : bodies_)
    for (const Member& m : b.members)
      if (index_of(m.id) != npos) p.aggregate_id[index_of(m.id)] = b.id;
  loads_.assign(bodies_.size(), BodyLoad{});  // filled by take_loads before they are used
}

void Aggregates::wrap_centres(double time, RandomWrap* random, std::int64_t step) {
  if (bodies_.empty() || !scene_.has_boundaries()) return;
  ParticleStore c = centres();
  if (random) random->apply_to_bodies(c, step);
  boundary_.wrap(c, time);
  take_centres(c);
}

void Aggregates::after_wrap(double time, ParticleStore& p, RandomWrap* random, std::int64_t step) {
  if (bodies_.empty()) return;
  wrap_centres(time, random, step);
  // The forces that follow see the members exactly where the closing placement (and so a
  // checkpoint) puts them. The drift leaves a member where its mover ended, which is that place
  // only to round-off (a member across a boundary: its image offset summed another way); a
  // restart evaluates its first forces on the stored positions, and would part from the
  // uninterrupted run in the last bits, which chaos makes the whole state.
  index_particles(p);
  place_members(p, time, true);
}

void Aggregates::take_loads(const ParticleStore& p, const AccelerationField& acc) {
  const auto start = std::chrono::steady_clock::now();
  index_particles(p);
  // Each member's acceleration goes from the rank that holds it to its body's load owner only;
  // the owner sums the body's loads in member order (the same bits for any rank count) and every
  // rank receives them, one small record per body.
  struct MemberAcceleration {
    std::uint32_t body, member;
    double a[3];
  };
  std::vector<std::vector<MemberAcceleration>> outgoing(static_cast<std::size_t>(comm_.size()));
  if (!acc.empty())
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      std::vector<MemberAcceleration>& to_owner = outgoing[load_owner(b)];
      for (std::size_t k = 0; k < bodies_[b].members.size(); ++k) {
        const std::size_t i = index_of(bodies_[b].members[k].id);
        if (i == npos) continue;
        to_owner.push_back({static_cast<std::uint32_t>(b),
                            static_cast<std::uint32_t>(k),
                            {acc.a[0][i], acc.a[1][i], acc.a[2][i]}});
      }
    }
  // Collective on every rank: a rank without particles has an empty field even when forces act
  // (deciding on acc.empty() here once left the ranks in different collectives).
  const std::vector<MemberAcceleration> received = comm_.exchange(outgoing);
  first_member_.assign(bodies_.size() + 1, 0);
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    first_member_[b + 1] = first_member_[b] + (owns_loads(b) ? bodies_[b].members.size() : 0);
  member_accelerations_.assign(first_member_.back(), Vec3::Zero());
  for (const MemberAcceleration& m : received)
    member_accelerations_[first_member_[m.body] + m.member] = Vec3(m.a[0], m.a[1], m.a[2]);
  struct OwnedLoad {
    std::uint32_t body;
    double acceleration[3], torque[3];
  };
  std::vector<OwnedLoad> owned;
  std::vector<Vec3> member_acc;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (!owns_loads(b)) continue;
    member_acc.assign(
        member_accelerations_.begin() + static_cast<std::ptrdiff_t>(first_member_[b]),
        member_accelerations_.begin() + static_cast<std::ptrdiff_t>(first_member_[b + 1]));
    const BodyLoad load = body_load(bodies_[b], member_acc, tides_);
    owned.push_back({static_cast<std::uint32_t>(b),
                     {load.acceleration[0], load.acceleration[1], load.acceleration[2]},
                     {load.torque[0], load.torque[1], load.torque[2]}});
  }
  const std::vector<OwnedLoad> all = comm_.all_gather(owned);
  loads_.assign(bodies_.size(), BodyLoad{});
  com_accelerations_.zero(bodies_.size());
  for (const OwnedLoad& o : all) {
    BodyLoad& load = loads_[o.body];
    load.acceleration = Vec3(o.acceleration[0], o.acceleration[1], o.acceleration[2]);
    load.torque = Vec3(o.torque[0], o.torque[1], o.torque[2]);
    for (int c = 0; c < 3; ++c) com_accelerations_.a[c][o.body] = load.acceleration[c];
  }
  totals_.seconds += seconds_since(start);
}

std::vector<std::vector<std::size_t>> Aggregates::stress_failures() const {
  struct Failure {
    std::uint32_t body, member;
  };
  std::vector<Failure> mine;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (!owns_loads(b)) continue;
    const RigidBody& body = bodies_[b];
    const Vec3 alpha = angular_acceleration(body, loads_[b].torque);
    for (std::size_t k = 0; k < body.members.size(); ++k) {
      const Vec3& a = member_accelerations_[first_member_[b] + k];
      if (strength_.fails(body, k, bond_load(body, k, a, loads_[b], alpha, tides_)))
        mine.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(k)});
    }
  }
  const std::vector<Failure> all = comm_.all_gather(mine);
  std::vector<std::vector<std::size_t>> out(bodies_.size());
  for (const Failure& f : all) out[f.body].push_back(f.member);  // one owner each: in order
  return out;
}

void Aggregates::stress_test(ParticleStore& p, const AccelerationField& acc, double time) {
  if (std::isinf(strength_.tensile) && std::isinf(strength_.shear)) return;
  const std::vector<std::vector<std::size_t>> failures = stress_failures();
  std::vector<RigidBody> kept;
  bool changed = false;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const RigidBody& body = bodies_[b];
    const std::vector<std::size_t>& leaving = failures[b];
    if (leaving.empty()) {
      kept.push_back(body);
      continue;
    }
    changed = true;
    totals_.stress_liberations += leaving.size();
    // Every member whose own load fails leaves (Perrine (2011) §2.2, §2.3.4); the rest splits
    // or stays one body (aggregates.remainder).
    Breakup parts = break_up(
        body, leaving, frame_rate_, next_id_,
        rules_.one_body ? config::Remainder::one_body : config::Remainder::connected_pieces);
    for (const MemberState& s : parts.freed) {
      const std::size_t i = index_of(s.id);
      if (i == npos) continue;  // another rank's: it frees it the same way
      const Wrapped freed = wrap_point(s.position, s.velocity, time);
      for (int c = 0; c < 3; ++c) {
        p.position[c][i] = freed.position[c];
        p.velocity[c][i] = freed.velocity[c];
        p.spin[c][i] = s.spin[c];
      }
      p.momentum_y[i] = freed.momentum_y;
      p.aggregate_id[i] = -1;
    }
    for (RigidBody& part : parts.parts) {
      part.momentum_y = part.velocity[1] + 2 * frame_rate_ * part.centre[0];
      kept.push_back(std::move(part));
    }
  }
  if (!changed) return;
  bodies_ = std::move(kept);
  // Bodies are kept in id order (new parts took the next ids): the drift and files rely on it.
  std::sort(bodies_.begin(), bodies_.end(),
            [](const RigidBody& x, const RigidBody& y) { return x.id < y.id; });
  wrap_centres(time, nullptr, 0);  // new COMs into the patch
  take_loads(p, acc);
}

void Aggregates::after_closing_kick(ParticleStore& p, const AccelerationField& acc, double time,
                                    StepStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  if (!bodies_.empty()) {
    index_particles(p);
    kick(false);
    stress_test(p, acc, time);
    place_members(p, time, false);
  }
  stats.aggregates = bodies_.size();
  totals_.seconds += seconds_since(start);
}

std::uint64_t Aggregates::member_count() const {
  std::uint64_t n = 0;
  for (const RigidBody& b : bodies_) n += b.members.size();
  return n;
}

collide::OverlapStats Aggregates::frozen() const {
  collide::OverlapStats total;
  for (const RigidBody& b : bodies_) {
    const collide::OverlapStats s = frozen_overlaps(b, collide::touching_tolerance);
    total.count += s.count;
    total.deepest = std::max(total.deepest, s.deepest);
    total.overlapped_volume += s.overlapped_volume;
  }
  return total;
}

}  // namespace ringpatch::aggregate
