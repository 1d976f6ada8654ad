// ringpatch/collide/restitution.hpp — coefficients of normal restitution as functions of the
// normal impact speed (Perrine (2011) eq. (3.1) and its references), one function per law, and
// the law a scene selects (`collisions.restitution`, `eps_n`, `v_star`, `restitution_floor`).
#pragma once

#include "ringpatch/config/settings.hpp"

namespace ringpatch::collide {

// Borderies, Goldreich & Tremaine (1984), as used by Porco et al. (2008) and Perrine (2011)
// eq. (3.1): with x = v*/v_n, eps = sqrt(-(2/3) x^2 + sqrt((10/3) x^2 - (5/9) x^4)) for
// v_n > v*, and 1 at and below v* (where the formula reaches 1).
double borderies_restitution(double normal_speed, double v_star);

// Bridges, Hatzes & Lin (1984) frost-covered ice: eps = (v_n / v_c)^-0.234, v_c = 0.0077 cm/s,
// at most 1.
double bridges_restitution(double normal_speed);
inline constexpr double bridges_speed_scale = 7.7e-5;  // m/s

using RestitutionLaw = config::RestitutionLaw;  // collisions.restitution

struct Restitution {
  RestitutionLaw law = RestitutionLaw::borderies;
  double eps_n = 0.5;    // the constant law's value
  double v_star = 1e-5;  // m/s, Borderies
  double floor = 0;      // no law returns less

  // eps for a normal impact speed |u . n| (m/s).
  double operator()(double normal_speed) const;

  static Restitution from(const config::Settings& settings);
};

}  // namespace ringpatch::collide
