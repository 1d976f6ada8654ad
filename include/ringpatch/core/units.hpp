// ringpatch/core/units.hpp — the characteristic scales of a ring patch (Perrine (2011) §1.4 and
// Appendix A): escape and shear speeds, the critical wavelength, the Hill-radius ratio, Toomre's
// Q, the beta conversion between parameter and lab strengths and the impact pressure of a speed.
// SI throughout; scripts/python/ringpatch/units.py mirrors these one for one.
#pragma once

namespace ringpatch::units {

// Escape speed from a sphere, sqrt(2 G m / R) (§1.4; the unit "v_esc" of the merge and
// fragmentation limits), and the mutual one of a pair, sqrt(2 G (m1 + m2) / (R1 + R2)).
double escape_speed(double mass, double radius);
double mutual_escape_speed(double mass1, double radius1, double mass2, double radius2);

// Shear speed of two massless bodies on circular orbits that just touch, (3/2) Omega (R1 + R2)
// (§1.4, Wisdom & Tremaine 1988).
double shear_speed(double omega, double contact_distance);

// Toomre's critical wavelength 4 pi^2 G Sigma / kappa^2 with kappa = Omega (§1.4).
double critical_wavelength(double surface_density, double omega);

// Hill radius of a pair over their contact distance, ((m1 + m2) / (3 M))^(1/3) a / (R1 + R2):
// below ~1 a touching pair cannot stay bound by its own gravity.
double hill_radius_ratio(double mass1, double mass2, double planet_mass, double orbit_radius,
                         double contact_distance);

// Toomre's Q = sigma_x Omega / (3.36 G Sigma) of a particle disc.
double toomre_q(double radial_dispersion, double omega, double surface_density);

// Contact area of two spheres overlapping by beta = d / R over their cross-section,
// beta (1 - beta / 4) (eq. (A.4); = beta for beta << 1, eq. (A.5); = 1 at pkdgrav's beta = 2).
double contact_area_fraction(double beta);
// Strengths: parameter = lab x contact area fraction of the lab's beta (eq. (1.2), general beta
// by eq. (A.4)); lab = parameter / that fraction.
double parameter_strength(double lab_strength, double beta_lab);
double lab_strength(double parameter_strength, double beta_lab);

// Pressure of an impact at speed v on a sphere of radius R and density rho over a contact time
// dt, P = R rho v / (beta (1 - beta / 4) dt) (eq. (A.7), the factor 4/3 neglected as in eq. (A.8)).
double impact_pressure(double radius, double density, double speed, double beta,
                       double contact_time);
// The inverse: the impact speed that exerts a given pressure.
double impact_speed_for_pressure(double pressure, double radius, double density, double beta,
                                 double contact_time);

}  // namespace ringpatch::units
