// src/run/run_report.cpp — the progress-line note and the end-of-run summaries of each module.
#include "ringpatch/run/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <vector>

namespace ringpatch::run {

void say(const parallel::Communicator& comm, const std::string& line) {
  if (comm.is_root()) std::cout << line << std::endl;
}

// The overlap census on the progress line (Perrine (2011) §2.3.6).
std::string overlap_note(const StepStats& s) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "  overlaps %llu (deepest %.2g R, volume %.2g)",
                static_cast<unsigned long long>(s.overlaps), s.deepest_overlap,
                s.overlap_volume_fraction);
  return buffer;
}

// The energy ledger (collide/energy_ledger.hpp): what each kind of event did to the random kinetic
// energy, what the drifts' straight paths did besides, and what happened between drifts.
namespace {
std::string energy_ledger_summary(const parallel::Communicator& comm,
                                  const collide::EnergyLedger& l) {
  using collide::EnergyLedger;
  // Every rank runs every drift (each its share of the particles).
  const double drifts = std::max(comm.max(static_cast<double>(l.drifts)), 1.0);
  const double start_free = comm.sum(l.start_free), start_members = comm.sum(l.start_members);
  const double mean = (start_free + start_members) / drifts;
  std::ostringstream out;
  char line[320];
  auto per_step = [&](double de) { return mean > 0 ? de / drifts / mean : 0.0; };
  std::snprintf(line, sizeof line,
                "energy ledger: E_rand = sum m |v - u(x)|^2 / 2, u = -1.5 Omega x e_y (patch "
                "frame); mean at drift starts %.6e J (%.1f%% in free spheres) over %.0f drifts; "
                "per kind, the change at the event instants (J) and per step relative to E_rand:",
                mean, mean > 0 ? 100 * start_free / drifts / mean : 0.0, drifts);
  out << line;
  // One row: the change (J), its free and members' shares, the members' motion about the COMs.
  auto row = [&](const char* label, const std::string& events, double f, double m, double i) {
    std::snprintf(line, sizeof line,
                  "\n  %-11s %17s  dE %+.4e J (free %+.4e, members %+.4e of which about COMs "
                  "%+.4e)  %+.3e per step",
                  label, events.c_str(), f + m, f, m, i, per_step(f + m));
    out << line;
  };
  double all_free = 0, all_members = 0, all_internal = 0;
  std::uint64_t all_events = 0;
  for (std::size_t k = 0; k < EnergyLedger::kinds; ++k) {
    const std::uint64_t n = comm.sum(l.events[k]);
    const double f = comm.sum(l.free[k]), m = comm.sum(l.members[k]);
    const double i = comm.sum(l.internal[k]);
    all_free += f;
    all_members += m;
    all_internal += i;
    all_events += n;
    row(collide::ledger_name(static_cast<collide::LedgerKind>(k)), std::to_string(n) + " events", f,
        m, i);
  }
  row("all events", std::to_string(all_events) + " events", all_free, all_members, all_internal);
  const double drift_free = comm.sum(l.end_free) - start_free;
  const double drift_members = comm.sum(l.end_members) - start_members;
  const double drift_internal = comm.sum(l.end_internal) - comm.sum(l.start_internal);
  const double drift = drift_free + drift_members;
  row("drifts", "", drift_free, drift_members, drift_internal);
  row("paths", "", drift_free - all_free, drift_members - all_members,
      drift_internal - all_internal);
  const double first = comm.sum(l.first_free) + comm.sum(l.first_members);
  const double last = comm.sum(l.last_free) + comm.sum(l.last_members);
  const double between_free = comm.sum(l.last_free) - comm.sum(l.first_free) - drift_free;
  row("between", "", between_free, last - first - drift - between_free,
      comm.sum(l.last_internal) - comm.sum(l.first_internal) - drift_internal);
  std::snprintf(line, sizeof line,
                "\n  run: E_rand %.6e J at the first drift's start, %.6e J at the last's end "
                "(%+.4e)",
                first, last, last - first);
  out << line;
  return out.str();
}
}  // namespace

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
  return std::string(buffer) + "\n" + energy_ledger_summary(comm, t.energy);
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
      "contacts left to overlap; %llu predictions kept by the path bound; frozen overlaps %llu "
      "(deepest %.2g R); %.3f ms/step in the aggregate hooks",
      a.bodies().size(), static_cast<unsigned long long>(a.member_count()),
      static_cast<unsigned long long>(t.merges), static_cast<unsigned long long>(t.liberations),
      static_cast<unsigned long long>(t.stress_liberations),
      static_cast<unsigned long long>(t.refinements), static_cast<unsigned long long>(t.misses),
      static_cast<unsigned long long>(t.jammed),
      static_cast<unsigned long long>(t.predictions_kept),
      static_cast<unsigned long long>(frozen.count), frozen.deepest,
      1e3 * t.seconds / static_cast<double>(std::max<std::int64_t>(steps, 1)));
  return buffer;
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

}  // namespace ringpatch::run
