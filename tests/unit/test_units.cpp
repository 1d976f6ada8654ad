// tests/unit/test_units.cpp — the characteristic scales against the values Perrine (2011) prints
// (§1.4, §3.1, §4.5, Appendix A) and Salo's Hill-radius formula; tolerances from the number of
// digits those sources give.
#include <gtest/gtest.h>

#include <cmath>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/units.hpp"

namespace ringpatch::units {
namespace {

constexpr double density = 500;                           // kg/m^3 (§3.1)
const double mass = 4.0 / 3.0 * constants::pi * density;  // of a 1 m particle
double omega_at(double a) {
  return std::sqrt(constants::saturn_gm / (a * a * a));
}

TEST(Units, EscapeSpeedOfTheFiducialParticle) {
  // Table 3.1 caption: v_esc = 0.53 mm/s for R = 1 m, rho = 0.5 g/cm^3; §3.1: frag limits of 1 and
  // 2 v_esc are 0.53 and 1.06 mm/s (two and three digits).
  EXPECT_NEAR(escape_speed(mass, 1.0), 0.53e-3, 0.005e-3);
  EXPECT_NEAR(2 * escape_speed(mass, 1.0), 1.06e-3, 0.005e-3);
  // Two equal particles: the mutual escape speed is the particle's own.
  EXPECT_NEAR(mutual_escape_speed(mass, 1.0, mass, 1.0), escape_speed(mass, 1.0), 1e-18);
}

TEST(Units, OrbitalPeriodsOfTheTwoRings) {
  // §3.1: 8.96 and 14.3 hours at 100,000 and 136,530 km (three digits).
  EXPECT_NEAR(constants::two_pi / omega_at(1.0e8) / 3600, 8.96, 0.005);
  EXPECT_NEAR(constants::two_pi / omega_at(1.3653e8) / 3600, 14.3, 0.05);
}

TEST(Units, CriticalWavelengthsOfThePatches) {
  // §3.1: 880 x 350 m (A ring, Sigma 500, a = 136,530 km) and 695 x 280 m (B ring, Sigma 1000,
  // a = 100,000 km) are 10 x 4 critical wavelengths ("approximately": the third digit).
  const double a_ring = critical_wavelength(500, omega_at(1.3653e8));
  const double b_ring = critical_wavelength(1000, omega_at(1.0e8));
  EXPECT_NEAR(a_ring, 88.0, 1.0);
  EXPECT_NEAR(b_ring, 69.75, 0.75);
}

TEST(Units, ShearSpeedEqualsEscapeSpeedAt106800km) {
  // §4.5: for 0.5 g/cm^3 the shear speed of touching 1 m particles equals v_esc at 106,800 km
  // (four digits; the location a^3 = 27 M / (8 pi rho) depends on the planet's mass only).
  const double v = escape_speed(mass, 1.0);
  double lo = 8e7, hi = 1.4e8;  // shear speed falls outward
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (shear_speed(omega_at(mid), 2.0) > v ? lo : hi) = mid;
  }
  EXPECT_NEAR(lo, 1.068e8, 0.001e8);
}

TEST(Units, HillRadiusRatioMatchesSalosFormula) {
  // Salo et al. (2001): r_h = 0.82 (M / 5.69e26 kg)^(-1/3) (rho / 900 kg m^-3)^(1/3) (a / 1e5 km)
  // for two equal touching particles (two digits).
  const double planet = constants::saturn_gm / constants::gravitational_constant;
  const double a = 1.3653e8;
  const double salo = 0.82 * std::cbrt(5.69e26 / planet) * std::cbrt(density / 900.0) * a / 1e8;
  EXPECT_NEAR(hill_radius_ratio(mass, mass, planet, a, 2.0) / salo, 1.0, 0.01);
}

TEST(Units, BetaConvertsParameterAndLabStrengths) {
  // §1.4: beta = 1e-3 (Hatzes et al. 1991): 100 Pa in the code ~ 1e5 Pa in the lab; beta = 1e-4
  // (Supulver et al. 1997): 100 Pa in the lab ~ 1e-2 Pa in the code. Eq. (A.4): beta = 2 is
  // pkdgrav's full cross-section.
  EXPECT_NEAR(lab_strength(100, 1e-3) / 1e5, 1.0, 1e-3);
  EXPECT_NEAR(parameter_strength(100, 1e-4) / 1e-2, 1.0, 1e-3);
  EXPECT_DOUBLE_EQ(contact_area_fraction(2.0), 1.0);
  EXPECT_NEAR(lab_strength(parameter_strength(37.0, 0.3), 0.3), 37.0, 1e-12);
}

TEST(Units, ImpactPressureOfAppendixA2) {
  // Appendix A.2: v = 0.5 mm/s, R = 1 m, rho = 0.5 g/cm^3, dt = 0.01 s: 25,000 Pa at
  // beta_lab = 1e-3, ~25 Pa at pkdgrav's beta = 2.
  EXPECT_NEAR(impact_pressure(1.0, density, 0.5e-3, 1e-3, 0.01), 25000, 25);
  EXPECT_NEAR(impact_pressure(1.0, density, 0.5e-3, 2.0, 0.01), 25, 1e-9);
  EXPECT_NEAR(impact_speed_for_pressure(25, 1.0, density, 2.0, 0.01), 0.5e-3, 1e-15);
}

TEST(Units, ToomreQIsOneAtTheCriticalDispersion) {
  // Toomre (1964): Q = sigma Omega / (3.36 G Sigma) = 1 at sigma = 3.36 G Sigma / Omega.
  const double omega = omega_at(1.3653e8);
  const double sigma = 3.36 * constants::gravitational_constant * 500 / omega;
  EXPECT_NEAR(toomre_q(sigma, omega, 500), 1.0, 1e-12);
  EXPECT_NEAR(toomre_q(2 * sigma, omega, 500), 2.0, 1e-12);
}

}  // namespace
}  // namespace ringpatch::units
