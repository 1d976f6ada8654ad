// src/core/units.cpp — the characteristic scales of Perrine (2011) §1.4 and Appendix A.
#include "ringpatch/core/units.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::units {

namespace {
constexpr double G = constants::gravitational_constant;
}

double escape_speed(double mass, double radius) {
  return std::sqrt(2 * G * mass / radius);
}

double mutual_escape_speed(double mass1, double radius1, double mass2, double radius2) {
  return escape_speed(mass1 + mass2, radius1 + radius2);
}

double shear_speed(double omega, double contact_distance) {
  return 1.5 * omega * contact_distance;
}

double critical_wavelength(double surface_density, double omega) {
  return 4 * constants::pi * constants::pi * G * surface_density / (omega * omega);
}

double hill_radius_ratio(double mass1, double mass2, double planet_mass, double orbit_radius,
                         double contact_distance) {
  return std::cbrt((mass1 + mass2) / (3 * planet_mass)) * orbit_radius / contact_distance;
}

double toomre_q(double radial_dispersion, double omega, double surface_density) {
  return radial_dispersion * omega / (3.36 * G * surface_density);
}

double contact_area_fraction(double beta) {
  return beta * (1 - beta / 4);
}

double parameter_strength(double lab_strength, double beta_lab) {
  return lab_strength * contact_area_fraction(beta_lab);
}

double lab_strength(double parameter_strength, double beta_lab) {
  return parameter_strength / contact_area_fraction(beta_lab);
}

double impact_pressure(double radius, double density, double speed, double beta,
                       double contact_time) {
  return radius * density * speed / (contact_area_fraction(beta) * contact_time);
}

double impact_speed_for_pressure(double pressure, double radius, double density, double beta,
                                 double contact_time) {
  return pressure * contact_area_fraction(beta) * contact_time / (radius * density);
}

}  // namespace ringpatch::units
