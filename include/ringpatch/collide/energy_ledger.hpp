// ringpatch/collide/energy_ledger.hpp — the random kinetic energy (relative to the local shear flow
// of Hill's equations, Perrine (2011) §1.3) that each kind of collision event adds or removes: a
// measurement of what heats or cools the ring, read only (it changes no particle).
#pragma once

#include <array>
#include <cstdint>

#include "ringpatch/core/vector.hpp"

// E_rand = sum_i m_i |v_i - u(x_i)|^2 / 2 with u(x) = -(3/2) Omega x e_y (translation only: the
// spheres' own spins are not in it). Members move rigidly with their body (v_i = V + w x r_i, w
// the spin seen in the patch), so a body's share follows from its mass, COM state, patch spin and
// the members' second moments (aggregate/body_energy.hpp), without a sum over its members.
namespace ringpatch::collide {

enum class LedgerKind : std::uint8_t {
  free_bounce = 0,  // two free spheres (hard-sphere bounce, also overlap bounces and backsteps)
  free_body = 1,    // a free sphere and a body's member (rigid impact)
  body_body = 2,    // members of two bodies (rigid impact)
  merge = 3,        // the pair stuck
  liberation = 4,   // members freed by the impact, then the bounce
  count = 5
};
constexpr const char* ledger_name(LedgerKind k) {
  constexpr const char* names[] = {"free-free", "free-body", "body-body", "merge", "liberation"};
  return names[static_cast<int>(k)];
}

// Per kind: events and the sums of the change of E_rand at the event instant (J), split into the
// free spheres' and the members' shares (a merge moves energy from free to members, a liberation
// back; their sum is the change of the whole).
struct EnergyLedger {
  static constexpr std::size_t kinds = static_cast<std::size_t>(LedgerKind::count);
  std::array<std::uint64_t, kinds> events{};
  std::array<double, kinds> free{}, members{};
  std::array<double, kinds> internal{};  // of `members`: the motion about the bodies' COMs
  // E_rand of the drift's movers (local ones) at its start and end, free and members, summed over
  // drifts: the change over drifts minus the events' is what the straight paths do in the shear.
  double start_free = 0, start_members = 0, end_free = 0, end_members = 0;
  double start_internal = 0, end_internal = 0;  // of the members' sums
  std::uint64_t drifts = 0;
  // Of the first drift's start and the last drift's end (add): their difference less the drifts'
  // is what happens between drifts (the kicks: self-gravity, Hill's terms; the aggregate module).
  double first_free = 0, first_members = 0, last_free = 0, last_members = 0;
  double first_internal = 0, last_internal = 0;

  double total(std::size_t k) const { return free[k] + members[k]; }
  void add(const EnergyLedger& o);
};

// The shear of the flow: du_y/dx = -shear_rate (shear_rate = (3/2) Omega in the patch, else 0).
// Out of line, never inlined: the ledger's arithmetic must not share subexpressions with the
// physics it reads (with -march=native a shared product can change which sums are fused).
double random_energy(double mass, const Vec3& position, const Vec3& velocity, double shear_rate);

}  // namespace ringpatch::collide
