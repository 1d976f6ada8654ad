// src/scene/scene.cpp — parameters to Scene, with the cross-key checks.
#include "ringpatch/scene/scene.hpp"

#include <cmath>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch {
double Scene::orbital_period() const {
  return constants::two_pi / omega;
}

Scene Scene::from(const config::Params& p) {
  Scene s;
  s.frame = p.choice<Frame>(
      "scene.frame",
      {{"patch", Frame::patch}, {"inertial", Frame::inertial}, {"periodic", Frame::periodic}});
  s.central_gm = p.real("scene.central_gm");
  s.orbit_radius = p.real("scene.orbit_radius");
  s.omega = std::sqrt(s.central_gm / (s.orbit_radius * s.orbit_radius * s.orbit_radius));
  s.omega_z = s.omega;
  s.lx = p.real("patch.lx");
  s.ly = p.real("patch.ly");
  s.replicas = static_cast<int>(p.integer("patch.replicas"));
  s.dt = p.real("run.dt");
  s.enabled.gravity = p.boolean("gravity.enabled");

  s.enabled.collisions = p.boolean("collisions.enabled");
  s.enabled.aggregates = p.boolean("aggregates.enabled");
  if (s.enabled.aggregates && p.real("aggregates.frag_limit") < p.real("aggregates.merge_limit"))
    throw config_error(
        p.origin("aggregates.frag_limit") +
        ": aggregates.frag_limit = " + std::to_string(p.real("aggregates.frag_limit")) +
        " is below aggregates.merge_limit = " + std::to_string(p.real("aggregates.merge_limit")) +
        " (" + p.origin("aggregates.merge_limit") +
        "); impacts between them would both stick and break: expected frag_limit "
        ">= merge_limit");
  if (p.text("patch.azimuthal_wrap") == "random") {
    if (s.frame != Frame::patch)
      throw config_error(p.origin("patch.azimuthal_wrap") +
                         ": patch.azimuthal_wrap = \"random\" needs scene.frame = \"patch\"");
    const bool given = p.real("patch.wrap_sigma_x") > 0 || p.real("patch.wrap_sigma_y") > 0 ||
                       p.real("patch.wrap_sigma_z") > 0;
    if (!given && p.text("patch.wrap_dispersion_from").empty())
      throw config_error(p.origin("patch.azimuthal_wrap") +
                         ": patch.azimuthal_wrap = \"random\" needs the equilibrium dispersion: "
                         "patch.wrap_sigma_x/y/z (m/s), or patch.wrap_dispersion_from = a snapshot "
                         "of an equilibrated run");
    if (p.real("patch.wrap_strip_max") <= p.real("patch.wrap_strip_min"))
      throw config_error(p.origin("patch.wrap_strip_max") +
                         ": patch.wrap_strip_max must be above patch.wrap_strip_min");
  }
  if (p.boolean("perturber.enabled")) {
    if (s.frame != Frame::patch)
      throw config_error(p.origin("perturber.enabled") +
                         ": perturber.enabled = true needs scene.frame = \"patch\" (the "
                         "perturber moves on Hill's epicycle about the patch centre)");
    if (!(p.real("perturber.mass") > 0))
      throw config_error(p.origin("perturber.mass") +
                         ": perturber.mass must be positive with perturber.enabled = true");
  }

  if (p.boolean("output.accelerations") && !s.enabled.gravity)
    throw config_error(p.origin("output.accelerations") +
                       ": output.accelerations = true writes "
                       "self-gravity accelerations, but gravity.enabled is false");
  if (p.is_set("run.orbits") && p.is_set("run.t_end") &&
      p.on_command_line("run.orbits") == p.on_command_line("run.t_end"))
    throw config_error(p.origin("run.t_end") + ": run.t_end and run.orbits (" +
                       p.origin("run.orbits") + ") both give the length of the run; keep one");
  // Hill's equations are linearised in r/a (Perrine (2011) §1.3): a patch comparable to its orbit
  // is not a patch.
  if (s.frame == Frame::patch && std::max(s.lx, s.ly) > 0.01 * s.orbit_radius)
    throw config_error(p.origin("patch.ly") + ": the patch (" + std::to_string(s.lx) + " x " +
                       std::to_string(s.ly) +
                       " m) must be much smaller than scene.orbit_radius "
                       "for Hill's linearised equations; keep it below 1% of the orbit radius");
  if (s.dt > 0.05 * s.orbital_period())
    throw config_error(p.origin("run.dt") + ": run.dt = " + std::to_string(s.dt) +
                       " s is more than 1/20 of an orbit (" + std::to_string(s.orbital_period()) +
                       " s); the leapfrog would not resolve the epicycles");
  return s;
}

std::int64_t final_step(const config::Params& p, const Scene& scene, double start_time) {
  // One length key: run.t_end, or run.orbits; a --set of either overrides the file's other.
  const bool by_end =
      p.is_set("run.t_end") && (!p.is_set("run.orbits") || p.on_command_line("run.t_end"));
  const double span =
      by_end ? p.real("run.t_end") - start_time : p.real("run.orbits") * scene.orbital_period();
  if (span < 0)
    throw config_error(
        p.origin("run.t_end") + ": run.t_end = " + std::to_string(p.real("run.t_end")) +
        " s is before the start time of the initial state (" + std::to_string(start_time) + " s)");
  // The last step reaches or passes the end time; the tolerance keeps 2.0/0.5 from becoming 5.
  return static_cast<std::int64_t>(std::ceil(span / scene.dt - 1e-9));
}

}  // namespace ringpatch
