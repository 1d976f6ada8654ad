// src/run/analyze_command.cpp — `ringpatch analyze`: one row per snapshot (snapshots or one
// snapshot's particles shared out over the ranks), the body tables, tau histograms, gap profiles
// and wake maps, in time order, as CSV and its HDF5 twin.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <tuple>

#include "ringpatch/analysis/gap_profile.hpp"
#include "ringpatch/analysis/snapshot_analysis.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/io/run_directory.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/run/commands.hpp"

namespace ringpatch::run {
namespace fs = std::filesystem;
namespace {

using analysis::Row;

analysis::AnalysisOptions checked_options(const AnalyzeRequest& request) {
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
  if (request.bodies != "all" && request.bodies != "aggregates" && request.bodies != "none")
    throw Error(ExitCode::usage,
                "analyze: --bodies '" + request.bodies + "': expected all, aggregates or none");
  if (request.split != "auto" && request.split != "snapshots" && request.split != "particles")
    throw Error(ExitCode::usage,
                "analyze: --split '" + request.split + "': expected snapshots, particles or auto");
  return options;
}

// What the ranks measured, first each its own share, then all of it (gathered in rank order).
struct Measured {
  std::vector<Row> rows;
  analysis::AnalysisTables tables;
  std::vector<double> histograms, power, acf, gaps;
  std::size_t map_nx = 0, map_ny = 0;
};

// This rank's share. Whole snapshots: k goes to rank k mod size, read whole there. Shared
// particles: every rank reads its block of every snapshot and the root keeps the rows (the body
// lists come from all).
Measured measure_share(const parallel::Communicator& comm, const AnalyzeRequest& request,
                       const analysis::AnalysisOptions& options, bool share_particles) {
  const bool aggregates_only = request.bodies == "aggregates";
  const parallel::Communicator self = parallel::Communicator::self();
  const parallel::Communicator& reader = share_particles ? comm : self;
  const std::size_t first = share_particles ? 0 : static_cast<std::size_t>(comm.rank());
  const std::size_t stride = share_particles ? 1 : static_cast<std::size_t>(comm.size());
  const bool keeps_rows = !share_particles || comm.is_root();
  Measured m;
  parallel::collective(comm, [&] {
    for (std::size_t k = first; k < request.snapshots.size(); k += stride) {
      const io::StateFile state = io::read_state_file(reader, request.snapshots[k]);
      analysis::SnapshotAnalysis a = analysis::analyze_snapshot(reader, state, options);
      if (request.bodies != "none") {
        const double t = state.header.time;
        for (const auto& b : analysis::body_records(t, a.bodies, aggregates_only))
          m.tables.bodies.push_back(b);
        for (const auto& b : analysis::body_records(t, a.gravitational, aggregates_only))
          m.tables.gravitational.push_back(b);
      }
      if (options.maps) {
        if (m.map_nx && (a.map_nx != m.map_nx || a.map_ny != m.map_ny))
          throw input_error("analyze --maps: " + request.snapshots[k] +
                            " has another patch grid than the snapshots before it (maps need "
                            "snapshots of one patch)");
        m.map_nx = a.map_nx;
        m.map_ny = a.map_ny;
      }
      if (!keeps_rows) continue;
      m.rows.push_back(a.row);
      a.tau_histogram.resize(options.tau_bins, std::numeric_limits<double>::quiet_NaN());
      m.histograms.insert(m.histograms.end(), a.tau_histogram.begin(), a.tau_histogram.end());
      if (options.gap) {
        a.gap_profile.resize(analysis::GapOptions{}.radial_bins,
                             std::numeric_limits<double>::quiet_NaN());
        m.gaps.insert(m.gaps.end(), a.gap_profile.begin(), a.gap_profile.end());
      }
      if (options.maps) {
        m.power.insert(m.power.end(), a.power_map.begin(), a.power_map.end());
        m.acf.insert(m.acf.end(), a.acf_map.begin(), a.acf_map.end());
      }
    }
  });
  return m;
}

// Everything of every rank, on every rank.
Measured gather(const parallel::Communicator& comm, Measured m, bool maps) {
  m.rows = comm.all_gather(m.rows);
  m.histograms = comm.all_gather(m.histograms);
  m.gaps = comm.all_gather(m.gaps);
  m.tables.bodies = comm.all_gather(m.tables.bodies);
  m.tables.gravitational = comm.all_gather(m.tables.gravitational);
  if (maps) {
    m.power = comm.all_gather(m.power);
    m.acf = comm.all_gather(m.acf);
    m.map_nx = static_cast<std::size_t>(comm.max(static_cast<std::int64_t>(m.map_nx)));
    m.map_ny = static_cast<std::size_t>(comm.max(static_cast<std::int64_t>(m.map_ny)));
    if (m.power.size() != m.rows.size() * (m.map_ny / 2 + 1) * m.map_nx)
      throw input_error("analyze --maps: the snapshots do not share one patch grid");
  }
  return m;
}

// The rows and their per-snapshot blocks in time order; the body tables in one order whatever
// the ranks and the split: by time, then the body's id (-1, the free or lone particles, first),
// then size.
std::vector<Row> into_time_order(Measured& m, const analysis::AnalysisOptions& options) {
  std::vector<std::size_t> order(m.rows.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return m.rows[a][0] < m.rows[b][0]; });
  auto reorder = [&](const std::vector<double>& blocks, std::size_t width) {
    std::vector<double> out;
    out.reserve(blocks.size());
    for (std::size_t k : order)
      out.insert(out.end(), blocks.begin() + static_cast<std::ptrdiff_t>(k * width),
                 blocks.begin() + static_cast<std::ptrdiff_t>((k + 1) * width));
    return out;
  };
  std::vector<Row> rows;
  for (std::size_t k : order) rows.push_back(m.rows[k]);
  analysis::AnalysisTables& tables = m.tables;
  tables.tau_bin = options.tau_bin;
  tables.tau_bins = options.tau_bins;
  tables.tau_histograms = reorder(m.histograms, options.tau_bins);
  if (options.gap) tables.gap_profiles = reorder(m.gaps, analysis::GapOptions{}.radial_bins);
  if (options.maps) {
    tables.map_nx = m.map_nx;
    tables.map_ny = m.map_ny;
    tables.power_maps = reorder(m.power, (m.map_ny / 2 + 1) * m.map_nx);
    tables.acf_maps = reorder(m.acf, m.map_ny * m.map_nx);
  }
  auto canonical = [](const auto& a, const auto& b) {
    return std::tie(a.time, a.aggregate, a.radius, a.mass) <
           std::tie(b.time, b.aggregate, b.radius, b.mass);
  };
  std::sort(tables.bodies.begin(), tables.bodies.end(), canonical);
  std::sort(tables.gravitational.begin(), tables.gravitational.end(), canonical);
  return rows;
}

using Averages = std::array<analysis::Average, analysis::column_names.size()>;

// On the root: the table on stdout or in request.out (+ its .h5 twin), and the averages.
void write_results(const AnalyzeRequest& request, const std::vector<Row>& rows,
                   analysis::AnalysisTables& tables, const std::optional<Averages>& averages) {
  const std::string table = analysis::rows_csv(rows);
  if (request.out.empty()) {
    std::cout << table;
  } else {
    const fs::path out(request.out);
    // Like `run --output`, a table path in a folder not yet made makes the folder.
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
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
}

}  // namespace

int analyze(const parallel::Communicator& comm, const AnalyzeRequest& request) {
  const analysis::AnalysisOptions options = checked_options(request);
  const bool share_particles =
      request.split == "particles" ||
      (request.split == "auto" && request.snapshots.size() < static_cast<std::size_t>(comm.size()));
  Measured all = gather(comm, measure_share(comm, request, options, share_particles), options.maps);
  const std::vector<Row> rows = into_time_order(all, options);
  std::optional<Averages> averages;
  if (request.equilibrium_start)
    averages = analysis::time_averages(rows, *request.equilibrium_start);
  parallel::collective(comm, [&] {
    if (comm.is_root()) write_results(request, rows, all.tables, averages);
  });
  return 0;
}

}  // namespace ringpatch::run
