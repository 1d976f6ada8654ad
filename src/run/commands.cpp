// src/run/commands.cpp — `ringpatch run | validate | params | info`: the time loop with its
// output schedule (snapshots, checkpoints, XDMF), progress lines and clean stops.
#include "ringpatch/run/commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <tuple>

#include "ringpatch/analysis/gap_profile.hpp"
#include "ringpatch/analysis/ring_structure.hpp"
#include "ringpatch/analysis/snapshot_analysis.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/collide/overlap_repulsion.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/core/progress.hpp"
#include "ringpatch/core/units.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/io/collision_log.hpp"
#include "ringpatch/io/run_directory.hpp"
#include "ringpatch/io/ss_file.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/run/initial_state.hpp"
#include "ringpatch/run/stop_monitor.hpp"
#include "ringpatch/scene/perturber.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/random_wrap.hpp"

namespace ringpatch::run {
namespace fs = std::filesystem;

namespace {

// The overlap census on the progress line (Perrine (2011) §2.3.6).
std::string overlap_note(const StepStats& s) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "  overlaps %llu (deepest %.2g R, volume %.2g)",
                static_cast<unsigned long long>(s.overlaps), s.deepest_overlap,
                s.overlap_volume_fraction);
  return buffer;
}

// What the collision module did over the run, for benchmarks and the curious.
std::string collision_summary(const parallel::Communicator& comm,
                              const collide::CollisionTotals& t) {
  const double seconds = comm.max(t.seconds);
  const double steps = static_cast<double>(std::max<std::uint64_t>(t.steps, 1));
  const double ghosts = static_cast<double>(comm.sum(t.ghosts)) / steps;
  const double candidates = static_cast<double>(comm.sum(t.candidates)) / steps;
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "collisions: %llu in %llu steps; %.3f ms/step in the collision module (slowest "
                "rank); %.0f candidate pairs and %.0f ghosts per step; %llu re-done drifts",
                static_cast<unsigned long long>(t.collisions),
                static_cast<unsigned long long>(t.steps), 1e3 * seconds / steps, candidates, ghosts,
                static_cast<unsigned long long>(t.retries));
  return buffer;
}

// What self-gravity cost over the run, and what it sent (the essential trees).
std::string gravity_summary(const parallel::Communicator& comm,
                            const gravity::SelfGravity::Totals& t) {
  const double n = static_cast<double>(std::max<std::uint64_t>(t.evaluations, 1));
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "gravity: %llu evaluations; %.3f ms each (tree %.3f, exchange %.3f, walk %.3f; "
                "slowest rank); %.1f kB of essential trees sent per evaluation (all ranks)",
                static_cast<unsigned long long>(t.evaluations),
                1e3 * comm.max(t.seconds.tree + t.seconds.exchange + t.seconds.walk) / n,
                1e3 * comm.max(t.seconds.tree) / n, 1e3 * comm.max(t.seconds.exchange) / n,
                1e3 * comm.max(t.seconds.walk) / n,
                static_cast<double>(comm.sum(t.bytes_sent)) / n / 1024);
  return buffer;
}

// What the aggregate module did (Perrine (2011) §2.2): bodies now, their outcomes over the run,
// and the overlaps frozen inside bodies (§2.3.6).
std::string aggregate_summary(const aggregate::Aggregates& a, std::int64_t steps) {
  const aggregate::AggregateTotals& t = a.totals();
  const collide::OverlapStats frozen = a.frozen();
  char buffer[512];
  std::snprintf(
      buffer, sizeof buffer,
      "aggregates: %zu holding %llu particles; %llu merges, %llu liberations by impact, "
      "%llu by stress; %llu contact revisions, %llu predicted contacts missed, %llu jammed "
      "contacts left to overlap; frozen overlaps %llu (deepest %.2g R); %.3f ms/step in the "
      "aggregate hooks",
      a.bodies().size(), static_cast<unsigned long long>(a.member_count()),
      static_cast<unsigned long long>(t.merges), static_cast<unsigned long long>(t.liberations),
      static_cast<unsigned long long>(t.stress_liberations),
      static_cast<unsigned long long>(t.refinements), static_cast<unsigned long long>(t.misses),
      static_cast<unsigned long long>(t.jammed), static_cast<unsigned long long>(frozen.count),
      frozen.deepest, 1e3 * t.seconds / static_cast<double>(std::max<std::int64_t>(steps, 1)));
  return buffer;
}

constexpr double never = std::numeric_limits<double>::infinity();

void say(const parallel::Communicator& comm, const std::string& line) {
  if (comm.is_root()) std::cout << line << std::endl;
}

// The random wrap's dispersion: as given, or measured in patch.wrap_dispersion_from (read on
// the root, relative to the shear; Perrine (2011) §5.1.1 took it from a separate equilibrated run).
RandomWrapSettings random_wrap_settings(const parallel::Communicator& comm,
                                        const config::Params& params) {
  RandomWrapSettings s = RandomWrapSettings::from(params);
  const std::string from = params.text("patch.wrap_dispersion_from");
  if (!from.empty()) {
    parallel::collective(comm, [&] {
      if (comm.is_root() && !fs::exists(from))
        throw input_error(params.origin("patch.wrap_dispersion_from") + ": '" + from +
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

std::string random_wrap_summary(const parallel::Communicator& comm, const RandomWrap& wrap) {
  const RandomWrapTotals& t = wrap.totals();
  std::vector<double> sums = {static_cast<double>(t.entries), t.sum_ux2, t.sum_uy2, t.sum_uz2};
  comm.sum_in_place(sums);
  std::ostringstream s;
  s << "random wrap: " << static_cast<std::uint64_t>(sums[0]) << " re-entries";
  if (t.body_entries > 0) s << " (and " << t.body_entries << " of aggregates)";
  if (sums[0] > 0)
    s << ", drawn dispersion (" << std::sqrt(sums[1] / sums[0]) << ", "
      << std::sqrt(sums[2] / sums[0]) << ", " << std::sqrt(sums[3] / sums[0]) << ") m/s";
  return s.str();
}

// Next time an output is due after `time`, for an interval of `every` (0 = never).
double next_due(double previous_due, double every, double time) {
  if (!(every > 0)) return never;
  double due = previous_due;
  while (due <= time) due += every;
  return due;
}

// The output schedule of a run: snapshot and checkpoint indices and due times.
class OutputWriter {
 public:
  OutputWriter(const parallel::Communicator& comm, fs::path dir, const config::Params& params,
               const Scene& scene, collide::Collisions* collisions)
      : comm_(comm),
        dir_(std::move(dir)),
        params_(params),
        scene_(scene),
        collisions_(collisions),
        log_collisions_(collisions && params.boolean("output.collision_log")) {}

  io::RunProgress progress;

  // Writes the collisions logged since the last output (with every snapshot and checkpoint, so a
  // stopped run loses none).
  void flush_collision_log(const Simulation& sim) {
    if (!log_collisions_ || sim.step() == log_step_) return;
    io::write_collision_log(comm_, (dir_ / io::collision_log_name(sim.step())).string(),
                            collisions_->take_log(), log_time_, sim.time());
    log_step_ = sim.step();
    log_time_ = sim.time();
  }
  void start_collision_log(const Simulation& sim) {
    log_step_ = sim.step();
    log_time_ = sim.time();
  }

  void snapshot(Simulation& sim) {
    const std::string path = (dir_ / io::snapshot_name(progress.next_snapshot_index)).string();
    const bool accelerations = params_.boolean("output.accelerations");
    if (accelerations) sim.ensure_forces();  // the initial snapshot comes before any step
    sim.ensure_forces();  // the census of the initial state (no work after a step)
    const auto table = aggregate_table(sim);
    io::write_state_file(comm_, path, header(sim), sim.particles(), params_, nullptr,
                         accelerations ? &sim.accelerations().a : nullptr,
                         table ? &*table : nullptr);
    flush_collision_log(sim);
    ++progress.next_snapshot_index;
    last_snapshot_step_ = sim.step();
    parallel::collective(comm_, [&] {
      if (comm_.is_root()) io::write_xdmf_index(dir_);
    });
  }
  std::string checkpoint(Simulation& sim) {
    const std::string path = (dir_ / io::checkpoint_name(progress.next_checkpoint_index)).string();
    io::RunProgress stored = progress;
    stored.domain_rows = sim.decomposition().to_rows();
    stored.domain_ranks = comm_.size();
    ++stored.next_checkpoint_index;  // the restarted run must not overwrite this checkpoint
    const auto table = aggregate_table(sim);
    io::write_state_file(comm_, path, header(sim), sim.particles(), params_, &stored, nullptr,
                         table ? &*table : nullptr);
    parallel::collective(comm_, [&] {
      if (comm_.is_root())
        io::prune_checkpoints(dir_, params_.integer("output.keep_checkpoints"), path);
    });
    flush_collision_log(sim);
    progress = stored;
    last_checkpoint_step_ = sim.step();
    return path;
  }
  // Writes whatever is due at the simulation's current time.
  void scheduled(Simulation& sim) {
    const double t = sim.time(), tolerance = 1e-9 * scene_.dt;
    if (t + tolerance >= progress.next_snapshot_time) {
      snapshot(sim);
      progress.next_snapshot_time = next_due(progress.next_snapshot_time,
                                             params_.real("output.snapshot_every"), t + tolerance);
    }
    if (t + tolerance >= progress.next_checkpoint_time) {
      progress.next_checkpoint_time = next_due(
          progress.next_checkpoint_time, params_.real("output.checkpoint_every"), t + tolerance);
      checkpoint(sim);
    }
  }
  std::int64_t last_snapshot_step() const { return last_snapshot_step_; }
  std::int64_t last_checkpoint_step() const { return last_checkpoint_step_; }

 private:
  static std::optional<aggregate::AggregateTable> aggregate_table(const Simulation& sim) {
    if (!sim.aggregates()) return std::nullopt;
    return sim.aggregates()->table();
  }
  io::StateHeader header(const Simulation& sim) const {
    io::StateHeader h{sim.time(), sim.step(), sim.particle_count(), scene_.omega,
                      scene_.lx,  scene_.ly,  std::nullopt};
    if (collisions_) {
      const StepStats& s = sim.current_stats();
      h.collisions =
          io::CollisionCensus{s.overlaps, s.deepest_overlap, s.overlap_volume_fraction,
                              collisions_->totals().last_step, collisions_->totals().collisions};
      if (sim.aggregates()) {
        const collide::OverlapStats frozen = sim.aggregates()->frozen();
        h.collisions->aggregates = true;
        h.collisions->frozen_overlaps = frozen.count;
        h.collisions->deepest_frozen_overlap = frozen.deepest;
      }
    }
    return h;
  }

  const parallel::Communicator& comm_;
  fs::path dir_;
  const config::Params& params_;
  const Scene& scene_;
  collide::Collisions* collisions_;
  bool log_collisions_;
  std::int64_t log_step_ = 0;
  double log_time_ = 0;
  std::int64_t last_snapshot_step_ = -1, last_checkpoint_step_ = -1;
};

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

}  // namespace

config::Params load_params(const parallel::Communicator& comm, const std::string& path,
                           const std::vector<std::string>& overrides) {
  std::string text;
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw input_error("parameter file '" + path + "' does not exist or is not readable");
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  });
  comm.broadcast(text);
  return config::Params::parse(text, path, overrides);
}

// Issue 8: a step in which particles cross more than a diameter is allowed (contacts are found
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

// Issue 8: a NaN or an infinity stops the run in the step it first appears, naming the particle,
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

int run(const parallel::Communicator& comm, const RunRequest& request) {
  config::Params params = load_params(comm, request.params_path, request.overrides);
  // --output is output.dir given on the command line: files record where they were written.
  if (request.output_dir) params.set("output.dir", *request.output_dir);
  const Scene scene = Scene::from(params);
  const fs::path dir = params.text("output.dir");

  if (request.dry_run) {
    if (params.text("initial.source") == "random") {
      const auto spec = RandomRingSpec::from(params);
      say(comm, "dry run: " + std::to_string(spec.particle_count(scene)) + " particles (random), " +
                    std::to_string(final_step(params, scene, 0.0)) + " steps, output to " +
                    dir.string());
    } else {
      say(comm,
          "dry run: particles from " + params.text("initial.file") + ", output to " + dir.string());
    }
    return 0;
  }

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
  gravity::SelfGravity* gravity = nullptr;
  if (scene.enabled.gravity) {
    auto module =
        std::make_unique<gravity::SelfGravity>(scene, gravity::GravitySettings::from(params), comm);
    gravity = module.get();
    sim.add_force(std::move(module));
  }
  if (params.boolean("perturber.enabled"))
    sim.add_force(std::make_unique<Perturber>(scene, PerturberOrbit::from(params)));
  if (params.text("patch.azimuthal_wrap") == "random")
    sim.set_random_wrap(std::make_unique<RandomWrap>(scene, random_wrap_settings(comm, params)));
  collide::Collisions* collisions = nullptr;
  if (scene.enabled.collisions) {
    auto module = std::make_unique<collide::Collisions>(scene, comm, params);
    collisions = module.get();
    sim.set_drift(std::move(module));
    if (params.text("collisions.overlap") == "repel")
      sim.add_force(std::make_unique<collide::OverlapRepulsion>(
          *collisions, params.real("collisions.repel_factor"), scene.enabled.gravity,
          params.real("gravity.softening")));
  }
  std::shared_ptr<aggregate::Aggregates> aggregates;
  if (scene.enabled.aggregates) {
    aggregates = std::make_shared<aggregate::Aggregates>(scene, comm, params);
    aggregates->adopt(sim.particles(), sim.time(), &initial.aggregates);
    sim.set_aggregates(aggregates);
    if (collisions) collisions->attach(aggregates);
  }
  // The same rank count continues in the checkpoint's domains, so that forces (which depend on
  // the per-rank trees) continue bit for bit; another rank count starts new domains.
  if (!fresh && initial.progress->domain_ranks == comm.size()) {
    parallel::OrbDecomposition domains;
    domains.from_rows(initial.progress->domain_rows, comm.size());
    sim.adopt_decomposition(domains);
  } else {
    sim.rebalance();
  }

  const std::int64_t last_step = final_step(params, scene, sim.start_time());
  say(comm, "ringpatch " +
                std::string(scene.frame == Frame::patch      ? "patch"
                            : scene.frame == Frame::inertial ? "inertial"
                                                             : "periodic") +
                " frame, " + std::to_string(sim.particle_count()) + " particles from " +
                initial.origin + ", " + std::to_string(comm.size()) + " rank(s), steps " +
                std::to_string(sim.step()) + " -> " + std::to_string(last_step) + ", output " +
                dir.string());

  OutputWriter out(comm, dir, params, scene, collisions);
  out.start_collision_log(sim);
  if (fresh) {
    out.progress.start_time = sim.start_time();
    out.progress.next_snapshot_time =
        next_due(sim.time(), params.real("output.snapshot_every"), sim.time());
    out.progress.next_checkpoint_time =
        next_due(sim.time(), params.real("output.checkpoint_every"), sim.time());
    out.snapshot(sim);  // snapshot_00000: the initial state
  } else {
    out.progress = *initial.progress;
    // A cadence shortened (or switched on) at the restart, --set output.checkpoint_every=...,
    // holds from now on instead of waiting for the stored schedule's next due time. An unchanged
    // one keeps the stored schedule to the bit (its next due time is within one interval, up to
    // the due test's tolerance), so outputs fall on the same steps as without the restart.
    auto resumed = [&](double stored, const std::string& key) {
      const double every = params.real(key);
      if (!(every > 0)) return never;
      return stored > sim.time() + every + 0.5 * scene.dt ? sim.time() + every : stored;
    };
    out.progress.next_snapshot_time =
        resumed(out.progress.next_snapshot_time, "output.snapshot_every");
    out.progress.next_checkpoint_time =
        resumed(out.progress.next_checkpoint_time, "output.checkpoint_every");
  }

  StopMonitor monitor(dir, params.real("run.max_wall_seconds"));
  ProgressMeter meter(sim.particle_count(), sim.step(), last_step, scene.orbital_period(),
                      scene.dt);
  const std::int64_t log_every = params.integer("output.log_every");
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
  const std::string timing = meter.summary(sim.step());  // the loop alone, before final output
  if (out.last_snapshot_step() != sim.step() && (sim.step() > 0 || !fresh)) out.snapshot(sim);
  // A final checkpoint lets the run be extended (run.orbits = 0 writes only the initial snapshot).
  if (last_step > 0 && out.last_checkpoint_step() != sim.step()) out.checkpoint(sim);
  say(comm, "done: " + timing + "; " + std::to_string(out.progress.next_snapshot_index) +
                " snapshot(s) in " + dir.string());
  if (gravity) say(comm, gravity_summary(comm, gravity->totals()));
  if (collisions) say(comm, collision_summary(comm, collisions->totals()));
  if (aggregates) say(comm, aggregate_summary(*aggregates, sim.step() - initial_step));
  if (sim.random_wrap()) say(comm, random_wrap_summary(comm, *sim.random_wrap()));
  return 0;
}

namespace {

// The scales of Perrine (2011) §1.4 and Appendix A for the scene's particles (of the random
// population's mean radius; a file's particles are not read here).
std::string characteristic_scales(const config::Params& params, const Scene& scene) {
  if (params.text("initial.source") != "random" || scene.frame != Frame::patch) return "";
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
  if (params.boolean("aggregates.enabled")) {
    const double unit = params.text("aggregates.limit_units") == "v_esc" ? v_esc : 1.0;
    const double frag = params.real("aggregates.frag_limit") * unit;
    const double strength = params.real("aggregates.strength_tensile");
    // Appendix A.2: contact time 0.01 s; pkdgrav's beta = 2 and the frost layers' 1e-3.
    std::snprintf(line, sizeof line,
                  "\n# aggregates: merge limit %.4g mm/s, frag limit %.4g mm/s (impact pressure "
                  "%.3g Pa at beta = 2, eq. (A.8), contact 0.01 s); tensile strength %g Pa = "
                  "%.3g Pa in the lab at beta_lab = 1e-3 (eq. (1.2))",
                  1e3 * params.real("aggregates.merge_limit") * unit, 1e3 * frag,
                  units::impact_pressure(radius, spec.density, frag, 2.0, 0.01), strength,
                  units::lab_strength(strength, 1e-3));
    out += line;
  }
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
  if (params.text("initial.source") == "random")
    s << ", " << RandomRingSpec::from(params).particle_count(scene) << " particles";
  s << characteristic_scales(params, scene);
  say(comm, s.str());
  return 0;
}

int list_params(const parallel::Communicator& comm, bool markdown) {
  if (markdown) {
    if (comm.is_root()) std::cout << config::markdown_reference();
    return 0;
  }
  std::ostringstream s;
  for (const auto& spec : config::schema()) {
    s << spec.name() << "  ("
      << (spec.type == config::ValueType::choice ? "string" : config::type_name(spec.type))
      << (spec.unit.empty() ? "" : ", " + spec.unit) << ")  default "
      << (spec.default_value ? config::to_toml(*spec.default_value) : "(unset)") << "\n    "
      << spec.help << "\n";
  }
  if (comm.is_root()) std::cout << s.str();
  return 0;
}

int info(const parallel::Communicator& comm, const std::string& snapshot) {
  io::StateHeader h;
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    if (!fs::exists(snapshot)) throw input_error("'" + snapshot + "' does not exist");
    h = io::read_header(snapshot);
  });
  std::ostringstream s;
  s << snapshot << ": " << h.particle_count << " particles, t = " << h.time << " s";
  if (h.omega > 0) s << " (" << h.time * h.omega / constants::two_pi << " orbits)";
  s << ", step " << h.step << ", patch " << h.lx << " x " << h.ly << " m, Omega " << h.omega
    << " 1/s";
  say(comm, s.str());
  return 0;
}

int analyze(const parallel::Communicator& comm, const AnalyzeRequest& request) {
  using analysis::Row;
  analysis::AnalysisOptions options;
  options.rays = request.rays;
  options.wake_cell = request.wake_cell;
  options.tau_cell = request.tau_cell;
  options.maps = request.maps;
  options.gap = request.gap;
  options.gap_centre = request.gap_centre;
  if (!(options.wake_cell > 0) || !(options.tau_cell > 0))
    throw Error(ExitCode::usage,
                "analyze: --wake-cell and --tau-cell must be positive lengths (m)");
  const bool aggregates_only = request.bodies == "aggregates";
  if (request.bodies != "all" && !aggregates_only && request.bodies != "none")
    throw Error(ExitCode::usage,
                "analyze: --bodies '" + request.bodies + "': expected all, aggregates or none");
  if (request.split != "auto" && request.split != "snapshots" && request.split != "particles")
    throw Error(ExitCode::usage,
                "analyze: --split '" + request.split + "': expected snapshots, particles or auto");
  const bool share_particles =
      request.split == "particles" ||
      (request.split == "auto" && request.snapshots.size() < static_cast<std::size_t>(comm.size()));
  // Whole snapshots: k goes to rank k mod size, read whole there. Shared particles: every rank
  // reads its block of every snapshot and the root keeps the rows (the body lists come from all).
  const parallel::Communicator self = parallel::Communicator::self();
  const parallel::Communicator& reader = share_particles ? comm : self;
  const std::size_t first = share_particles ? 0 : static_cast<std::size_t>(comm.rank());
  const std::size_t stride = share_particles ? 1 : static_cast<std::size_t>(comm.size());
  const bool keeps_rows = !share_particles || comm.is_root();
  std::vector<Row> mine;
  analysis::AnalysisTables tables;
  std::vector<double> histograms, power, acf, gaps;
  std::size_t map_nx = 0, map_ny = 0;
  parallel::collective(comm, [&] {
    for (std::size_t k = first; k < request.snapshots.size(); k += stride) {
      const io::StateFile state = io::read_state_file(reader, request.snapshots[k]);
      analysis::SnapshotAnalysis a = analysis::analyze_snapshot(reader, state, options);
      if (request.bodies != "none") {
        const double t = state.header.time;
        for (const auto& b : analysis::body_records(t, a.bodies, aggregates_only))
          tables.bodies.push_back(b);
        for (const auto& b : analysis::body_records(t, a.gravitational, aggregates_only))
          tables.gravitational.push_back(b);
      }
      if (options.maps) {
        if (map_nx && (a.map_nx != map_nx || a.map_ny != map_ny))
          throw input_error("analyze --maps: " + request.snapshots[k] +
                            " has another patch grid than the snapshots before it (maps need "
                            "snapshots of one patch)");
        map_nx = a.map_nx;
        map_ny = a.map_ny;
      }
      if (!keeps_rows) continue;
      mine.push_back(a.row);
      a.tau_histogram.resize(options.tau_bins, std::numeric_limits<double>::quiet_NaN());
      histograms.insert(histograms.end(), a.tau_histogram.begin(), a.tau_histogram.end());
      if (options.gap) {
        a.gap_profile.resize(analysis::GapOptions{}.radial_bins,
                             std::numeric_limits<double>::quiet_NaN());
        gaps.insert(gaps.end(), a.gap_profile.begin(), a.gap_profile.end());
      }
      if (options.maps) {
        power.insert(power.end(), a.power_map.begin(), a.power_map.end());
        acf.insert(acf.end(), a.acf_map.begin(), a.acf_map.end());
      }
    }
  });
  // Gathered in rank order; the rows' times give the order of the table.
  const std::vector<Row> gathered = comm.all_gather(mine);
  histograms = comm.all_gather(histograms);
  gaps = comm.all_gather(gaps);
  tables.bodies = comm.all_gather(tables.bodies);
  tables.gravitational = comm.all_gather(tables.gravitational);
  if (options.maps) {
    power = comm.all_gather(power);
    acf = comm.all_gather(acf);
    map_nx = static_cast<std::size_t>(comm.max(static_cast<std::int64_t>(map_nx)));
    map_ny = static_cast<std::size_t>(comm.max(static_cast<std::int64_t>(map_ny)));
    if (power.size() != gathered.size() * (map_ny / 2 + 1) * map_nx)
      throw input_error("analyze --maps: the snapshots do not share one patch grid");
  }
  std::vector<std::size_t> order(gathered.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return gathered[a][0] < gathered[b][0]; });
  auto reorder = [&](const std::vector<double>& blocks, std::size_t width) {
    std::vector<double> out;
    out.reserve(blocks.size());
    for (std::size_t k : order)
      out.insert(out.end(), blocks.begin() + static_cast<std::ptrdiff_t>(k * width),
                 blocks.begin() + static_cast<std::ptrdiff_t>((k + 1) * width));
    return out;
  };
  std::vector<Row> rows;
  for (std::size_t k : order) rows.push_back(gathered[k]);
  tables.tau_bin = options.tau_bin;
  tables.tau_bins = options.tau_bins;
  tables.tau_histograms = reorder(histograms, options.tau_bins);
  if (options.gap) tables.gap_profiles = reorder(gaps, analysis::GapOptions{}.radial_bins);
  if (options.maps) {
    tables.map_nx = map_nx;
    tables.map_ny = map_ny;
    tables.power_maps = reorder(power, (map_ny / 2 + 1) * map_nx);
    tables.acf_maps = reorder(acf, map_ny * map_nx);
  }
  // One order whatever the ranks and the split: by time, then the body's id (-1, the free or
  // lone particles, first), then size.
  auto canonical = [](const auto& a, const auto& b) {
    return std::tie(a.time, a.aggregate, a.radius, a.mass) <
           std::tie(b.time, b.aggregate, b.radius, b.mass);
  };
  std::sort(tables.bodies.begin(), tables.bodies.end(), canonical);
  std::sort(tables.gravitational.begin(), tables.gravitational.end(), canonical);
  std::optional<std::array<analysis::Average, analysis::column_names.size()>> averages;
  if (request.equilibrium_start)
    averages = analysis::time_averages(rows, *request.equilibrium_start);
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    const std::string table = analysis::rows_csv(rows);
    if (request.out.empty()) {
      std::cout << table;
    } else {
      const fs::path out(request.out);
      io::write_text_atomically(out, table);
      fs::path h5 = out;
      h5.replace_extension(".h5");
      tables.rows = rows;
      tables.averages = averages ? &*averages : nullptr;
      tables.equilibrium_start = request.equilibrium_start.value_or(0.0);
      analysis::write_tables_hdf5(h5.string(), tables);
      std::cout << "analyze: " << rows.size() << " snapshot(s) -> " << out.string() << ", "
                << h5.string() << "\n";
    }
    if (averages) {
      const std::string text = analysis::averages_csv(*averages, *request.equilibrium_start);
      if (!request.out.empty()) {
        fs::path path(request.out);
        path.replace_filename(path.stem().string() + "_averages.csv");
        io::write_text_atomically(path, text);
        std::cout << text;
      } else {
        std::cerr << text;  // stdout holds the table
      }
    }
  });
  return 0;
}

int convert(const parallel::Communicator& comm, const ConvertRequest& request) {
  auto ends = [](const std::string& path, const char* suffix) {
    return fs::path(path).extension() == suffix;
  };
  const bool to_snapshot = ends(request.in, ".ss") && ends(request.out, ".h5");
  const bool to_ss = ends(request.in, ".h5") && ends(request.out, ".ss");
  if (!to_snapshot && !to_ss)
    throw Error(ExitCode::usage, "convert " + request.in + " " + request.out +
                                     ": expected IN.ss OUT.h5 (pkdgrav to ringpatch) or IN.h5 "
                                     "OUT.ss (ringpatch to pkdgrav)");
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    const parallel::Communicator self = parallel::Communicator::self();
    if (to_ss) {
      const io::StateFile state = io::read_state_file(self, request.in);
      io::SsFile ss{state.header.time, request.reduced, state.particles};
      io::write_ss_file(request.out, ss);
      std::cout << "convert: " << ss.particles.size() << " particles of " << request.in << " -> "
                << request.out << (request.reduced ? " (reduced)" : " (standard)") << "\n";
      return;
    }
    io::SsFile ss = io::read_ss_file(request.in);
    const config::Params params =
        request.params.empty() ? config::Params::defaults() : load_params(self, request.params, {});
    const Scene scene = Scene::from(params);
    io::StateHeader header;
    header.time = ss.time;
    header.particle_count = ss.particles.size();
    if (!request.params.empty() && scene.frame == Frame::patch) {
      header.omega = scene.omega;
      header.lx = scene.lx;
      header.ly = scene.ly;
      // Perrine (2011) eq. (2.2): the canonical azimuthal momentum of the patch frame.
      for (std::size_t i = 0; i < ss.particles.size(); ++i)
        ss.particles.momentum_y[i] =
            ss.particles.velocity[1][i] + 2 * scene.omega * ss.particles.position[0][i];
    }
    io::write_state_file(self, request.out, header, ss.particles, params);
    std::cout << "convert: " << ss.particles.size() << " particles of " << request.in << " ("
              << (ss.reduced ? "reduced" : "standard") << ") -> " << request.out << "\n";
  });
  return 0;
}

}  // namespace ringpatch::run
