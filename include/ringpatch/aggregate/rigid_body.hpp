// ringpatch/aggregate/rigid_body.hpp — one cohesive rigid aggregate (Perrine (2011) §2.2, §2.3.1):
// its state and members' body-frame offsets, assembled from members (merging) and taken apart
// (liberation: connected pieces or one body with holes).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "ringpatch/collide/overlaps.hpp"
#include "ringpatch/config/choices.hpp"
#include "ringpatch/core/vector.hpp"

// Frames (§2.3.1): body axes are the principal axes; the patch frame rotates at Omega z relative
// to the space (inertial) frame, with which it is aligned at the start of each rotation interval
// (the t = 0 simplification of §2.3.3), so Lambda maps body axes to patch and space axes at once.
// The spin kept here is inertial; seen from the patch a body turns at Lambda spin - Omega z.
//
// Members are placed by offsets from the centre of mass, never by wrapped positions: an aggregate
// straddling a periodic boundary has its true COM and inertia by construction (§2.3.2, Fig. 2.2),
// and no "smaller than half a patch" guess is needed.
namespace ringpatch::aggregate {

// A member as stored in its aggregate.
struct Member {
  std::uint64_t id = 0;        // particle id
  Vec3 offset = Vec3::Zero();  // stored: RigidBody::offset gives it from the COM in body axes
  double mass = 0, radius = 0;
};

// A particle's state, as it enters an aggregate (positions unwrapped around the others).
struct MemberState {
  std::uint64_t id = 0;
  double mass = 0, radius = 0;
  Vec3 position = Vec3::Zero();  // patch frame, unwrapped (near the other members)
  Vec3 velocity = Vec3::Zero();  // patch frame, consistent with the unwrapped position
  Vec3 spin = Vec3::Zero();      // space frame (inertial)
};

struct RigidBody {
  std::int64_t id = -1;  // AggregateIDs value
  double mass = 0;
  Vec3 centre = Vec3::Zero();           // COM, patch frame
  Vec3 velocity = Vec3::Zero();         // COM velocity, patch frame
  double momentum_y = 0;                // canonical P_y of the COM (Quinn et al. 2010)
  Mat3 orientation = Mat3::Identity();  // Lambda: body -> patch (columns: principal axes)
  Vec3 moments = Vec3::Zero();          // principal moments I1 <= I2 <= I3 (kg m^2)
  Vec3 spin = Vec3::Zero();             // inertial angular velocity, body axes (rad/s)
  std::vector<Member> members;
  // The stored offsets' frame: member k sits at stored_axes * members[k].offset + stored_shift
  // from the COM in body axes. A merge or liberation moves the COM and turns the principal axes;
  // it updates these two instead of rewriting every member's offset, so an event costs O(1) on
  // a body of thousands of members. settle_offsets() writes them into the offsets; outside the
  // collision drift every body is settled (identity and zero), as files and messages hold it.
  Mat3 stored_axes = Mat3::Identity();
  Vec3 stored_shift = Vec3::Zero();
  // max over members of |members[k].offset| + radius (exact when settled; a bound once members
  // have left in a drift).
  double stored_reach = 0;

  // The radius of the sphere about the COM holding every member (exact when settled, else a
  // bound: |stored_axes o + stored_shift| <= |o| + |stored_shift|).
  double enclosing_radius() const { return stored_reach + stored_shift.norm(); }

  // Inertial angular velocity in patch axes, and as seen in the rotating patch (frame_rate =
  // Omega).
  Vec3 space_spin() const { return orientation * spin; }
  Vec3 patch_spin(double frame_rate) const { return space_spin() - Vec3(0, 0, frame_rate); }
  // Inertia tensor in patch axes, Lambda diag(I) Lambda^T, and its inverse.
  Mat3 inertia() const;
  Mat3 inverse_inertia() const;
  // Inertial angular momentum about the COM, patch axes.
  Vec3 angular_momentum() const;
  // Offset of member k from the COM in patch axes, and its velocity relative to the COM as seen
  // in the patch (rigid motion: patch spin x offset).
  Vec3 offset(std::size_t k) const { return stored_axes * members[k].offset + stored_shift; }
  Vec3 arm(std::size_t k) const { return orientation * offset(k); }
  Vec3 relative_velocity(std::size_t k, double frame_rate) const {
    return patch_spin(frame_rate).cross(arm(k));
  }
  // Member k's state (unwrapped position, rigid-body velocity, the body's inertial spin).
  MemberState member_state(std::size_t k, double frame_rate) const;
  // Sets the spin from an inertial angular momentum given in patch axes (spin = I^-1 L).
  void set_angular_momentum(const Vec3& momentum);
  // Writes the stored frame into the offsets (O(members)) and makes enclosing_radius exact.
  void settle_offsets();
};

// The index of the member with the lowest particle id: a body's representative wherever one rank
// or one order must be chosen for it whatever the rank count (it counts and reports the body; new
// bodies are numbered in this member's order).
std::size_t lowest_member(const RigidBody& body);

// The rigid body made of `members` (two or more): COM, COM velocity, inertia of the spheres about
// the COM, principal axes (Eigen's self-adjoint eigen-decomposition, right-handed), and the spin
// that carries the members' total inertial angular momentum about the COM — orbital m d x (v_rel +
// Omega z x d) plus each sphere's own (2/5) m R^2 spin. Linear and angular momentum are those of
// the members exactly (to round-off); the kinetic energy of motion not rigid is lost (a merger).
// `frame_rate` = Omega in the patch frame, 0 in an inertial one.
RigidBody assemble(const std::vector<MemberState>& members, double frame_rate, std::int64_t id);

// Adds `joining` (a free particle, or another body's members as a second RigidBody) to `body` in
// place, the result being assemble() of all the members to round-off: mass, COM and its velocity
// by weighted sums, the inertia tensor about the new COM by the parallel-axis theorem (Steiner)
// from the two parts' own tensors, the inertial angular momentum about it from the parts' own plus
// their orbital terms, then principal axes again. Members keep their order, the joining ones
// appended; the host's offsets are re-expressed through its stored frame (O(1)), the joining
// ones stored in it (O(joining)). `joining` is in `body`'s frame (positions unwrapped near it).
void absorb(RigidBody& body, const MemberState& joining, double frame_rate);
void absorb(RigidBody& body, const RigidBody& joining, double frame_rate);

// The functions below that look for touching members compare distances between stored offsets,
// which are those of body axes in any stored frame (a rotation and a shift).
//
// The groups of members that touch one another (centre distance <= (R_i + R_j)(1 + tolerance)),
// found by sweep and prune on the stored offsets: O(members log members). Each group lists
// member indices in ascending order; groups are ordered by their first member. Relative tolerance
// of the touching test (the "no holes" split): members stuck where a predicted contact left a small
// gap or overlap still count as touching.
constexpr double touching_tolerance = 1e-2;

std::vector<std::vector<std::size_t>> connected_components(const RigidBody& body,
                                                           double tolerance = touching_tolerance);

// Calls f(j, k) (j < k) for every pair of members whose centres are closer than
// (R_j + R_k) * reach_factor, by sweep and prune along the longest extent of the body-frame
// offsets: O(members log members) and a slab of neighbours each.
void for_each_close_pair(const RigidBody& body, double reach_factor,
                         const std::function<void(std::size_t, std::size_t)>& f);

// Whether the body, which is connected, stays connected without the members `leaving`: shown
// when every remaining member touching a leaving one reaches the others through remaining
// members near the leaving ones (then any path through a leaving member has a detour). O(members)
// plus the few hundred members around them; false means only "not shown here" (split it).
bool stays_connected_without(const RigidBody& body, const std::vector<std::size_t>& leaving,
                             double tolerance = touching_tolerance);

// Members of one body that overlap (frozen overlaps, Perrine (2011) §2.3.6: they cannot be
// corrected while the bond holds), deeper than `tolerance` of R_j + R_k.
collide::OverlapStats frozen_overlaps(const RigidBody& body, double tolerance);

// What is left when the members `leaving` (indices) are liberated: they go free with the body's
// rigid motion (the rigid velocity at their place and the body's inertial spin). With
// Remainder::connected_pieces the rest falls into its connected groups (two or more members become
// rigid bodies keeping that motion, single members go free; the largest group keeps the body's id,
// others take next_id++). With Remainder::one_body (Perrine (2011) §2.2: "bodies cannot split")
// the rest stays one rigid body with the body's id, holes and all, its mass, COM and inertia
// updated by subtracting the leaving members. A single remaining member goes free either way.
// Linear and angular momentum are the body's to round-off.
struct Breakup {
  std::vector<MemberState> freed;  // the liberated members and the lone ones
  std::vector<RigidBody> parts;
  // Where each came from: the body's member index of every freed one, and of every part's
  // members in the part's order (so callers map members to their own records without a search).
  std::vector<std::size_t> freed_from;
  std::vector<std::vector<std::size_t>> parts_from;
};
Breakup break_up(const RigidBody& body, const std::vector<std::size_t>& leaving, double frame_rate,
                 std::int64_t& next_id,
                 config::Remainder remainder = config::Remainder::connected_pieces);

// One member taken out of a body that stays one rigid body (holes allowed, or its rest shown
// connected), in place and in O(1): the member's mass, first moment and inertia about the COM
// subtracted, the inertia moved to the new COM (Steiner) and re-diagonalised, the stored frame
// updated; the last member takes the leaving one's index. The rest keeps the rigid motion (the
// same inertial spin, the rigid velocity at the new COM): momenta are conserved exactly. Returns
// the member's state as it leaves (break_up's freed state). Only where detachable(): two or more
// members stay, holding at least half the mass (else the subtraction's round-off could exceed
// that of a fresh sum, and break_up re-assembles the rest).
bool detachable(const RigidBody& body, std::size_t k);
MemberState detach(RigidBody& body, std::size_t k, double frame_rate);

}  // namespace ringpatch::aggregate
