// src/collide/restitution.cpp — the restitution laws.
#include "ringpatch/collide/restitution.hpp"

#include <algorithm>
#include <cmath>

namespace ringpatch::collide {

double borderies_restitution(double v, double v_star) {
  if (!(v > v_star)) return 1.0;
  const double x2 = (v_star / v) * (v_star / v);
  return std::sqrt(-2.0 / 3.0 * x2 + std::sqrt(10.0 / 3.0 * x2 - 5.0 / 9.0 * x2 * x2));
}

double bridges_restitution(double v) {
  if (!(v > bridges_speed_scale)) return 1.0;
  return std::pow(v / bridges_speed_scale, -0.234);
}

double Restitution::operator()(double v) const {
  double eps = eps_n;
  if (law == RestitutionLaw::borderies) eps = borderies_restitution(v, v_star);
  if (law == RestitutionLaw::bridges) eps = bridges_restitution(v);
  return std::max(eps, floor);
}

Restitution Restitution::from(const config::Settings& c) {
  Restitution r;
  r.law = c.collisions.restitution;
  r.eps_n = c.collisions.eps_n;
  r.v_star = c.collisions.v_star;
  r.floor = c.collisions.restitution_floor;
  return r;
}

}  // namespace ringpatch::collide
