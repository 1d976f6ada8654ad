// src/collide/collisions.cpp — the collision module: known sets, verification across ranks,
// write-back, overlap census.
#include "ringpatch/collide/collisions.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch::collide {
namespace {

struct HistoryMessage {
  std::uint64_t id;
  double until;
  std::uint64_t hash;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Cells of the memory order: a few particle diameters.
constexpr double sort_cell = 8.0;

// Retries widen the envelopes quickly: after a dozen they span any patch.
constexpr int max_attempts = 16;

// The census of every rank's pairs: count, deepest, and overlapped volume over particle volume.
void reduce_census(const ParticleStore& p, const OverlapStats& local,
                   const parallel::Communicator& comm, StepStats& stats) {
  double volume = 0;
  for (double r : p.radius) volume += 4.0 / 3.0 * constants::pi * r * r * r;
  std::vector<double> sums{static_cast<double>(local.count), local.overlapped_volume, volume};
  comm.sum_in_place(sums);
  stats.overlaps = static_cast<std::uint64_t>(sums[0]);
  stats.deepest_overlap = comm.max(local.deepest);
  stats.overlap_volume_fraction = sums[2] > 0 ? sums[1] / sums[2] : 0.0;
  stats.has_collisions = true;
}

}  // namespace

CollisionSettings CollisionSettings::from(const config::Settings& c) {
  CollisionSettings s;
  s.restitution = Restitution::from(c);
  s.eps_t = c.collisions.eps_t;
  s.overlap = c.collisions.overlap;
  s.search_margin = c.collisions.search_margin;
  s.keep_log = c.output.collision_log;
  return s;
}

DriftSettings Collisions::settings_from(const Scene& scene, const CollisionSettings& settings) {
  DriftSettings s;
  s.dt = scene.dt;
  s.restitution = settings.restitution;
  s.eps_t = settings.eps_t;
  s.overlap = settings.overlap;
  s.hill = scene.has_hill_terms();
  s.omega = scene.omega;
  return s;
}

Collisions::Collisions(const Scene& scene, const parallel::Communicator& comm,
                       const CollisionSettings& settings)
    : scene_(scene),
      comm_(comm),
      settings_(settings_from(scene, settings)),
      search_margin_(settings.search_margin),
      keep_log_(settings.keep_log) {}

bool Collisions::histories_agree(const KnownSet& known) const {
  const std::vector<double> influence = engine_.influence_times(known.movers);
  std::vector<std::vector<HistoryMessage>> outgoing(static_cast<std::size_t>(comm_.size()));
  for (std::size_t m = 0; m < known.movers.size(); ++m) {
    const Mover& ghost = known.movers[m];
    // Members placed from their body (owner -1) are checked through their body's other members.
    if (ghost.local || ghost.owner < 0 || influence[m] == -std::numeric_limits<double>::infinity())
      continue;
    outgoing[static_cast<std::size_t>(ghost.owner)].push_back(
        {ghost.id, influence[m],
         engine_.history_hash(static_cast<std::uint32_t>(m), influence[m])});
  }
  const std::vector<HistoryMessage> received = comm_.exchange(outgoing);
  if (received.empty()) return true;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> local_index;
  for (std::uint32_t m = 0; m < known.movers.size() && known.movers[m].local; ++m)
    local_index.emplace_back(known.movers[m].id, m);
  std::sort(local_index.begin(), local_index.end());
  for (const HistoryMessage& h : received) {
    const auto it = std::lower_bound(local_index.begin(), local_index.end(),
                                     std::make_pair(h.id, std::uint32_t{0}));
    if (it == local_index.end() || it->first != h.id) return false;
    if (engine_.history_hash(it->second, h.until) != h.hash) return false;
  }
  return true;
}

void Collisions::drift(ParticleStore& p, double time, double dt, StepStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  settings_.dt = dt;
  KnownSet known = run_verified(p, time, dt);
  if (settings_.energy_ledger) totals_.energy.add(engine_.ledger());
  drift_pairs_.reset();
  // One rank sees every pair: the census of the next inspection comes from them.
  if (bodies_ && comm_.size() == 1) keep_drift_pairs(known);
  write_back(known, dt, p);
  if (bodies_) bodies_->end_drift(known.movers, p);
  settings_.bodies = nullptr;
  stats.collisions = comm_.sum(count_events(known, time));
  StepStats census;
  take_census(known, engine_.final_overlaps(), p, census);
  drift_census_ = census;
  ++totals_.steps;
  totals_.last_step = stats.collisions;
  totals_.collisions += stats.collisions;
  totals_.ghosts += known.movers.size() - p.size();
  totals_.candidates += engine_.candidate_count();
  totals_.seconds += seconds_since(start);
}

KnownSet Collisions::run_verified(const ParticleStore& drifting, double time, double dt) {
  settings_.keep_histories = comm_.size() > 1;  // read by histories_agree only
  double margin = search_margin_;
  KnownSet known;
  const std::vector<double>* extra_reach = bodies_ ? &bodies_->extra_reach(drifting, dt) : nullptr;
  const std::vector<BodyCentre>* centres = bodies_ ? &bodies_->body_centres() : nullptr;
  for (int attempt = 0;; ++attempt) {
    if (attempt == max_attempts)
      throw Error(ExitCode::internal, "collisions: the drift did not verify after " +
                                          std::to_string(max_attempts) + " widenings");
    const auto gather_start = std::chrono::steady_clock::now();
    known = gather_known_set(
        comm_, drifting, scene_,
        {time, dt, margin, settings_.overlap == OverlapStrategy::backstep, extra_reach, centres});
    settings_.images = known.images;
    if (bodies_) settings_.bodies = &bodies_->begin_drift(known.movers, time, dt);
    const auto events_start = std::chrono::steady_clock::now();
    totals_.known_set_seconds += seconds_since(gather_start);
    // An error only some ranks meet (a body touching its own image is seen where the body is)
    // must reach every rank before the next collective.
    std::optional<Error> failure;
    try {
      engine_.run(known.movers, known.appearances, settings_);
    } catch (const Error& e) {
      failure = e;
    }
    totals_.events_seconds += seconds_since(events_start);
    bool redo = engine_.envelope_exceeded();
    if (comm_.size() > 1) redo = !histories_agree(known) || redo;
    if (!comm_.any(redo || failure)) return known;
    if (comm_.any(failure.has_value()))
      parallel::collective(comm_, [&] {
        if (failure) throw *failure;
      });
    ++totals_.retries;
    margin = 2 * margin + 2;
  }
}

void Collisions::keep_drift_pairs(const KnownSet& known) {
  // One rank: every mover is local.
  std::vector<EndPair> pairs;
  for (const OverlapPair& pair : engine_.final_overlaps()) {
    const Mover &a = known.movers[pair.a], &b = known.movers[pair.b];
    if (a.aggregate >= 0 && a.aggregate == b.aggregate) continue;  // frozen (see take_census)
    pairs.push_back({a.id, b.id, pair.image_x, pair.image_y, pair.separation, a.mass, a.radius,
                     b.mass, b.radius});
  }
  std::sort(pairs.begin(), pairs.end(), [](const EndPair& x, const EndPair& y) {
    return std::tie(x.first, x.second, x.image_x, x.image_y) <
           std::tie(y.first, y.second, y.image_x, y.image_y);
  });
  drift_pairs_ = std::move(pairs);
}

void Collisions::write_back(const KnownSet& known, double dt, ParticleStore& p) const {
  for (std::size_t i = 0; i < p.size(); ++i) {  // the local movers are the store's particles
    const Mover& m = known.movers[i];
    const Vec3 end = m.at(dt);
    for (int k = 0; k < 3; ++k) {
      p.position[k][i] = end[k];
      p.velocity[k][i] = m.velocity[k];
      p.spin[k][i] = m.spin[k];
    }
    p.momentum_y[i] = m.momentum_y;
  }
}

std::uint64_t Collisions::count_events(const KnownSet& known, double time) {
  std::uint64_t resolved = 0;
  const auto& events = engine_.events();
  const auto& event_movers = engine_.event_movers();
  for (std::size_t k = 0; k < events.size(); ++k) {
    // Counted by the rank owning the lower id (the first mover), so each collision once.
    if (!known.movers[event_movers[k].first].local) continue;
    const CollisionEvent& e = events[k];
    if (e.outcome != Outcome::adjust) ++resolved;
    if (keep_log_)
      log_.push_back({time + e.time, e.first, e.second, e.normal_speed,
                      static_cast<std::int32_t>(e.outcome), e.image_x});
  }
  return resolved;
}

void Collisions::take_census(const KnownSet& known, const std::vector<OverlapPair>& pairs,
                             const ParticleStore& p, StepStats& stats) {
  // Local movers are the store's particles in order: a local mover's index is its particle's.
  OverlapStats local;
  contacts_.clear();
  for (const OverlapPair& pair : pairs) {
    const Mover &a = known.movers[pair.a], &b = known.movers[pair.b];
    // Inside one aggregate: frozen, counted by the aggregate module (Perrine (2011) §2.3.6).
    if (a.aggregate >= 0 && a.aggregate == b.aggregate) continue;
    if (a.local) {
      local.add(a.radius, b.radius, pair.separation.norm());
      contacts_.push_back({pair.a, pair.separation, b.mass, b.radius});
    }
    if (b.local) contacts_.push_back({pair.b, -pair.separation, a.mass, a.radius});
  }
  reduce_census(p, local, comm_, stats);
}

void Collisions::census_from_drift_pairs(const ParticleStore& p, StepStats& stats) {
  // This rank's particles by id (ids are 0..N-1), as take_census counts them.
  std::uint64_t largest = 0;
  for (std::uint64_t id : p.id) largest = std::max(largest, id);
  for (const EndPair& pair : *drift_pairs_) largest = std::max(largest, pair.second);
  constexpr std::size_t absent = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> index_of(largest + 1, absent);
  for (std::size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = i;
  OverlapStats local;
  contacts_.clear();
  for (const EndPair& pair : *drift_pairs_) {
    const std::size_t a = index_of[pair.first], b = index_of[pair.second];
    if (a != absent) {
      local.add(pair.first_radius, pair.second_radius, pair.separation.norm());
      contacts_.push_back({a, pair.separation, pair.second_mass, pair.second_radius});
    }
    if (b != absent) contacts_.push_back({b, -pair.separation, pair.first_mass, pair.first_radius});
  }
  reduce_census(p, local, comm_, stats);
}

void Collisions::inspect(ParticleStore& p, double time, StepStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  // Neighbours close in memory: the searches below and in the drift then stay in cache.
  if (inspections_++ % sort_interval == 0) p.sort_by_cell(sort_cell);
  // Wrapping and migration move no pair relative to its images: the census of the end of the
  // drift holds. With hard spheres it is almost always empty, and then nothing needs searching.
  if (drift_census_ && drift_census_->overlaps == 0) {
    stats = *drift_census_;
    contacts_.clear();
  } else if (drift_census_ && drift_pairs_) {
    const auto census_start = std::chrono::steady_clock::now();
    census_from_drift_pairs(p, stats);
    totals_.census_seconds += seconds_since(census_start);
  } else {
    const KnownSet known = gather_known_set(comm_, p, scene_, {time, 0.0, 0.0, false});
    const auto census_start = std::chrono::steady_clock::now();
    take_census(known, find_overlaps(known, 0.0, overlap_grid_), p, stats);
    totals_.census_seconds += seconds_since(census_start);
  }
  drift_census_.reset();
  drift_pairs_.reset();
  totals_.seconds += seconds_since(start);
}

std::vector<LoggedCollision> Collisions::take_log() {
  std::vector<LoggedCollision> out;
  out.swap(log_);
  return out;
}

}  // namespace ringpatch::collide
