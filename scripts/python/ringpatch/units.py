"""The characteristic scales of a ring patch (Perrine (2011) §1.4 and Appendix A), SI throughout.

One for one with include/ringpatch/core/units.hpp: escape and shear speeds, the critical
wavelength, the Hill-radius ratio, Toomre's Q, the beta conversion between parameter and lab
strengths (eq. (1.2), (A.4)) and the impact pressure of a speed (eq. (A.7), (A.8)).
"""
import math

GRAVITATIONAL_CONSTANT = 6.67430e-11  # m^3 kg^-1 s^-2 (CODATA 2018), as core/constants.hpp
SATURN_GM = 3.7931187e16  # m^3 s^-2 (Jacobson et al. 2006)


def escape_speed(mass, radius):
    """sqrt(2 G m / R): the unit "v_esc" of the merge and fragmentation limits."""
    return math.sqrt(2 * GRAVITATIONAL_CONSTANT * mass / radius)


def mutual_escape_speed(mass1, radius1, mass2, radius2):
    """sqrt(2 G (m1 + m2) / (R1 + R2)) of a colliding pair."""
    return escape_speed(mass1 + mass2, radius1 + radius2)


def shear_speed(omega, contact_distance):
    """(3/2) Omega (R1 + R2): two massless bodies on circular orbits that just touch."""
    return 1.5 * omega * contact_distance


def critical_wavelength(surface_density, omega):
    """Toomre's 4 pi^2 G Sigma / kappa^2 with kappa = Omega."""
    return 4 * math.pi ** 2 * GRAVITATIONAL_CONSTANT * surface_density / omega ** 2


def hill_radius_ratio(mass1, mass2, planet_mass, orbit_radius, contact_distance):
    """((m1 + m2) / (3 M))^(1/3) a / (R1 + R2)."""
    return ((mass1 + mass2) / (3 * planet_mass)) ** (1 / 3) * orbit_radius / contact_distance


def toomre_q(radial_dispersion, omega, surface_density):
    """sigma_x Omega / (3.36 G Sigma)."""
    return radial_dispersion * omega / (3.36 * GRAVITATIONAL_CONSTANT * surface_density)


def contact_area_fraction(beta):
    """beta (1 - beta / 4), eq. (A.4): 1 at pkdgrav's beta = 2, ~beta for beta << 1."""
    return beta * (1 - beta / 4)


def parameter_strength(lab_strength, beta_lab):
    """Eq. (1.2) for any beta: the code's strength of a lab strength measured at beta_lab."""
    return lab_strength * contact_area_fraction(beta_lab)


def lab_strength(parameter_strength, beta_lab):
    """The inverse of parameter_strength."""
    return parameter_strength / contact_area_fraction(beta_lab)


def impact_pressure(radius, density, speed, beta, contact_time):
    """R rho v / (beta (1 - beta / 4) dt), eq. (A.7) without its 4/3 as in eq. (A.8)."""
    return radius * density * speed / (contact_area_fraction(beta) * contact_time)


def impact_speed_for_pressure(pressure, radius, density, beta, contact_time):
    """The impact speed that exerts `pressure` (the inverse of impact_pressure)."""
    return pressure * contact_area_fraction(beta) * contact_time / (radius * density)


def orbital_frequency(orbit_radius, central_gm=SATURN_GM):
    """Keplerian Omega = sqrt(G M / a^3)."""
    return math.sqrt(central_gm / orbit_radius ** 3)
