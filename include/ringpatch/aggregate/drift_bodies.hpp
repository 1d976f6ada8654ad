// ringpatch/aggregate/drift_bodies.hpp — the rigid aggregates during the collision drift
// (Perrine (2011) §2.2, §2.3.5): bodies at their drift times, their listings, and what a contact
// does to them (merge, liberation, rigid bounce); the collision drift's BodyModel.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/aggregate/rotation.hpp"
#include "ringpatch/aggregate/sticking_rules.hpp"
#include "ringpatch/collide/body_model.hpp"

// Members are movers like free particles (so the search, the images and the events are shared),
// but their positions come from their body: COM + Lambda offset, minus the offset of the periodic
// box the member sits in relative to the COM (member box, fixed for the drift). An event on one
// member moves the whole body to the event time.
namespace ringpatch::aggregate {

struct DriftBody {
  RigidBody body;  // valid at drift time `since`; centre in the frame of its box (0, 0)
  double since = 0;
  std::vector<std::uint32_t> movers;  // mover of member k
  bool alive = true;
};

class DriftBodies final : public collide::BodyModel {
 public:
  std::vector<DriftBody> bodies;
  double frame_rate = 0;     // Omega in the patch frame, 0 otherwise
  double dt = 0;             // length of the drift (for eq. (2.2) of new COMs)
  std::int64_t next_id = 0;  // the id a new aggregate takes
  StickingRules rules;
  bool refine = true;  // iterate predicted contact times on the exact paths (§2.3.6 fn. 5)
  bool quartic_prediction = false;  // full quartic prediction instead of the quadratic
  RotationIntegrator* rotation = nullptr;
  // Tests: check every member spared a search by its body's listing against the exact capsule
  // test, and every prediction spared by the path bound against predicting it, counting what
  // the bounds wrongly spared (none, if they are right).
  bool verify_listings = false;

  // How far member k of body b may stray, between drift time `from` (its body's time) and the end
  // of the drift, from the straight line through its position at the COM's velocity: its arm
  // turns by at most |patch spin| (dt - from) (with half again for nutation and torque-free
  // changes of the spin), and never further than across the arm's sphere.
  double turn(const DriftBody& d, double from) const {
    return std::min(2.0, 1.5 * d.body.patch_spin(frame_rate).norm() * (dt - from));
  }

  // collide::BodyModel
  void begin(collide::DriftAccess& drift) override;
  std::uint32_t body_count() const override { return static_cast<std::uint32_t>(bodies.size()); }
  bool alive(std::uint32_t b) const override { return bodies[b].alive; }
  const std::vector<std::uint32_t>& movers_of(std::uint32_t b) const override {
    return bodies[b].movers;
  }
  std::uint32_t lowest_member(std::uint32_t b) const override {
    return bodies[b].movers[aggregate::lowest_member(bodies[b].body)];
  }
  std::string describe(std::uint32_t b) const override;
  bool refines() const override { return refine; }
  bool quartic() const override { return quartic_prediction; }
  bool sticking() const override { return rules.enabled; }
  bool verifies() const override { return verify_listings; }
  Vec3 velocity(std::uint32_t b) const override { return bodies[b].body.velocity; }
  double arm_length(const collide::Mover& member) const override;
  double turn(std::uint32_t b, double from) const override { return turn(bodies[b], from); }
  collide::MemberReach reach(const collide::Mover& member, double from) const override;
  void place(collide::Mover& member, Vec3& curvature) const override;
  Vec3 curvature(std::uint32_t b, std::size_t member) const override;
  collide::BodyMotion motion(std::uint32_t b) const override {
    const DriftBody& d = bodies[b];
    return {
        d.body.centre, d.body.velocity,          d.body.space_spin(), d.body.patch_spin(frame_rate),
        d.since,       d.body.enclosing_radius()};
  }
  // Integrates body b forward to drift time t: COM on its straight drift path, rotation by
  // Euler's equations (torque-free: torques are kicks of the step) with the frame turn.
  void advance(std::uint32_t b, double t) override;
  Vec3 exact_position(const collide::Mover& member, double t) const override;
  void start_listing(std::uint32_t b, double t) override;
  bool still_listed(std::uint32_t b, double t) const override;
  bool listing_within_envelopes(std::uint32_t b) const override;
  bool listed_with_body(std::uint32_t mover, std::uint32_t b) const override;
  void listed_alone(std::uint32_t mover, std::uint32_t b) override;
  void partnered(std::uint32_t mover, std::uint32_t b) override;
  void members_to_touch(std::uint32_t b, bool partnered, std::vector<std::uint32_t>& out) override;
  void search_after_event(std::uint32_t b, bool kept, const std::vector<std::uint32_t>& fresh,
                          double t) override;
  collide::Assessment assess(const collide::Mover& a, const collide::Mover& b, const Vec3& n,
                             const Vec3& shift, bool settled) const override;
  std::uint32_t merge(std::uint32_t a, std::uint32_t b, int ix, int iy, double t) override;
  std::vector<std::uint32_t> liberate(std::uint32_t mover, double t,
                                      std::vector<std::uint32_t>& fresh) override;
  void rigid_bounce(collide::Mover& a, collide::Mover& b, const Vec3& n, const Vec3& shift,
                    double eps_n, std::vector<std::uint32_t>& moved) override;
  void motion_changed(std::uint32_t b, double t) override;
  collide::BodyEnergy energy(std::uint32_t b, double shear_rate) override;

 private:
  // A body whose members were all listed together, at one drift time and from one state of the
  // body. After an event on it, one bound (still_listed) shows that every such member's new
  // capsule lies inside its listed one, so the body needs no search: an event on a large body
  // costs O(1) searches instead of O(members) holds tests. The pose is kept in
  // today's body axes across re-assemblies (merge, liberation), so the bound survives them.
  struct Listing {
    std::uint64_t epoch = 0;  // 0: none; the members listed with it carry the same number
    double time = 0;          // drift time of the listing
    Vec3 centre = Vec3::Zero(), velocity = Vec3::Zero();  // COM and its velocity then
    Mat3 orientation = Mat3::Identity();                  // Lambda then, for today's offsets
    Vec3 listed_centre = Vec3::Zero();  // the COM the listed arms were measured from
    double turn = 0;                    // DriftBodies::turn then
    double smallest_pad = 0;            // of the members listed
    bool within_envelopes = false;      // every local member's listed capsule in its envelope
  };
  // The round-off of member positions and capsules of body d: the slack of both listing tests.
  double position_round_off(const DriftBody& d) const;
  // The listing of a body carried onto `after`, re-assembled at drift time t from a body with
  // this centre and orientation at t, whose members sit `frame` boxes further in `after`'s frame.
  Listing carried(const Listing& listing, const Vec3& centre_before, const Mat3& orientation_before,
                  const RigidBody& after, int frame_x, int frame_y, double t) const;
  Listing& listing_of(std::uint32_t body);
  // Lists (renews) every member of the body at drift time t, then starts its listing.
  void list_body(std::uint32_t body, double t);
  void place(collide::Mover& member, const DriftBody& d, Vec3& curvature) const;
  Vec3 image_at(int ix, int iy, double t) const {
    return images_->offset(ix, iy) + images_->velocity_shift(ix) * t;
  }
  std::vector<std::uint32_t>& partnered_of(std::uint32_t body);
  std::vector<std::uint32_t>& loose_of(std::uint32_t body);
  void mark_loose(std::uint32_t mover, std::uint32_t body);
  void joined(std::uint32_t mover, std::uint32_t body);  // a mover that joined `body` in a merge
  void forget_lists(std::uint32_t body);                 // its partnered and loose lists emptied

  collide::DriftAccess* drift_ = nullptr;
  const collide::ImageGeometry* images_ = nullptr;  // the drift's, read by every placement
  std::vector<Listing> listings_;                   // per body slot
  std::vector<std::uint64_t> listed_epoch_;         // per mover: the listing its capsules belong to
  std::uint64_t next_epoch_ = 1;
  // Per body slot: its members with partners (the only ones with predictions), and those that may
  // be outside its listing (listed_epoch_ differs; a superset, each once by in_loose_). With them
  // an event on a body whose listing holds touches its surface, not all its members.
  std::vector<std::vector<std::uint32_t>> partnered_, loose_;
  std::vector<std::uint8_t> in_loose_;  // per mover
  // Per body slot: its member count and their sum of (2/5) m R^2, kept up to date by merges and
  // liberations (own_inertia_changed: from `before` to `after` members, the sum moved by
  // `change`; after = 0 drops it) so that the ledger's body energy costs O(1) per event.
  std::vector<std::pair<std::size_t, double>> own_inertia_;
  void own_inertia_changed(std::uint32_t b, std::size_t before, std::size_t after, double change);
  // A liberated member's mover made free with the state it leaves with (placed at the event time,
  // its velocity out of its member box's frame).
  void set_free(std::uint32_t mover, const MemberState& freed);
  // liberate when the rest stays one body: in place, O(1).
  std::vector<std::uint32_t> detach_member(std::uint32_t mover, double t,
                                           std::vector<std::uint32_t>& fresh);
};

}  // namespace ringpatch::aggregate
