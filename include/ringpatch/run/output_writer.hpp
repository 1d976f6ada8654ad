// ringpatch/run/output_writer.hpp — the output of a run: the schedule of snapshots and
// checkpoints (indices and due times), the files themselves, the XDMF index and the collision log.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::run {

inline constexpr double never = std::numeric_limits<double>::infinity();

// Next time an output is due after `time`, for an interval of `every` (0 = never).
double next_due(double previous_due, double every, double time);

class OutputWriter {
 public:
  OutputWriter(const parallel::Communicator& comm, std::filesystem::path dir,
               const config::Params& params, const Scene& scene, collide::Collisions* collisions,
               const aggregate::Aggregates* aggregates);

  io::RunProgress progress;

  // Writes the collisions logged since the last output (with every snapshot and checkpoint, so a
  // stopped run loses none).
  void flush_collision_log(const Simulation& sim);
  void start_collision_log(const Simulation& sim);

  void snapshot(Simulation& sim);
  std::string checkpoint(Simulation& sim);  // returns its path
  // Writes whatever is due at the simulation's current time.
  void scheduled(Simulation& sim);
  std::int64_t last_snapshot_step() const { return last_snapshot_step_; }
  std::int64_t last_checkpoint_step() const { return last_checkpoint_step_; }

 private:
  std::optional<aggregate::AggregateTable> aggregate_table() const;
  io::StateHeader header(const Simulation& sim) const;

  const parallel::Communicator& comm_;
  std::filesystem::path dir_;
  const config::Params& params_;
  const config::Settings::output_keys& output_;
  const Scene& scene_;
  collide::Collisions* collisions_;
  const aggregate::Aggregates* aggregates_;  // null without aggregates
  bool log_collisions_;
  std::int64_t log_step_ = 0;
  double log_time_ = 0;
  std::int64_t last_snapshot_step_ = -1, last_checkpoint_step_ = -1;
};

}  // namespace ringpatch::run
