// src/run/initial_state.cpp — random, file or checkpoint initial states.
#include "ringpatch/run/initial_state.hpp"

#include "ringpatch/core/error.hpp"
#include "ringpatch/scene/random_ring.hpp"

namespace ringpatch::run {

InitialState make_initial_state(const parallel::Communicator& comm, const config::Params& params,
                                const Scene& scene, const std::string& checkpoint) {
  InitialState s;
  if (!checkpoint.empty()) {
    io::StateFile f = io::read_state_file(comm, checkpoint);
    if (!f.progress || !f.has_momentum_y)
      throw input_error("'" + checkpoint +
                        "' is not a checkpoint (no /Checkpoint group); "
                        "use it as initial.file instead");
    s.particles = std::move(f.particles);
    s.particle_count = f.header.particle_count;
    s.time = f.header.time;
    s.step = f.header.step;
    s.progress = f.progress;
    s.aggregates = std::move(f.aggregates);
    s.origin = "checkpoint " + checkpoint + " (step " + std::to_string(s.step) + ")";
    return s;
  }
  if (params.text("initial.source") == "file") {
    if (!params.has("initial.file"))
      throw config_error(params.origin("initial.source") +
                         ": initial.source = \"file\" needs initial.file");
    const std::string& path = params.text("initial.file");
    io::StateFile f;
    try {
      f = io::read_state_file(comm, path);
    } catch (const Error& e) {
      throw Error(e.code(), params.origin("initial.file") + ": initial.file " + e.what());
    }
    s.particles = std::move(f.particles);
    s.particle_count = f.header.particle_count;
    s.time = f.header.time;
    s.aggregates = std::move(f.aggregates);
    if (!f.has_momentum_y || !scene.has_hill_terms()) {
      const double two_omega = scene.has_hill_terms() ? 2 * scene.omega : 0.0;
      auto& p = s.particles;
      for (std::size_t i = 0; i < p.size(); ++i)
        p.momentum_y[i] = p.velocity[1][i] + two_omega * p.position[0][i];
    }
    s.origin = "file " + path;
    return s;
  }
  const RandomRingSpec spec = RandomRingSpec::from(params);
  s.particle_count = spec.particle_count(scene);
  // One rank draws the whole population so the result cannot depend on the rank count; the
  // first rebalance spreads it.
  parallel::collective(comm, [&] {
    if (comm.is_root()) s.particles = generate_random_ring(scene, spec);
  });
  s.origin = "random (Perrine (2011) §3.1, seed " + std::to_string(spec.seed) + ")";
  return s;
}

}  // namespace ringpatch::run
