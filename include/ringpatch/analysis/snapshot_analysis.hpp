// ringpatch/analysis/snapshot_analysis.hpp — one row of `ringpatch analyze` per snapshot (Perrine
// (2011) §3.2; the table contract of docs/analysis_tables.md), the time averages of an equilibrated
// stretch, and the CSV / HDF5 tables they go to.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "ringpatch/analysis/body_sizes.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::analysis {

// The columns, in table order (the contract's first, then the rest).
inline constexpr std::array<const char*, 40> column_names = {"time",
                                                             "orbits",
                                                             "n_particles",
                                                             "free_percent",
                                                             "n_aggregates",
                                                             "r_max",
                                                             "alpha",
                                                             "alpha_err",
                                                             "tau_phys",
                                                             "tau_dyn",
                                                             "scale_height",
                                                             "sigma_x",
                                                             "sigma_y",
                                                             "sigma_z",
                                                             "filling_factor",
                                                             "toomre_q",
                                                             "sigma_xy",
                                                             "alpha_bins",
                                                             "r_max_members",
                                                             "min_density",
                                                             "n_gravitational",
                                                             "r_max_gravitational",
                                                             "alpha_gravitational",
                                                             "alpha_gravitational_err",
                                                             "percolating_groups",
                                                             "wake_wavelength",
                                                             "wake_wavelength_critical",
                                                             "wake_pitch",
                                                             "wake_pitch_acf",
                                                             "wake_peak_power",
                                                             "contrast_rms",
                                                             "tau_dyn_local_sigma",
                                                             "alpha_intercept",
                                                             "alpha_gravitational_intercept",
                                                             "gap_edge_inner",
                                                             "gap_edge_outer",
                                                             "gap_half_width",
                                                             "edge_wavelength_inner",
                                                             "edge_wavelength_outer",
                                                             "edge_wavelength_theory"};
using Row = std::array<double, column_names.size()>;

struct AnalysisOptions {
  double bin_width = 0.1;       // m (Fig. 3.1)
  double fit_minimum = 1.2;     // m: bins below are left out of alpha (§3.2)
  std::uint64_t rays = 100000;  // vertical test rays for tau_phys
  std::uint64_t seed = 1;
  double midplane_fraction = 0.25;  // half-thickness of the midplane slab in mean radii
  double touching = 0.01;  // gravitational aggregates: touching within this fraction of R_i + R_j
  double wake_cell = 2.0;  // m: grid of the surface density for the wake spectrum
  double tau_cell = 10.0;  // m: grid of the local optical depths (a 1 m particle adds 0.03)
  double tau_bin = 0.05;   // width of the local optical depth histogram's bins
  std::size_t tau_bins = 60;
  bool maps = false;      // keep the power spectrum and autocorrelation of each snapshot
  bool gap = false;       // a moonlet's gap and edge waves (Perrine (2011) §5.1.2)
  double gap_centre = 0;  // m, the moonlet's radial position
};

struct SnapshotAnalysis {
  Row row{};
  std::vector<BodySize> bodies;         // free particles and aggregates
  std::vector<BodySize> gravitational;  // groups of touching particles (bonded or not), then
                                        // the particles that touch nobody
  std::vector<double> tau_histogram;    // shares of the local tau bins (patch frames only)
  // With AnalysisOptions::maps: the wake spectrum's power (rows() x nx) and the centred
  // autocorrelation (ny x nx) of the surface density.
  std::size_t map_nx = 0, map_ny = 0;
  std::vector<double> power_map, acf_map;
  std::vector<double> gap_profile;  // with AnalysisOptions::gap: Sigma(x) in 240 radial bins
};

// Collective over the ranks that share the snapshot, each holding a part of its particles (any
// part: they are moved to ORB domains first); Communicator::self() for a snapshot read whole.
// Bodies come from /Aggregates (exact) or are assembled from the members. Every rank gets the row,
// histogram, profile and maps; `bodies` and `gravitational` are this rank's share of the lists.
SnapshotAnalysis analyze_snapshot(const parallel::Communicator& comm, const io::StateFile& state,
                                  const AnalysisOptions& options);

// Mean and 1 sigma of each column over the rows at or after `start_orbits`; alpha's sigma
// combines the scatter with each row's fit error, sqrt(var + <alpha_err^2>) (§3.2, Fig. 3.3).
struct Average {
  double mean = 0, sigma = 0;
  std::size_t samples = 0;
};
std::array<Average, column_names.size()> time_averages(const std::vector<Row>& rows,
                                                       double start_orbits);

// The table as CSV text (rows, then nothing else) and the averages as CSV text.
std::string rows_csv(const std::vector<Row>& rows);
std::string averages_csv(const std::array<Average, column_names.size()>& averages,
                         double start_orbits);
// One body of one snapshot, for the size and density distributions (Figs. 3.1, 3.2).
struct BodyRecord {
  double time = 0;              // the snapshot's
  std::int64_t aggregate = -1;  // -1: a free particle (bonded table) or a lone one (touching)
  std::int64_t members = 1;
  double mass = 0, radius = 0, density = 0;
};
std::vector<BodyRecord> body_records(double time, const std::vector<BodySize>& bodies,
                                     bool aggregates_only);

// Everything `ringpatch analyze` writes to the HDF5 twin of its table, rows in time order.
struct AnalysisTables {
  std::vector<Row> rows;
  const std::array<Average, column_names.size()>* averages = nullptr;
  double equilibrium_start = 0;  // orbits, of the averages
  std::vector<BodyRecord> bodies, gravitational;
  double tau_bin = 0;
  std::size_t tau_bins = 0;
  std::vector<double> tau_histograms;  // rows x tau_bins
  std::size_t map_nx = 0, map_ny = 0;  // 0: no maps
  std::vector<double> power_maps;      // rows x (map_ny / 2 + 1) x map_nx
  std::vector<double> acf_maps;        // rows x map_ny x map_nx
  std::vector<double> gap_profiles;    // rows x 240 (empty: no gap analysis)
};
// /Analysis/<column> datasets (and /Analysis/Averages), /Analysis/TauDynHistogram, /Bodies and
// /GravitationalBodies (a dataset per BodyRecord field), /Wakes/PowerSpectrum and
// /Wakes/Autocorrelation, /Analysis/GapProfile; written atomically.
void write_tables_hdf5(const std::string& path, const AnalysisTables& tables);

}  // namespace ringpatch::analysis
