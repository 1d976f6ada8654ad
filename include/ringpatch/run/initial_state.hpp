// ringpatch/run/initial_state.hpp — where a run's particles come from: random initial conditions
// (Perrine (2011) §3.1), an initial-condition file, or a checkpoint to continue from.
#pragma once

#include <optional>
#include <string>

#include "ringpatch/config/params.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::run {

struct InitialState {
  ParticleStore particles;  // this rank's share, any distribution
  std::uint64_t particle_count = 0;
  double time = 0;
  std::int64_t step = 0;
  std::optional<io::RunProgress> progress;  // set when continuing from a checkpoint
  std::string origin;                       // for the log
  aggregate::AggregateTable aggregates;     // the file's /Aggregates (empty for random starts)
};

// Collective. `checkpoint` empty: a fresh start from params.
InitialState make_initial_state(const parallel::Communicator& comm, const config::Params& params,
                                const Scene& scene, const std::string& checkpoint);

}  // namespace ringpatch::run
