// src/scene/scene.cpp — parameters to Scene, with the cross-key checks.
#include "ringpatch/scene/scene.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch {
double Scene::orbital_period() const {
  return constants::two_pi / omega;
}

namespace {

using config::Key;

// The cross-key checks of the modules' keys (each names the file and line of the key at fault).
void check_modules(const config::Params& p, const Scene& s) {
  const config::Settings& c = p.settings();
  if (s.enabled.aggregates && c.aggregates.frag_limit < c.aggregates.merge_limit)
    throw config_error(
        p.origin(Key::aggregates_frag_limit) +
        ": aggregates.frag_limit = " + std::to_string(c.aggregates.frag_limit) +
        " is below aggregates.merge_limit = " + std::to_string(c.aggregates.merge_limit) + " (" +
        p.origin(Key::aggregates_merge_limit) +
        "); impacts between them would both stick and break: expected frag_limit "
        ">= merge_limit");
  if (c.patch.azimuthal_wrap == config::AzimuthalWrap::random) {
    if (s.frame != Frame::patch)
      throw config_error(p.origin(Key::patch_azimuthal_wrap) +
                         ": patch.azimuthal_wrap = \"random\" needs scene.frame = \"patch\"");
    const bool given =
        c.patch.wrap_sigma_x > 0 || c.patch.wrap_sigma_y > 0 || c.patch.wrap_sigma_z > 0;
    if (!given && c.patch.wrap_dispersion_from.empty())
      throw config_error(p.origin(Key::patch_azimuthal_wrap) +
                         ": patch.azimuthal_wrap = \"random\" needs the equilibrium dispersion: "
                         "patch.wrap_sigma_x/y/z (m/s), or patch.wrap_dispersion_from = a snapshot "
                         "of an equilibrated run");
    if (c.patch.wrap_strip_max <= c.patch.wrap_strip_min)
      throw config_error(p.origin(Key::patch_wrap_strip_max) +
                         ": patch.wrap_strip_max must be above patch.wrap_strip_min");
  }
  if (c.perturber.enabled) {
    if (s.frame != Frame::patch)
      throw config_error(p.origin(Key::perturber_enabled) +
                         ": perturber.enabled = true needs scene.frame = \"patch\" (the "
                         "perturber moves on Hill's epicycle about the patch centre)");
    if (!(c.perturber.mass > 0))
      throw config_error(p.origin(Key::perturber_mass) +
                         ": perturber.mass must be positive with perturber.enabled = true");
  }
  if (c.output.accelerations && !s.enabled.gravity)
    throw config_error(p.origin(Key::output_accelerations) +
                       ": output.accelerations = true writes "
                       "self-gravity accelerations, but gravity.enabled is false");
}

// The cross-key checks of the patch and the run.
void check_patch_and_run(const config::Params& p, const Scene& s) {
  if (p.is_set(Key::run_orbits) && p.is_set(Key::run_t_end) &&
      p.on_command_line(Key::run_orbits) == p.on_command_line(Key::run_t_end))
    throw config_error(p.origin(Key::run_t_end) + ": run.t_end and run.orbits (" +
                       p.origin(Key::run_orbits) + ") both give the length of the run; keep one");
  // Hill's equations are linearised in r/a (Perrine (2011) §1.3): a patch comparable to its orbit
  // is not a patch.
  if (s.frame == Frame::patch && std::max(s.lx, s.ly) > 0.01 * s.orbit_radius)
    throw config_error(p.origin(Key::patch_ly) + ": the patch (" + std::to_string(s.lx) + " x " +
                       std::to_string(s.ly) +
                       " m) must be much smaller than scene.orbit_radius "
                       "for Hill's linearised equations; keep it below 1% of the orbit radius");
  if (s.dt > 0.05 * s.orbital_period())
    throw config_error(p.origin(Key::run_dt) + ": run.dt = " + std::to_string(s.dt) +
                       " s is more than 1/20 of an orbit (" + std::to_string(s.orbital_period()) +
                       " s); the leapfrog would not resolve the epicycles");
}

}  // namespace

Scene Scene::from(const config::Params& p) {
  const config::Settings& c = p.settings();
  Scene s;
  s.frame = c.scene.frame;
  s.central_gm = c.scene.central_gm;
  s.orbit_radius = c.scene.orbit_radius;
  s.omega = std::sqrt(s.central_gm / (s.orbit_radius * s.orbit_radius * s.orbit_radius));
  s.omega_z = s.omega;
  s.lx = c.patch.lx;
  s.ly = c.patch.ly;
  s.replicas = static_cast<int>(c.patch.replicas);
  s.dt = c.run.dt;
  s.enabled.gravity = c.gravity.enabled;
  s.enabled.collisions = c.collisions.enabled;
  s.enabled.aggregates = c.aggregates.enabled;
  s.enabled.perturber = c.perturber.enabled;
  check_modules(p, s);
  check_patch_and_run(p, s);
  return s;
}

std::int64_t final_step(const config::Params& p, const Scene& scene, double start_time) {
  // One length key: run.t_end, or run.orbits; a --set of either overrides the file's other.
  const config::Settings& c = p.settings();
  const bool by_end =
      c.run.t_end && (!p.is_set(Key::run_orbits) || p.on_command_line(Key::run_t_end));
  const double span = by_end ? *c.run.t_end - start_time : c.run.orbits * scene.orbital_period();
  if (span < 0)
    throw config_error(p.origin(Key::run_t_end) + ": run.t_end = " + std::to_string(*c.run.t_end) +
                       " s is before the start time of the initial state (" +
                       std::to_string(start_time) + " s)");
  // The last step reaches or passes the end time; the tolerance keeps 2.0/0.5 from becoming 5.
  return static_cast<std::int64_t>(std::ceil(span / scene.dt - 1e-9));
}

}  // namespace ringpatch
