// src/aggregate/loads.cpp — COM acceleration, torque and bond loads of a rigid aggregate
// (Perrine (2011) §2.3.4).
#include "ringpatch/aggregate/loads.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::aggregate {

BodyLoad body_load(const RigidBody& body, const std::vector<Vec3>& accelerations,
                   const TidalField& tides) {
  BodyLoad load;
  for (std::size_t k = 0; k < body.members.size(); ++k)
    load.acceleration += body.members[k].mass * accelerations[k];
  load.acceleration /= body.mass;
  for (std::size_t k = 0; k < body.members.size(); ++k)
    load.torque += body.members[k].mass * body.arm(k).cross(accelerations[k] - load.acceleration);
  // The planet's gravity gradient (Perrine (2011) §2.3.4: tides align the long axis radially):
  // sum m d x (T d) = 3 Omega^2 x^ x (I x^) + (Omega^2 - Omega_z^2) z^ x (I z^).
  const Mat3 inertia = body.inertia();
  const double w2 = tides.omega * tides.omega, wz2 = tides.omega_z * tides.omega_z;
  load.torque += 3 * w2 * Vec3::UnitX().cross(inertia.col(0)) +
                 (w2 - wz2) * Vec3::UnitZ().cross(inertia.col(2));
  return load;
}

Vec3 angular_acceleration(const RigidBody& body, const Vec3& torque) {
  const Vec3 w = body.space_spin();
  return body.inverse_inertia() * (torque - w.cross(body.inertia() * w));
}

BondLoad bond_load(const RigidBody& body, std::size_t member, const Vec3& member_acceleration,
                   const BodyLoad& load, const Vec3& angular_acceleration,
                   const TidalField& tides) {
  const Vec3 d = body.arm(member), w = body.space_spin();
  const Vec3 rigid = w.cross(w.cross(d)) + angular_acceleration.cross(d);
  const Vec3 f = rigid - (member_acceleration - load.acceleration) - tides.on(d);
  const double length = d.norm();
  if (length == 0) return {0.0, f.norm()};
  const Vec3 along = d / length;
  const double radial = f.dot(along);
  return {-radial, (f - radial * along).norm()};
}

bool Strength::fails(const RigidBody& body, std::size_t member, const BondLoad& load) const {
  const Member& m = body.members[member];
  const double scale = exponent == 0 ? 1.0 : std::pow(body.enclosing_radius(), exponent);
  const double per_mass = constants::pi * m.radius * m.radius / m.mass * scale;
  return load.tensile > tensile * per_mass || load.shear > shear * per_mass;
}

}  // namespace ringpatch::aggregate
