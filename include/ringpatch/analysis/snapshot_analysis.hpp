// ringpatch/analysis/snapshot_analysis.hpp — one row of `ringpatch analyze` per snapshot (Perrine
// (2011) §3.2; the DESIGN.md table contract), the time averages of an equilibrated stretch, and
// the CSV / HDF5 tables they go to.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ringpatch/analysis/body_sizes.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::analysis {

// The columns, in table order (DESIGN.md's first, then ours).
inline constexpr std::array<const char*, 25> column_names = {"time",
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
                                                             "percolating_groups"};
using Row = std::array<double, column_names.size()>;

struct AnalysisOptions {
  double bin_width = 0.1;       // m (Fig. 3.1)
  double fit_minimum = 1.2;     // m: bins below are left out of alpha (§3.2)
  std::uint64_t rays = 100000;  // vertical test rays for tau_phys
  std::uint64_t seed = 1;
  double midplane_fraction = 0.25;  // half-thickness of the midplane slab in mean radii
  double touching = 0.01;  // gravitational aggregates: touching within this fraction of R_i + R_j
};

struct SnapshotAnalysis {
  Row row{};
  std::vector<BodySize> bodies;         // free particles and aggregates
  std::vector<BodySize> gravitational;  // groups of touching particles (bonded or not)
};

// A snapshot read on one rank: bodies from /Aggregates (exact) or assembled from the members.
SnapshotAnalysis analyze_snapshot(const io::StateFile& state, const AnalysisOptions& options);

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
// The same rows as /Analysis/<column> datasets (and /Analysis/Averages when given), written
// atomically.
void write_rows_hdf5(const std::string& path, const std::vector<Row>& rows,
                     const std::array<Average, column_names.size()>* averages);

}  // namespace ringpatch::analysis
