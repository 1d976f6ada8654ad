// ringpatch/collide/event_drift.hpp — the drift of the leapfrog with collisions (Perrine (2011)
// §2.1): every contact during the step found and resolved in time order, on a rank's known set.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "ringpatch/collide/body_model.hpp"
#include "ringpatch/collide/cell_grid.hpp"
#include "ringpatch/collide/energy_ledger.hpp"
#include "ringpatch/collide/kept_predictions.hpp"
#include "ringpatch/collide/known_set.hpp"
#include "ringpatch/collide/overlaps.hpp"
#include "ringpatch/collide/restitution.hpp"
#include "ringpatch/config/choices.hpp"
#include "ringpatch/core/vector.hpp"

// The drift works on a "known set" — the particles of this rank and copies of others (ghosts)
// with the periodic images that can reach them — and knows nothing of MPI: collide/collisions.cpp
// builds the set and checks it against the other ranks.
//
// The algorithm (event-driven, as in Lubachevsky 1991 and Rapaport's molecular dynamics):
//  1. every appearance's capsule (its sphere swept along its path over the drift) goes into a
//     CellGrid by its bounding box; capsules that meet make candidate pairs, with the relative
//     image (i, j) of the partner;
//  2. each candidate pair's straight-line contact time in the step goes into a queue;
//  3. the earliest valid event is resolved (Richardson 1994 bounce, Perrine (2011) eq. (2.2) for
//     P_y); the two particles' capsules are searched again with their new velocities (so a partner
//     that only the new path reaches is found) and only their pairs are predicted again. Events
//     of a particle that has moved on are recognised by a version counter and dropped.
// Pair quantities are computed from the lower id's side with the canonical relative image, so
// every rank holding a pair computes it to the same bits.
namespace ringpatch::collide {

// What an event did. With aggregates: merge (the pair stuck), liberation (members freed, then a
// bounce of free spheres), rigid_bounce (the frictionless impact of two bodies).
enum class Outcome : std::int32_t {
  bounce = 0,
  overlap_bounce = 1,
  backstep = 2,
  adjust = 3,
  merge = 4,
  liberation = 5,
  rigid_bounce = 6
};

// A resolved event: the raw material of the collision log.
struct CollisionEvent {
  double time;                  // drift time (s from the start of the drift)
  std::uint64_t first, second;  // ids, first < second
  double normal_speed;          // |u . n| before the impact (m/s)
  Outcome outcome;
  std::int32_t image_x, image_y;  // box of the second relative to the first
};

using OverlapStrategy = config::OverlapStrategy;  // collisions.overlap

struct DriftSettings {
  double dt = 0;
  ImageGeometry images;
  Restitution restitution;
  double eps_t = 1;
  OverlapStrategy overlap = OverlapStrategy::repel;
  bool hill = false;  // patch frame: P_y by eq. (2.2) and spins relative to Omega z at contacts
  double omega = 0;
  // Rigid aggregates (nullptr: none, and the drift is exactly the hard-sphere one), as the
  // drift sees them (body_model.hpp); members' movers must carry body, member and box.
  BodyModel* bodies = nullptr;
  // Keep each mover's event history (history_hash): only ranks that verify each other's share of
  // the drift read it, and it costs a hash per touched mover per event (every member of a body).
  bool keep_histories = true;
  // Keep the energy ledger (energy_ledger.hpp): read only, a few flops per event and two sums
  // over the movers per drift.
  bool energy_ledger = true;
};

class EventDrift final : private DriftAccess {
 public:
  // Moves `movers` through the drift, resolving every contact among the `appearances`.
  void run(std::vector<Mover>& movers, const std::vector<Appearance>& appearances,
           const DriftSettings& settings);

  // The events resolved in the last run, in the order they were processed.
  const std::vector<CollisionEvent>& events() const { return events_; }
  // Whether a local mover left its envelope (the known set may then be incomplete).
  bool envelope_exceeded() const { return envelope_exceeded_; }
  // For each mover, the latest drift time up to which its path influenced a local mover (through
  // chains of events, a body's members as one), or -infinity; the hash of its events up to a
  // given time (a member's include every event on its body).
  std::vector<double> influence_times(const std::vector<Mover>& movers) const;
  std::uint64_t history_hash(std::uint32_t mover, double until) const;

  // The movers of each event (same order as events()).
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& event_movers() const {
    return event_movers_;
  }
  // A re-search lists a box grown by this many radii, so that small changes of a large body's
  // path (a moonlet hit by a metre-size particle) need no new search.
  static constexpr double search_pad = 0.01;
  // Collisions of one pair in one step after which it bounces elastically (inelastic collapse).
  static constexpr std::uint32_t collapse_limit = 32;
  // A drift that resolves more events than this per particle (and 1e5) has a contact that never
  // ends; it stops with an internal error instead of filling the memory.
  static constexpr std::size_t event_limit_per_mover = 64;
  // Revisions of one predicted contact of a rotating aggregate before it is taken as it is.
  static constexpr std::uint32_t max_revisions = 8;

  // The pairs that overlap at the end of the drift and involve a local mover, each once (every
  // such pair is a candidate: the swept capsules hold the final spheres).
  std::vector<OverlapPair> final_overlaps() const;

  // What the events of the last run did to the random kinetic energy (events with a local first
  // mover; the start and end sums over local free movers and every body).
  const EnergyLedger& ledger() const { return ledger_; }

  // Candidate pairs examined (the search's work), for the benchmark.
  std::size_t candidate_count() const { return candidates_; }

 private:
  struct Partner {
    std::uint32_t mover;
    std::uint32_t pair;            // the pair's index in kept_ (both sides share it)
    std::int8_t image_x, image_y;  // of the partner relative to this mover
    std::uint32_t collisions;      // of the pair in this step (counted on one side)
    bool settled = false;          // the pair stuck or broke at an impact of this step
    bool jammed = false;  // left to overlap for the rest of the step: never predicted again
  };
  // Each mover's partners as a linked list in one flat array (few per mover; no allocations).
  class PartnerLists {
    struct Link {
      Partner partner;
      std::int32_t next;
    };

   public:
    struct Iterator {
      Link* links;
      std::int32_t k;
      Partner& operator*() const { return links[k].partner; }
      Iterator& operator++() {
        k = links[k].next;
        return *this;
      }
      bool operator!=(const Iterator& o) const { return k != o.k; }
    };
    struct Range {
      Link* links;
      std::int32_t first;
      Iterator begin() const { return {links, first}; }
      Iterator end() const { return {links, -1}; }
    };
    void reset(std::size_t movers) {
      head_.assign(movers, -1);
      links_.clear();
    }
    void push(std::uint32_t m, const Partner& p) {
      links_.push_back({p, head_[m]});
      head_[m] = static_cast<std::int32_t>(links_.size() - 1);
    }
    bool empty(std::uint32_t m) const { return head_[m] < 0; }
    Range operator[](std::uint32_t m) { return {links_.data(), head_[m]}; }
    Range operator[](std::uint32_t m) const { return {const_cast<Link*>(links_.data()), head_[m]}; }

   private:
    std::vector<std::int32_t> head_;
    std::vector<Link> links_;
  };
  struct Pending {
    double time;
    std::uint64_t first_id, second_id;
    std::uint32_t a, b;  // movers, a has the lower id
    std::int8_t image_x, image_y;
    std::uint32_t version_a, version_b;
    Outcome kind;
    std::uint32_t revisions;  // times this contact was predicted again from an exact state
  };
  // A mover's position, velocity and acceleration at drift time t >= since: straight for free
  // particles, the second-order expansion (centripetal term of the body's patch spin) for members.
  struct Motion {
    Vec3 position, velocity, acceleration;
  };
  Motion motion_at(const Mover& m, double t) const;
  struct Later {
    bool operator()(const Pending& x, const Pending& y) const;
  };
  struct Record {  // an event as seen by one of its movers, for histories
    double time;
    std::uint64_t hash;     // of the mover's history including this event
    std::int64_t previous;  // the mover's previous record, or -1
  };

  void add_partner(std::uint32_t a, std::uint32_t b, int ix, int iy);
  // The pair's side of mover k now (kept_predictions.hpp).
  PairSide side_of(std::uint32_t mover) const;
  // Predicts a touched member's pair again unless its prediction stands (verified on request).
  void predict_touched(std::uint32_t k, const Partner& partner);
  // The members a listed body's event must touch: those outside its listing and those with a
  // pair due; `all` (the queue restarted): every member with partners.
  void members_due(std::uint32_t body, bool all, std::vector<std::uint32_t>& out);
  // Tests: that the members an event left untouched have every pair standing.
  void verify_untouched(std::uint32_t body);
  // `renew`: list the capsule even if the old one holds it (the mover's body changed).
  void search(std::uint32_t mover, double from) { search(mover, from, false); }
  void predict(std::uint32_t a, const Partner& p, std::uint32_t revisions = 0);
  // The first drift time from now (infinity: none) at which the expansion of a pair with a
  // member, r + v t + curvature t^2 / 2 (gap = |r|^2 - reach^2), touches: predict's solve.
  double curved_contact(const Vec3& r, const Vec3& v, const Vec3& curvature, double gap,
                        bool closing, double horizon) const;
  void resolve(const Pending& e);
  // The steps of run: the per-drift state, every appearance's capsule listed (their bounding
  // boxes returned, `region` grown to hold them), the bodies' listings and curvatures, the
  // candidate pairs, the queue until it is empty.
  void start(std::vector<Mover>& movers, const std::vector<Appearance>& appearances,
             const DriftSettings& settings);
  std::vector<Box3> list_capsules(Box3& region);
  void start_bodies();
  // Bins the listed capsules in the grid, and makes partners of those that meet.
  void find_pairs(const Box3& region, const std::vector<Box3>& boxes);
  void process_events();
  // Rigid aggregates (body_model.hpp). A mover's place in its body seen through an image (its
  // member box less the image): two members of one body at one place are the body's own image
  // of each other, never a pair; at different places they meet through a periodic image of the
  // body, which predict reports as an error when they touch (the body spans the patch).
  struct BodyPlace {
    std::int32_t body;
    std::int32_t box_x, box_y;
    static BodyPlace of(const Mover& m, int image_x, int image_y) {
      return {m.body, m.box_x - image_x, m.box_y - image_y};
    }
    bool same_body_image(const BodyPlace& o) const {
      return body >= 0 && body == o.body && box_x == o.box_x && box_y == o.box_y;
    }
    // The place as one number, equal for two places exactly when same_body_image holds (boxes
    // are a few images from the body's, far inside 16 bits); CellGrid::lone for a free mover.
    std::uint64_t group() const {
      if (body < 0) return CellGrid::lone;
      return std::uint64_t{static_cast<std::uint32_t>(body)} << 32 |
             std::uint64_t{static_cast<std::uint16_t>(box_x)} << 16 |
             std::uint64_t{static_cast<std::uint16_t>(box_y)};
    }
  };
  // Whether b's appearance in image (ix, iy) relative to a is b's place in a's own body.
  static bool same_image_of_body(const Mover& a, const Mover& b, int ix, int iy);
  // Members of one body through a periodic image that touch: the error of a body across the patch.
  void check_own_image(const Mover& p, const Mover& q, int ix, int iy, double t0) const;
  Vec3 image_at(int ix, int iy, double t) const {
    return settings_->images.offset(ix, iy) + settings_->images.velocity_shift(ix) * t;
  }
  // Members' movers follow their body lazily, so that an event on a large body does not rewrite
  // all its members: body_changed marks the body's state new, current(k) brings mover k to its
  // body's state (position, velocity, spin at the body's time) when it is read.
  // The synced state (synced_, member_curvature_) is mutable: reading a mover may sync it.
  void body_changed(std::uint32_t body) override;
  // sync places a member whose body changed; the test for it stays inline (free movers and
  // synced members cost no call).
  void sync(std::uint32_t mover) const;
  const Mover& current(std::uint32_t mover) const {
    const Mover& m = (*movers_)[mover];
    if (m.is_member() && synced_[mover] != body_state_[static_cast<std::size_t>(m.body)])
      sync(mover);
    return m;
  }
  Mover& current(std::uint32_t mover) override {
    Mover& m = (*movers_)[mover];
    if (m.is_member() && synced_[mover] != body_state_[static_cast<std::size_t>(m.body)])
      sync(mover);
    return m;
  }
  void move_to(std::uint32_t mover, double t);
  double exact_gap(const Pending& e, double t) const;
  // An event with bodies (or with the sticking rules on), in named steps: the jammed-pair guard,
  // the contact time revised on the exact paths (false: predicted again instead), the reaction
  // (merge, liberation, bounce), then the bookkeeping of every mover whose path changed.
  struct BodyEvent {
    std::vector<std::uint32_t> touched;       // movers whose paths changed (repeats allowed)
    std::vector<std::uint32_t> fresh;         // movers to search afresh (liberations)
    std::vector<std::uint32_t> moved_bodies;  // bodies whose motion changed
    Outcome kind;
  };
  void resolve_with_bodies(const Pending& e);
  bool jam(const Pending& e, Partner* pair);
  bool refine_contact(const Pending& e, double& t);
  void react(const Pending& e, Partner* pair, const Assessment& assessed, Mover& p, Mover& q,
             const Vec3& n, const Vec3& shift, double t, BodyEvent& event);
  void finish_event(const Pending& e, double t, double normal_speed, BodyEvent& event);
  // The bodies an event changed (each once), their P_y, turn and whether their listing holds.
  std::vector<std::uint32_t> bodies_changed_by(const BodyEvent& event, double t);
  // Appends to `touched` the members of the moved bodies the event touches (each once).
  // With histories: the event into the histories of the members of changed bodies not touched.
  void record_untouched(const std::vector<std::uint32_t>& changed_bodies, const Pending& e,
                        double t, Outcome kind);
  void touch_members(const std::vector<std::uint32_t>& changed_bodies,
                     std::vector<std::uint32_t>& touched);
  // A touched mover's P_y, envelope test, version and history.
  void settle_touched(std::uint32_t mover, const Pending& e, double t, Outcome kind);
  Partner* pair_of(const Pending& e);  // the pair's entry on its lower id's side
  double restitution_of(Partner* pair, double normal_speed, double collapsed = 1.0);
  void finish_bodies();
  // DriftAccess: what the bodies' side asks of the drift.
  const DriftSettings& settings() const override { return *settings_; }
  std::vector<Mover>& movers() override { return *movers_; }
  bool is_current(std::uint32_t mover) const override;
  Vec3& curvature(std::uint32_t mover) override { return member_curvature_[mover]; }
  bool has_partners(std::uint32_t mover) const override { return !partners_.empty(mover); }
  void search(std::uint32_t mover, double t, bool renew) override;
  bool listed_inside_envelope(std::uint32_t mover, double slack) const override;
  std::uint64_t outside_listed(std::uint32_t mover, double t) const override;
  // The searches after an event: the free movers of `touched` each, `bodies` by their listing.
  void search_touched(const std::vector<std::uint32_t>& touched,
                      const std::vector<std::uint32_t>& bodies,
                      const std::vector<std::uint32_t>& fresh, double t);
  void adjust_overlaps();
  void record(std::uint32_t m, double time, std::uint64_t partner, Outcome kind);
  // A body's state in the histories: its COM, velocity and spin (space axes).
  std::array<Vec3, 3> body_record(std::uint32_t b) const;
  void record(std::uint32_t m, double time, std::uint64_t partner, Outcome kind,
              const std::array<Vec3, 3>& state);
  // The energy ledger: E_rand (free, members) of the movers `set` at drift time t, each free
  // mover and each body once; a body's from its state (valid at t).
  struct EnergyShare {
    double free = 0, members = 0, internal = 0;  // internal: of members, about the COMs
  };
  [[gnu::noinline]] EnergyShare energy_of(const std::uint32_t* set, std::size_t count, double t);
  [[gnu::noinline]] void add_body_energy(std::uint32_t body, EnergyShare& share);
  double shear_rate() const { return settings_->hill ? 1.5 * settings_->omega : 0.0; }
  [[gnu::noinline]] void enter(LedgerKind kind, std::uint32_t first, const EnergyShare& before,
                               const EnergyShare& after);
  [[gnu::noinline]] EnergyShare drift_energy(
      double t);  // local free movers at t and every live body

  std::vector<Mover>* movers_ = nullptr;
  const DriftSettings* settings_ = nullptr;
  BodyModel* bodies_ = nullptr;
  bool quartic_ = false, refines_ = false, sticking_ = false;  // the bodies' options, per run
  std::vector<Appearance> appearances_;
  // Appearances of mover m: appearance_list_[appearance_start_[m] .. appearance_start_[m + 1]).
  std::vector<std::uint32_t> appearance_start_, appearance_list_;
  PartnerLists partners_;
  std::vector<std::uint32_t> versions_;
  std::vector<Pending> queue_;  // a binary heap
  // Per appearance: the capsule (its sphere, grown by a pad, swept along its path) it was last
  // listed and searched with. A pair is a candidate when the capsules meet (tested on their
  // bounding boxes first): for a moonlet far fewer pairs than its box holds.
  struct Capsule {
    Vec3 from, to;
    double radius;
    Box3 box() const { return Box3::swept(from, to, radius); }
  };
  Capsule capsule_of(const Appearance& a, double from, double pad) const;
  static bool meet(const Capsule& a, const Capsule& b);
  static bool holds(const Capsule& outer, const Capsule& inner);
  std::vector<Capsule> listed_;
  mutable std::vector<std::uint64_t> synced_;  // per mover: the body state it shows
  // Per member's mover: the centripetal acceleration w x (w x arm) of its body's rotation when it
  // was placed, for the curved prediction (motion_at) without the body's matrices.
  mutable std::vector<Vec3> member_curvature_;
  std::vector<std::uint64_t> body_state_;  // per body slot
  KeptPredictions kept_;                   // the pairs' clearances, the bodies' queues
  bool verifies_ = false;                  // the bodies' option, per run
  std::uint64_t next_state_ = 0;
  std::vector<std::uint32_t> body_stamp_;      // resolve_with_bodies' once-per-event mark of bodies
  std::vector<double> body_turn_;              // and their BodyModel::turn at the event
  std::vector<std::uint32_t> body_kept_;       // stamp: the body's listing holds after the event
  std::vector<std::uint32_t> body_moved_;      // stamp: the body's motion changed in the event
  std::vector<std::uint32_t> member_scratch_;  // touch_members' list of one body
  std::vector<std::uint32_t> spared_bodies_;   // touch_members' bodies touched by their dues
  CellGrid grid_;
  std::vector<CollisionEvent> events_;
  std::vector<std::uint32_t> touch_stamp_;  // resolve_with_bodies' once-per-event mark
  std::uint32_t touch_epoch_ = 0;
  std::vector<Record> records_;
  std::vector<std::int64_t> last_record_;
  std::vector<std::int64_t> start_aggregate_;  // movers' bodies at the start (with histories)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> event_movers_;
  bool envelope_exceeded_ = false;
  std::size_t candidates_ = 0;
  EnergyLedger ledger_;
  std::vector<std::uint32_t> ledger_stamp_, ledger_body_stamp_;  // energy_of's once-per-set marks
  std::uint32_t ledger_epoch_ = 0;
};

}  // namespace ringpatch::collide
