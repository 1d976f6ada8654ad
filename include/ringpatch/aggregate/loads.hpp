// ringpatch/aggregate/loads.hpp — what the forces do to a rigid aggregate (Perrine (2011) §2.3.4,
// after Perrine et al. 2011a App. A; docs/physics.md "Cohesive rigid aggregates"):
// the COM acceleration, the torque about the COM (member accelerations without Hill terms plus
// the planet's gravity-gradient torque), and the load each bond must carry (stress fragmentation).
#pragma once

#include <vector>

#include "ringpatch/aggregate/rigid_body.hpp"

namespace ringpatch::aggregate {

// The planet's tidal field on an offset d from the COM: T d with T = diag(2 Omega^2, -Omega^2,
// -Omega_z^2) in patch axes (zero in the inertial frame and the periodic box).
struct TidalField {
  double omega = 0, omega_z = 0;
  Vec3 on(const Vec3& d) const {
    return {2 * omega * omega * d[0], -omega * omega * d[1], -omega_z * omega_z * d[2]};
  }
};

// COM acceleration and torque from the members' accelerations (self-gravity and external
// potentials, no Hill terms), `accelerations[k]` for member k:
//   a_com = sum m_k a_k / M,
//   N = sum m_k d_k x (a_k - a_com) + 3 Omega^2 x^ x (I x^) + (Omega^2 - Omega_z^2) z^ x (I z^).
struct BodyLoad {
  Vec3 acceleration = Vec3::Zero();
  Vec3 torque = Vec3::Zero();  // patch (= space) axes
};
BodyLoad body_load(const RigidBody& body, const std::vector<Vec3>& accelerations,
                   const TidalField& tides);

// The inertial angular acceleration (patch axes) under a torque: I^-1 (N - w x I w).
Vec3 angular_acceleration(const RigidBody& body, const Vec3& torque);

// The loads on member k's bond (per unit mass): with d its arm, w the inertial spin, w' the
// angular acceleration, the bond supplies f = [w x (w x d) + w' x d] - (a_k - a_com) - T d;
// tensile = -f . d^ (pulling the member in), shear = |f - (f . d^) d^|.
struct BondLoad {
  double tensile = 0, shear = 0;
};
BondLoad bond_load(const RigidBody& body, std::size_t member, const Vec3& member_acceleration,
                   const BodyLoad& load, const Vec3& angular_acceleration, const TidalField& tides);

// Bond strengths (Pa) and their size scaling S (R / 1 m)^exponent with R the aggregate's
// enclosing radius (Perrine (2011) §2.2 footnote 3); infinity = unbreakable.
struct Strength {
  double tensile = 0, shear = 0, exponent = 0;
  // Whether member k's bond fails: a load above strength * pi R_k^2 / m_k (parameter strength,
  // beta = 2, §2.2).
  bool fails(const RigidBody& body, std::size_t member, const BondLoad& load) const;
};

}  // namespace ringpatch::aggregate
