// src/run/assemble_modules.cpp — the enabled physics modules into a Simulation, one way for all:
// settings from the typed parameters, then the module.
#include "ringpatch/run/assemble_modules.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "ringpatch/analysis/ring_structure.hpp"
#include "ringpatch/collide/overlap_repulsion.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/gravity/perturber.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/run/run_report.hpp"
#include "ringpatch/scene/random_wrap.hpp"

namespace ringpatch::run {
namespace {

// The random wrap's dispersion: as given, or measured in patch.wrap_dispersion_from (read on
// the root, relative to the shear; Perrine (2011) §5.1.1 took it from a separate equilibrated run).
RandomWrapSettings random_wrap_settings(const parallel::Communicator& comm,
                                        const config::Params& params) {
  RandomWrapSettings s = RandomWrapSettings::from(params.settings());
  const std::string& from = params.settings().patch.wrap_dispersion_from;
  if (!from.empty()) {
    parallel::collective(comm, [&] {
      if (comm.is_root() && !std::filesystem::exists(from))
        throw input_error(params.origin(config::Key::patch_wrap_dispersion_from) + ": '" + from +
                          "' does not exist");
    });
    // Read in parts, measured over all of them.
    const io::StateFile state = io::read_state_file(comm, from);
    const analysis::PatchGeometry g{state.header.lx, state.header.ly, state.header.omega, 0.0};
    const analysis::Dispersion d = analysis::velocity_dispersion(comm, state.particles, g);
    s.sigma_x = d.sigma_x();
    s.sigma_y = d.sigma_y();
    s.sigma_z = d.sigma_z();
  }
  std::ostringstream line;
  line << "random wrap (Perrine (2011) §5.1.1): re-entering particles get sigma = (" << s.sigma_x
       << ", " << s.sigma_y << ", " << s.sigma_z << ") m/s"
       << (from.empty() ? "" : " measured in " + from);
  if (s.strip_min > 0 || std::isfinite(s.strip_max))
    line << ", for guiding centres " << s.strip_min << " <= |x| < " << s.strip_max << " m";
  say(comm, line.str());
  return s;
}

}  // namespace

Modules assemble_modules(Simulation& sim, const Scene& scene, const parallel::Communicator& comm,
                         const config::Params& params, const aggregate::AggregateTable* stored) {
  const config::Settings& settings = params.settings();
  Modules m;
  if (scene.enabled.gravity) {
    auto module = std::make_unique<gravity::SelfGravity>(
        scene, gravity::GravitySettings::from(settings), comm);
    m.gravity = module.get();
    sim.add_force(std::move(module));
  }
  if (scene.enabled.perturber)
    sim.add_force(
        std::make_unique<gravity::Perturber>(scene, gravity::PerturberOrbit::from(settings)));
  if (settings.patch.azimuthal_wrap == config::AzimuthalWrap::random)
    sim.set_random_wrap(std::make_unique<RandomWrap>(scene, random_wrap_settings(comm, params)));
  if (scene.enabled.collisions) {
    auto module = std::make_unique<collide::Collisions>(scene, comm,
                                                        collide::CollisionSettings::from(settings));
    m.collisions = module.get();
    sim.set_drift(std::move(module));
    if (settings.collisions.overlap == config::OverlapStrategy::repel)
      sim.add_force(std::make_unique<collide::OverlapRepulsion>(
          *m.collisions, collide::RepulsionSettings::from(settings)));
  }
  if (scene.enabled.aggregates) {
    m.aggregates = std::make_shared<aggregate::Aggregates>(
        scene, comm, aggregate::AggregateSettings::from(settings));
    m.aggregates->adopt(sim.particles(), sim.time(), stored);
    sim.set_aggregates(m.aggregates);
    if (m.collisions) m.collisions->attach(m.aggregates);
  }
  return m;
}

}  // namespace ringpatch::run
