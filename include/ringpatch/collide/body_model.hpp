// ringpatch/collide/body_model.hpp — what the event drift needs from rigid bodies, owned by the
// drift and implemented by the aggregate module: members' motion and stray bounds, body
// listings, the reaction to a contact (merge, liberation, rigid bounce) and the bodies' energy.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ringpatch/collide/known_set.hpp"
#include "ringpatch/collide/prediction_bound.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/core/vector.hpp"

// The hard-sphere engine (candidates, the grid, the queue, free bounces, overlaps, histories,
// partners) knows a body only through this: its members are movers carrying body, member and
// box (known_set.hpp), and the engine brings a member's mover to its body's state lazily
// (DriftAccess::current). Values cross the interface as stored or finished quantities (a norm,
// a bound), so the engine's arithmetic on them is the arithmetic it always did.
namespace ringpatch::collide {

struct DriftSettings;

// What the bodies' side may ask of the event drift during a drift (EventDrift provides it).
class DriftAccess {
 public:
  virtual const DriftSettings& settings() const = 0;
  virtual std::vector<Mover>& movers() = 0;
  // Mover k brought to its body's state (members follow their bodies lazily).
  virtual Mover& current(std::uint32_t mover) = 0;
  // Whether mover k shows its body's latest state already.
  virtual bool is_current(std::uint32_t mover) const = 0;
  // Where a member's centripetal term of the curved prediction is kept.
  virtual Vec3& curvature(std::uint32_t mover) = 0;
  // The body's state changed: its members are placed again when next read.
  virtual void body_changed(std::uint32_t body) = 0;
  virtual bool has_partners(std::uint32_t mover) const = 0;
  // Lists mover k's capsules from drift time t and searches them (`renew`: even if held).
  virtual void search(std::uint32_t mover, double t, bool renew) = 0;
  // Whether the capsule mover k's own place is listed with, grown by `slack`, is in its envelope.
  virtual bool listed_inside_envelope(std::uint32_t mover, double slack) const = 0;
  // Appearances of mover k whose capsule from t is not inside their listed one (tests).
  virtual std::uint64_t outside_listed(std::uint32_t mover, double t) const = 0;

 protected:
  ~DriftAccess() = default;
};

// Counters of one drift.
struct BodyCounters {
  // listings_kept: events after which a body needed no search of its listed members;
  // listing_violations: members the listing bound spared wrongly (only with verify_listings).
  // predictions_kept: pair predictions of touched members the path bound spared after events on
  // bodies (with verify_listings also those of the members left untouched);
  // prediction_violations: those that would have queued a contact, and pairs of untouched
  // members that did not stand (only with verify_listings).
  std::uint64_t merges = 0, liberations = 0, refinements = 0, misses = 0, jammed = 0,
                listings_kept = 0, listing_violations = 0, predictions_kept = 0,
                prediction_violations = 0;
};

// What an impact does by the sticking rules (Perrine (2011) §2.2).
enum class Decision : std::uint8_t { bounce, merge, liberate };

// A contact about to be resolved, as the bodies judge it.
struct Assessment {
  bool closing = false;     // the contact points approach (else the exact paths do not meet)
  double normal_speed = 0;  // of the contact points along the normal (m/s)
  bool decides = false;     // the sticking rules decide this contact
  Decision decision = Decision::bounce;
};

// What the capsule of a member needs: its body's COM velocity (frame of box (0, 0)), the
// member's arm length and the stray per metre of arm until the end of the drift.
struct MemberReach {
  Vec3 velocity;
  double arm = 0, turn = 0;
};

// The share of E_rand of a body (energy_ledger.hpp): its members' total and, of it, the motion
// about the COM.
struct BodyEnergy {
  double members = 0, internal = 0;
};

// The rigid bodies of one drift. Bodies are numbered by slot; merges and liberations add slots
// and kill others.
class BodyModel {
 public:
  virtual ~BodyModel() = default;

  // Per drift, before anything else: the drift it serves (kept until the next begin), and the
  // per-mover bookkeeping reset for its movers.
  virtual void begin(DriftAccess& drift) = 0;
  virtual std::uint32_t body_count() const = 0;
  virtual bool alive(std::uint32_t body) const = 0;
  virtual const std::vector<std::uint32_t>& movers_of(std::uint32_t body) const = 0;
  // The mover of the body's member with the lowest particle id: the rank holding it counts the
  // body once (energy) and reports it (aggregate::lowest_member).
  virtual std::uint32_t lowest_member(std::uint32_t body) const = 0;
  // " (N members, D m across)": for the message of a body touching its own image.
  virtual std::string describe(std::uint32_t body) const = 0;
  // Options: contacts revised on the exact paths; the quartic prediction; sticking rules on.
  virtual bool refines() const = 0;
  virtual bool quartic() const = 0;
  virtual bool sticking() const = 0;
  // Tests: every bound that spares work (listings, predictions) checked against the work.
  virtual bool verifies() const = 0;

  // ---- Motion ----
  // The COM's velocity (frame of box (0, 0)), a member's arm length, and the stray per metre of
  // arm between drift time `from` and the end of the drift (a bound on the arm's turn); all
  // three for a member's capsule at once.
  virtual Vec3 velocity(std::uint32_t body) const = 0;
  virtual double arm_length(const Mover& member) const = 0;
  virtual double turn(std::uint32_t body, double from) const = 0;
  virtual MemberReach reach(const Mover& member, double from) const = 0;
  // The member's mover at its body's state, and its centripetal acceleration w x (w x arm).
  virtual void place(Mover& member, Vec3& curvature) const = 0;
  virtual Vec3 curvature(std::uint32_t body, std::size_t member) const = 0;
  // The body's motion now: for the bound on how far its members' predictions moved, and (COM,
  // velocity, spin) as its state in the histories compared across ranks.
  virtual BodyMotion motion(std::uint32_t body) const = 0;
  // Integrates a body forward to drift time t.
  virtual void advance(std::uint32_t body, double t) = 0;
  // Where a member really is at t (the body integrated on a copy), in its mover's frame.
  virtual Vec3 exact_position(const Mover& member, double t) const = 0;

  // ---- Listings (a body's members listed together; one bound proves them still inside) ----
  virtual void start_listing(std::uint32_t body, double t) = 0;
  virtual bool still_listed(std::uint32_t body, double t) const = 0;
  // Whether every local member's listed capsule lies in its envelope.
  virtual bool listing_within_envelopes(std::uint32_t body) const = 0;
  // Whether member `mover` of `body` is listed with its body's listing (and the listing within
  // the envelopes).
  virtual bool listed_with_body(std::uint32_t mover, std::uint32_t body) const = 0;
  // A member of `body` was searched on its own; got its first partner.
  virtual void listed_alone(std::uint32_t mover, std::uint32_t body) = 0;
  virtual void partnered(std::uint32_t mover, std::uint32_t body) = 0;
  // The members of a body whose listing holds that an event may touch: those outside the listing
  // and, with `partnered`, those with partners (O(surface)); appended to `out`.
  virtual void members_to_touch(std::uint32_t body, bool partnered,
                                std::vector<std::uint32_t>& out) = 0;
  // The searches of a body after an event: its loose members, or the whole body listed again
  // when its listing failed (`kept` false) or too many are loose. `fresh`: sorted movers whose
  // pairs were never partners.
  virtual void search_after_event(std::uint32_t body, bool kept,
                                  const std::vector<std::uint32_t>& fresh, double t) = 0;

  // ---- Reaction to a contact of movers a, b (b in image (ix, iy) of a) at drift time t ----
  // n: unit normal from a to b; shift: the velocity shift of b's image; `settled`: the pair
  // already stuck or broke in this step.
  virtual Assessment assess(const Mover& a, const Mover& b, const Vec3& n, const Vec3& shift,
                            bool settled) const = 0;
  // The pair sticks; returns the body slot of the merged body.
  virtual std::uint32_t merge(std::uint32_t a, std::uint32_t b, int ix, int iy, double t) = 0;
  // Frees `mover` from its body and splits the rest; returns the freed members and one member of
  // each remaining part (whose bodies' motion changed), and adds to `fresh` those with pairs that
  // were never partners.
  virtual std::vector<std::uint32_t> liberate(std::uint32_t mover, double t,
                                              std::vector<std::uint32_t>& fresh) = 0;
  // The frictionless non-central impact (at least one side a member); appends the bodies whose
  // motion changed.
  virtual void rigid_bounce(Mover& a, Mover& b, const Vec3& n, const Vec3& shift, double eps_n,
                            std::vector<std::uint32_t>& moved) = 0;
  // After an event changed the body's motion: its P_y (Perrine (2011) eq. (2.2)) at t.
  virtual void motion_changed(std::uint32_t body, double t) = 0;

  // ---- The energy ledger ----
  virtual BodyEnergy energy(std::uint32_t body, double shear_rate) = 0;

  BodyCounters counters;
};

// The owner of the bodies between drifts (the aggregate module): a BodyModel for each drift.
class BodyOwner {
 public:
  // How far each particle of `store` may stray from its straight drift path.
  virtual const std::vector<double>& extra_reach(const ParticleStore& store, double dt) = 0;
  // Every body's COM at the start of the drift, sorted by id (the known set meets bodies whole).
  virtual const std::vector<BodyCentre>& body_centres() = 0;
  // The bodies with a member among the movers at the start of the drift, each whole: members
  // not among the movers are appended as movers placed from their body (owner -1, no
  // appearance); attaches members to the movers (found among them by particle id).
  virtual BodyModel& begin_drift(std::vector<Mover>& movers, double time, double dt) = 0;
  // Collective. Takes the bodies back after the drift (each body from the rank owning its
  // lowest-id member) and writes the local members' aggregate ids.
  virtual void end_drift(const std::vector<Mover>& movers, ParticleStore& particles) = 0;

 protected:
  ~BodyOwner() = default;
};

}  // namespace ringpatch::collide
