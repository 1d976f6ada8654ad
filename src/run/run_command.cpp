// src/run/run_command.cpp — `ringpatch run`: the initial state, the modules, the time loop with
// its output schedule, progress lines and clean stops, and the end-of-run summaries.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "ringpatch/core/error.hpp"
#include "ringpatch/core/progress.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/io/run_directory.hpp"
#include "ringpatch/run/assemble_modules.hpp"
#include "ringpatch/run/commands.hpp"
#include "ringpatch/run/initial_state.hpp"
#include "ringpatch/run/output_writer.hpp"
#include "ringpatch/run/run_report.hpp"
#include "ringpatch/run/stop_monitor.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::run {
namespace fs = std::filesystem;

namespace {

std::string resolve_restart(const parallel::Communicator& comm, const RunRequest& request,
                            const fs::path& dir) {
  if (!request.restart) return "";
  std::string path = *request.restart;
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    if (path == "auto") {
      const auto latest = io::latest_whole_checkpoint(dir, std::cout);
      path = latest ? latest->string() : "";
    } else if (!fs::exists(path)) {
      throw input_error("--restart: checkpoint '" + path + "' does not exist");
    }
  });
  comm.broadcast(path);
  return path;
}

// A step in which particles cross more than a diameter is allowed (contacts are found
// along the whole straight drift, collide/cell_grid.hpp), but the kicks between contacts are then
// coarse; say so, with the dt that keeps the fastest peculiar motion to one diameter per step.
void warn_if_steps_are_long(const parallel::Communicator& comm, const ParticleStore& p,
                            const Scene& scene) {
  double fastest = 0, smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 u = p.velocity_of(i);
    if (scene.has_hill_terms()) u[1] += 1.5 * scene.omega * p.position[0][i];
    fastest = std::max(fastest, u.norm());
    smallest = std::min(smallest, p.radius[i]);
  }
  fastest = comm.max(fastest);
  smallest = comm.min(smallest);
  if (!(fastest * scene.dt > 2 * smallest) || !std::isfinite(smallest)) return;
  char line[320];
  std::snprintf(line, sizeof line,
                "warning: at run.dt = %g s the fastest particle (peculiar speed %.3g m/s) crosses "
                "%.3g diameters of the smallest (%g m) per step; contacts are still found along "
                "the drift, but forces act only at the kicks: run.dt <= %.3g s keeps it to one",
                scene.dt, fastest, fastest * scene.dt / (2 * smallest), 2 * smallest,
                2 * smallest / fastest);
  say(comm, line);
}

// A NaN or an infinity stops the run in the step it first appears, naming the particle,
// before anything is written — the last good checkpoint stays the newest. O(N) per step.
void stop_if_not_finite(const parallel::Communicator& comm, const Simulation& sim,
                        const OutputWriter& out, const fs::path& dir) {
  static const char* const names[] = {"", "position", "velocity", "spin", "canonical momentum P_y"};
  const ParticleStore& p = sim.particles();
  std::int64_t first = -1, code = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    int bad = 0;
    for (int k = 0; k < 3 && !bad; ++k) {
      if (!std::isfinite(p.position[k][i]))
        bad = 1;
      else if (!std::isfinite(p.velocity[k][i]))
        bad = 2;
      else if (!std::isfinite(p.spin[k][i]))
        bad = 3;
    }
    if (!bad && !std::isfinite(p.momentum_y[i])) bad = 4;
    if (bad && (first < 0 || static_cast<std::int64_t>(p.id[i]) < first)) {
      first = static_cast<std::int64_t>(p.id[i]);
      code = bad;
    }
  }
  constexpr std::int64_t top = std::numeric_limits<std::int64_t>::max();
  const std::int64_t lowest = comm.max(first < 0 ? -1 : top - first);  // -1: all finite
  if (lowest < 0) return;
  const std::int64_t id = top - lowest;
  const auto what = static_cast<std::size_t>(comm.max(first == id ? code : 0));
  const std::string checkpoint =
      out.progress.next_checkpoint_index > 0
          ? (dir / io::checkpoint_name(out.progress.next_checkpoint_index - 1)).string()
          : std::string("none yet");
  throw Error(ExitCode::internal,
              "step " + std::to_string(sim.step()) + " (t = " + std::to_string(sim.time()) +
                  " s): particle " + std::to_string(id) + " has a non-finite " + names[what] +
                  ", first in this step; nothing of this state was written (the last good "
                  "checkpoint: " +
                  checkpoint + "); a smaller run.dt or a look at the initial state may help");
}

int dry_run(const parallel::Communicator& comm, const config::Params& params, const Scene& scene,
            const fs::path& dir) {
  const config::Settings& settings = params.settings();
  if (settings.initial.source == config::InitialSource::random) {
    const auto spec = RandomRingSpec::from(params);
    say(comm, "dry run: " + std::to_string(spec.particle_count(scene)) + " particles (random), " +
                  std::to_string(final_step(params, scene, 0.0)) + " steps, output to " +
                  dir.string());
  } else {
    if (!settings.initial.file)
      throw config_error(params.origin(config::Key::initial_source) +
                         ": initial.source = \"file\" needs initial.file");
    say(comm, "dry run: particles from " + *settings.initial.file + ", output to " + dir.string());
  }
  return 0;
}

// The same rank count continues in the checkpoint's domains, so that forces (which depend on
// the per-rank trees) continue bit for bit; another rank count starts new domains.
void decompose(Simulation& sim, const parallel::Communicator& comm, const InitialState& initial) {
  if (initial.progress && initial.progress->domain_ranks == comm.size()) {
    parallel::OrbDecomposition domains;
    domains.from_rows(initial.progress->domain_rows, comm.size());
    sim.adopt_decomposition(domains);
  } else {
    sim.rebalance();
  }
}

// The first outputs: a fresh run writes its initial snapshot; a continued one takes the stored
// schedule.
void start_schedule(OutputWriter& out, Simulation& sim, const config::Settings& settings,
                    const Scene& scene, const InitialState& initial) {
  const double snapshot_every = settings.output.snapshot_every;
  const double checkpoint_every = settings.output.checkpoint_every;
  if (!initial.progress) {
    out.progress.start_time = sim.start_time();
    out.progress.next_snapshot_time = next_due(sim.time(), snapshot_every, sim.time());
    out.progress.next_checkpoint_time = next_due(sim.time(), checkpoint_every, sim.time());
    out.snapshot(sim);  // snapshot_00000: the initial state
    return;
  }
  out.progress = *initial.progress;
  // A cadence shortened (or switched on) at the restart, --set output.checkpoint_every=...,
  // holds from now on instead of waiting for the stored schedule's next due time. An unchanged
  // one keeps the stored schedule to the bit (its next due time is within one interval, up to
  // the due test's tolerance), so outputs fall on the same steps as without the restart.
  auto resumed = [&](double stored, double every) {
    if (!(every > 0)) return never;
    return stored > sim.time() + every + 0.5 * scene.dt ? sim.time() + every : stored;
  };
  out.progress.next_snapshot_time = resumed(out.progress.next_snapshot_time, snapshot_every);
  out.progress.next_checkpoint_time = resumed(out.progress.next_checkpoint_time, checkpoint_every);
}

// Steps to `last_step` with outputs and progress lines; a stop request (STOP file, signal, wall
// clock) writes a checkpoint and returns ExitCode::stopped, else 0.
int advance_to(std::int64_t last_step, Simulation& sim, OutputWriter& out,
               const parallel::Communicator& comm, const config::Settings& settings,
               const Scene& scene, const fs::path& dir, std::string& timing) {
  StopMonitor monitor(dir, settings.run.max_wall_seconds);
  ProgressMeter meter(sim.particle_count(), sim.step(), last_step, scene.orbital_period(),
                      scene.dt);
  const std::int64_t log_every = settings.output.log_every;
  while (sim.step() < last_step) {
    const StepStats stats = sim.advance();
    stop_if_not_finite(comm, sim, out, dir);
    out.scheduled(sim);
    if (sim.step() % log_every == 0 || sim.step() == last_step)
      say(comm, meter.line(sim.step(), sim.time(), stats.collisions, stats.aggregates) +
                    (stats.has_collisions ? overlap_note(stats) : ""));
    const StopReason reason = monitor.poll(comm);
    if (reason != StopReason::none && sim.step() < last_step) {
      const std::string path =
          out.last_checkpoint_step() == sim.step()
              ? (dir / io::checkpoint_name(out.progress.next_checkpoint_index - 1)).string()
              : out.checkpoint(sim);
      monitor.acknowledge(reason);
      say(comm, describe(reason) + " at step " + std::to_string(sim.step()) + ": checkpoint " +
                    path + "; continue with --restart auto");
      return static_cast<int>(ExitCode::stopped);
    }
  }
  timing = meter.summary(sim.step());  // the loop alone, before final output
  return 0;
}

std::string frame_name(Frame frame) {
  return std::string(config::word_of(frame));
}

}  // namespace

int run(const parallel::Communicator& comm, const RunRequest& request) {
  config::Params params = load_params(comm, request.params_path, request.overrides);
  // --output is output.dir given on the command line: files record where they were written.
  if (request.output_dir) params.set(config::Key::output_dir, *request.output_dir);
  const config::Settings& settings = params.settings();
  const Scene scene = Scene::from(params);
  const fs::path dir = settings.output.dir;
  if (request.dry_run) return dry_run(comm, params, scene, dir);

  // Inputs first: a run that cannot start leaves no trace, not even an empty directory.
  const std::string checkpoint = resolve_restart(comm, request, dir);
  InitialState initial = make_initial_state(comm, params, scene, checkpoint);
  parallel::collective(comm, [&] {
    if (comm.is_root()) io::prepare_output_directory(dir);
  });
  const bool fresh = !initial.progress;
  const std::int64_t initial_step = fresh ? 0 : initial.step;
  Simulation sim(scene, comm, std::move(initial.particles), initial.particle_count,
                 fresh ? initial.time : initial.progress->start_time, fresh ? 0 : initial.step);
  if (fresh && scene.has_boundaries()) ShearedBoundary(scene).wrap(sim.particles(), sim.time());
  warn_if_steps_are_long(comm, sim.particles(), scene);
  const Modules modules = assemble_modules(sim, scene, comm, params, &initial.aggregates);
  decompose(sim, comm, initial);

  const std::int64_t last_step = final_step(params, scene, sim.start_time());
  say(comm, "ringpatch " + frame_name(scene.frame) + " frame, " +
                std::to_string(sim.particle_count()) + " particles from " + initial.origin + ", " +
                std::to_string(comm.size()) + " rank(s), steps " + std::to_string(sim.step()) +
                " -> " + std::to_string(last_step) + ", output " + dir.string());

  // A checkpoint at or past the end (a finished run restarted, or a shorter run.orbits given):
  // nothing to compute, and nothing is written again (it would repeat the last state under new
  // output indices).
  if (!fresh && sim.step() >= last_step) {
    say(comm, "nothing to do: the checkpoint is at step " + std::to_string(sim.step()) +
                  ", the run ends at step " + std::to_string(last_step) +
                  "; extend it with --set run.orbits=... (or run.t_end)");
    return 0;
  }
  OutputWriter out(comm, dir, params, scene, modules.collisions, modules.aggregates.get());
  out.start_collision_log(sim);
  start_schedule(out, sim, settings, scene, initial);
  std::string timing;
  if (const int stopped = advance_to(last_step, sim, out, comm, settings, scene, dir, timing))
    return stopped;
  if (out.last_snapshot_step() != sim.step() && (sim.step() > 0 || !fresh)) out.snapshot(sim);
  // A final checkpoint lets the run be extended (run.orbits = 0 writes only the initial snapshot).
  if (last_step > 0 && out.last_checkpoint_step() != sim.step()) out.checkpoint(sim);
  say(comm, "done: " + timing + "; " + std::to_string(out.progress.next_snapshot_index) +
                " snapshot(s) in " + dir.string());
  if (modules.gravity) say(comm, gravity_summary(comm, modules.gravity->totals()));
  if (modules.collisions) say(comm, collision_summary(comm, modules.collisions->totals()));
  if (modules.aggregates)
    say(comm, aggregate_summary(*modules.aggregates, sim.step() - initial_step));
  if (sim.random_wrap()) say(comm, random_wrap_summary(comm, *sim.random_wrap()));
  return 0;
}

}  // namespace ringpatch::run
