// src/aggregate/sticking_rules.cpp — the impact rules of Perrine (2011) §2.2 from the settings.
#include "ringpatch/aggregate/sticking_rules.hpp"

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/units.hpp"

namespace ringpatch::aggregate {

double StickingRules::scale(double m1, double r1, double m2, double r2) const {
  if (!in_escape_speeds) return fixed_unit;
  return units::mutual_escape_speed(m1, r1, m2, r2);
}

StickingRules StickingRules::from(const config::Settings& settings) {
  const config::Settings::aggregates_keys& c = settings.aggregates;
  StickingRules r;
  r.enabled = c.enabled;
  r.merge_limit = c.merge_limit;
  r.frag_limit = c.frag_limit;
  r.in_escape_speeds = c.limit_units == config::LimitUnits::v_esc;
  if (c.limit_units == config::LimitUnits::v_esc_fiducial) {
    // One fixed speed for every pair (Perrine (2011) §3.1: 1 v_esc = 0.53 mm/s for 1 m).
    const double radius = settings.initial.radius;
    const double mass =
        4.0 / 3.0 * constants::pi * radius * radius * radius * settings.initial.density;
    r.fixed_unit = units::escape_speed(mass, radius);
  }
  r.total_speed = c.impact_speed == config::ImpactSpeed::total;
  r.every_contact = c.pair_decisions == config::PairDecisions::every_contact;
  r.one_body = c.remainder == config::Remainder::one_body;
  return r;
}

}  // namespace ringpatch::aggregate
