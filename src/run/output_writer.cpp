// src/run/output_writer.cpp — snapshots, checkpoints and the collision log of a run, on schedule.
#include "ringpatch/run/output_writer.hpp"

#include "ringpatch/io/collision_log.hpp"
#include "ringpatch/io/run_directory.hpp"

namespace ringpatch::run {
namespace fs = std::filesystem;

double next_due(double previous_due, double every, double time) {
  if (!(every > 0)) return never;
  double due = previous_due;
  while (due <= time) due += every;
  return due;
}

OutputWriter::OutputWriter(const parallel::Communicator& comm, fs::path dir,
                           const config::Params& params, const Scene& scene,
                           collide::Collisions* collisions, const aggregate::Aggregates* aggregates)
    : comm_(comm),
      dir_(std::move(dir)),
      params_(params),
      output_(params.settings().output),
      scene_(scene),
      collisions_(collisions),
      aggregates_(aggregates),
      log_collisions_(collisions && output_.collision_log) {}

void OutputWriter::flush_collision_log(const Simulation& sim) {
  if (!log_collisions_ || sim.step() == log_step_) return;
  io::write_collision_log(comm_, (dir_ / io::collision_log_name(sim.step())).string(),
                          collisions_->take_log(), log_time_, sim.time());
  log_step_ = sim.step();
  log_time_ = sim.time();
}

void OutputWriter::start_collision_log(const Simulation& sim) {
  log_step_ = sim.step();
  log_time_ = sim.time();
}

void OutputWriter::snapshot(Simulation& sim) {
  const std::string path = (dir_ / io::snapshot_name(progress.next_snapshot_index)).string();
  const bool accelerations = output_.accelerations;
  if (accelerations) sim.ensure_forces();  // the initial snapshot comes before any step
  sim.ensure_forces();                     // the census of the initial state (no work after a step)
  const auto table = aggregate_table();
  io::write_state_file(comm_, path, header(sim), sim.particles(), params_, nullptr,
                       accelerations ? &sim.accelerations().a : nullptr, table ? &*table : nullptr);
  flush_collision_log(sim);
  ++progress.next_snapshot_index;
  last_snapshot_step_ = sim.step();
  parallel::collective(comm_, [&] {
    if (comm_.is_root()) io::write_xdmf_index(dir_);
  });
}

std::string OutputWriter::checkpoint(Simulation& sim) {
  const std::string path = (dir_ / io::checkpoint_name(progress.next_checkpoint_index)).string();
  io::RunProgress stored = progress;
  stored.domain_rows = sim.decomposition().to_rows();
  stored.domain_ranks = comm_.size();
  ++stored.next_checkpoint_index;  // the restarted run must not overwrite this checkpoint
  const auto table = aggregate_table();
  io::write_state_file(comm_, path, header(sim), sim.particles(), params_, &stored, nullptr,
                       table ? &*table : nullptr);
  // Retention only after the new checkpoint is whole and renamed, and never that one.
  parallel::collective(comm_, [&] {
    if (comm_.is_root()) io::prune_checkpoints(dir_, output_.keep_checkpoints, path);
  });
  flush_collision_log(sim);
  progress = stored;
  last_checkpoint_step_ = sim.step();
  return path;
}

void OutputWriter::scheduled(Simulation& sim) {
  const double t = sim.time(), tolerance = 1e-9 * scene_.dt;
  if (t + tolerance >= progress.next_snapshot_time) {
    snapshot(sim);
    progress.next_snapshot_time =
        next_due(progress.next_snapshot_time, output_.snapshot_every, t + tolerance);
  }
  if (t + tolerance >= progress.next_checkpoint_time) {
    progress.next_checkpoint_time =
        next_due(progress.next_checkpoint_time, output_.checkpoint_every, t + tolerance);
    checkpoint(sim);
  }
}

std::optional<aggregate::AggregateTable> OutputWriter::aggregate_table() const {
  if (!aggregates_) return std::nullopt;
  return aggregates_->table();
}

io::StateHeader OutputWriter::header(const Simulation& sim) const {
  io::StateHeader h{sim.time(), sim.step(), sim.particle_count(), scene_.omega,
                    scene_.lx,  scene_.ly,  std::nullopt};
  if (collisions_) {
    const StepStats& s = sim.current_stats();
    h.collisions =
        io::CollisionCensus{s.overlaps, s.deepest_overlap, s.overlap_volume_fraction,
                            collisions_->totals().last_step, collisions_->totals().collisions};
    if (aggregates_) {
      const collide::OverlapStats frozen = aggregates_->frozen();
      h.collisions->aggregates = true;
      h.collisions->frozen_overlaps = frozen.count;
      h.collisions->deepest_frozen_overlap = frozen.deepest;
    }
  }
  return h;
}

}  // namespace ringpatch::run
