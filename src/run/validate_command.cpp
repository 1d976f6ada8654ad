// src/run/validate_command.cpp — `ringpatch validate`: the resolved parameters with their
// origins, the derived quantities and the characteristic scales of the scene.
#include <cstdio>
#include <sstream>

#include "ringpatch/aggregate/sticking_rules.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/units.hpp"
#include "ringpatch/run/commands.hpp"
#include "ringpatch/run/run_report.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::run {
namespace {

// Appendix A's aggregate scales: the limits in mm/s, the impact pressure and the lab strength.
std::string aggregate_scales(const config::Settings& settings, double radius, double density,
                             double v_esc) {
  const config::Settings::aggregates_keys& a = settings.aggregates;
  const aggregate::StickingRules rules = aggregate::StickingRules::from(settings);
  const double unit = rules.in_escape_speeds ? v_esc : rules.fixed_unit;
  const double frag = a.frag_limit * unit;
  const double strength = a.strength_tensile;
  char line[512];
  // Appendix A.2: contact time 0.01 s; pkdgrav's beta = 2 and the frost layers' 1e-3.
  std::snprintf(line, sizeof line,
                "\n# aggregates: merge limit %.4g mm/s, frag limit %.4g mm/s (impact pressure "
                "%.3g Pa at beta = 2, eq. (A.8), contact 0.01 s); tensile strength %g Pa = "
                "%.3g Pa in the lab at beta_lab = 1e-3 (eq. (1.2))",
                1e3 * a.merge_limit * unit, 1e3 * frag,
                units::impact_pressure(radius, density, frag, 2.0, 0.01), strength,
                units::lab_strength(strength, 1e-3));
  return line;
}

// The scales of Perrine (2011) §1.4 and Appendix A for the scene's particles (of the random
// population's mean radius; a file's particles are not read here).
std::string characteristic_scales(const config::Params& params, const Scene& scene) {
  const config::Settings& settings = params.settings();
  if (settings.initial.source != config::InitialSource::random || scene.frame != Frame::patch)
    return "";
  const RandomRingSpec spec = RandomRingSpec::from(params);
  const double radius = 0.5 * (spec.radius_min + spec.radius_max);
  const double mass = 4.0 / 3.0 * constants::pi * radius * radius * radius * spec.density;
  const double v_esc = units::escape_speed(mass, radius);
  const double v_shear = units::shear_speed(scene.omega, 2 * radius);
  const double lambda = units::critical_wavelength(spec.surface_density, scene.omega);
  const double planet = scene.central_gm / constants::gravitational_constant;
  char line[512];
  std::snprintf(line, sizeof line,
                "\n# scales (Perrine (2011) §1.4, R = %g m): v_esc %.4g mm/s, v_shear %.4g mm/s "
                "(v_esc / v_shear %.3g), lambda_crit %.4g m (patch %.3g x %.3g lambda_crit), "
                "r_h %.3g",
                radius, 1e3 * v_esc, 1e3 * v_shear, v_esc / v_shear, lambda, scene.lx / lambda,
                scene.ly / lambda,
                units::hill_radius_ratio(mass, mass, planet, scene.orbit_radius, 2 * radius));
  std::string out = line;
  if (settings.aggregates.enabled) out += aggregate_scales(settings, radius, spec.density, v_esc);
  return out;
}

}  // namespace

int validate(const parallel::Communicator& comm, const std::string& path,
             const std::vector<std::string>& overrides) {
  const config::Params params = load_params(comm, path, overrides);
  const Scene scene = Scene::from(params);
  std::ostringstream s;
  s << params.resolved_toml() << "\n# derived: Omega = " << scene.omega << " 1/s, orbital period "
    << scene.orbital_period() << " s, " << final_step(params, scene, 0.0) << " steps";
  if (params.settings().initial.source == config::InitialSource::random)
    s << ", " << RandomRingSpec::from(params).particle_count(scene) << " particles";
  s << characteristic_scales(params, scene);
  say(comm, s.str());
  return 0;
}

}  // namespace ringpatch::run
