// src/analysis/snapshot_analysis.cpp — the per-snapshot row of `ringpatch analyze`, time
// averages and the tables (Perrine (2011) §3.2).
#include "ringpatch/analysis/snapshot_analysis.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/analysis/gap_profile.hpp"
#include "ringpatch/analysis/power_law_fit.hpp"
#include "ringpatch/analysis/ring_structure.hpp"
#include "ringpatch/analysis/touching_groups.hpp"
#include "ringpatch/analysis/wake_spectrum.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/units.hpp"
#include "ringpatch/io/hdf5_handle.hpp"
#include "ringpatch/parallel/migration.hpp"
#include "ringpatch/parallel/orb_decomposition.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::size_t column(const char* name) {
  for (std::size_t k = 0; k < column_names.size(); ++k)
    if (std::string(column_names[k]) == name) return k;
  return column_names.size();
}

// The scene a snapshot describes, as far as the analysis needs it (frame, Omega, patch).
Scene scene_of(const io::StateHeader& h) {
  Scene s;
  s.frame = h.omega > 0 ? Frame::patch : (h.lx > 0 ? Frame::periodic : Frame::inertial);
  s.omega = s.omega_z = h.omega;
  s.lx = h.lx;
  s.ly = h.ly;
  return s;
}

}  // namespace

SnapshotAnalysis analyze_snapshot(const parallel::Communicator& comm, const io::StateFile& state,
                                  const AnalysisOptions& options) {
  const io::StateHeader& h = state.header;
  const Scene scene = scene_of(h);
  // Several ranks: each takes the particles of its ORB domain of the patch, so that contacts
  // (touching groups) need only the ghosts near the domain's edges.
  ParticleStore p = state.particles;
  if (comm.size() > 1 && h.lx > 0 && h.ly > 0) {
    parallel::OrbDecomposition domains;
    domains.build(comm, p, {{-0.5 * h.lx, -0.5 * h.ly}, {0.5 * h.lx, 0.5 * h.ly}});
    parallel::migrate(comm, domains, p);
  }
  std::vector<aggregate::RigidBody> bodies;  // every aggregate, on every rank
  const bool has_members =
      std::any_of(p.aggregate_id.begin(), p.aggregate_id.end(), [](auto a) { return a >= 0; });
  if (comm.any(has_members)) {
    // The module's own assembly: exact from /Aggregates, else unwrapped along contacts.
    aggregate::Aggregates assembly(scene, comm, aggregate::AggregateSettings::from({}));
    ParticleStore copy = p;
    assembly.adopt(copy, h.time, state.aggregates.bodies.empty() ? nullptr : &state.aggregates);
    bodies = assembly.bodies();
  }
  SnapshotAnalysis out;
  // This rank's free particles; the aggregates (replicated) are the root's to list.
  const std::vector<BodySize> aggregate_sizes = body_sizes(ParticleStore{}, bodies);
  out.bodies = body_sizes(p, {});
  if (comm.is_root())
    out.bodies.insert(out.bodies.end(), aggregate_sizes.begin(), aggregate_sizes.end());
  Row& row = out.row;
  row.fill(nan);
  auto set = [&](const char* name, double value) { row[column(name)] = value; };
  const auto n = static_cast<double>(comm.sum(static_cast<std::uint64_t>(p.size())));
  set("time", h.time);
  set("orbits", h.time * h.omega / constants::two_pi);
  set("n_particles", n);
  std::uint64_t free = 0;
  for (auto a : p.aggregate_id) free += a < 0 ? 1 : 0;
  free = comm.sum(free);
  set("free_percent", n > 0 ? 100.0 * static_cast<double>(free) / n : nan);
  set("n_aggregates", static_cast<double>(bodies.size()));
  double r_max = nan, r_max_members = nan, min_density = nan;
  for (const BodySize& b : aggregate_sizes) {
    if (!(b.radius <= r_max)) {
      r_max = b.radius;
      r_max_members = static_cast<double>(b.members);
    }
    if (!(b.density() >= min_density)) min_density = b.density();
  }
  set("r_max", r_max);
  set("r_max_members", r_max_members);
  set("min_density", min_density);
  auto radii_of = [](const std::vector<BodySize>& sizes) {
    std::vector<double> radii;
    radii.reserve(sizes.size());
    for (const BodySize& b : sizes) radii.push_back(b.radius);
    return radii;
  };
  const SlopeFit fit =
      fit_binned_power_law(comm, radii_of(out.bodies), options.bin_width, options.fit_minimum);
  set("alpha", fit.slope);
  set("alpha_err", fit.error);
  set("alpha_bins", fit.bins);
  set("alpha_intercept", fit.intercept);
  if (h.lx > 0 && h.ly > 0) {
    PatchGeometry g{h.lx, h.ly, h.omega, 0.0};
    if (scene.frame == Frame::patch) g.shear_offset = ShearedBoundary(scene).shear_offset(h.time);
    set("tau_phys", physical_optical_depth(comm, p, g, options.rays, options.seed));
    set("tau_dyn", dynamical_optical_depth(comm, p, g));
    const Dispersion d = velocity_dispersion(comm, p, g);
    set("sigma_x", d.sigma_x());
    set("sigma_y", d.sigma_y());
    set("sigma_z", d.sigma_z());
    set("sigma_xy", d.xy);
    double radius_sum = 0;
    for (double r : p.radius) radius_sum += r;
    const double mean_radius = comm.sum(radius_sum) / n;
    set("filling_factor", filling_factor(comm, p, g, options.midplane_fraction * mean_radius));
    if (h.omega > 0) set("toomre_q", toomre_q(comm, p, g, d));
    // Gravitational aggregates: touching groups, bonded or not, sized and fitted the same way.
    TouchingGroups touching = touching_groups(comm, p, scene, h.time, options.touching);
    double largest = -std::numeric_limits<double>::infinity();
    for (const BodySize& b : touching.groups) largest = std::max(largest, b.radius);
    largest = comm.max(largest);
    out.gravitational = std::move(touching.groups);
    const auto groups = comm.sum(static_cast<std::uint64_t>(out.gravitational.size()));
    out.gravitational.insert(out.gravitational.end(), touching.singles.begin(),
                             touching.singles.end());
    const SlopeFit group_fit = fit_binned_power_law(comm, radii_of(out.gravitational),
                                                    options.bin_width, options.fit_minimum);
    set("n_gravitational", static_cast<double>(groups));
    set("r_max_gravitational", std::isfinite(largest) ? largest : nan);
    set("alpha_gravitational", group_fit.slope);
    set("alpha_gravitational_err", group_fit.error);
    set("alpha_gravitational_intercept", group_fit.intercept);
    set("percolating_groups", static_cast<double>(touching.percolating));
    // Wakes (§1.4) from the surface density in the patch's own Fourier basis (the grid is
    // summed over the ranks; each rank transforms it).
    const PatchGrid surface = grid_of_patch(comm, p, g, options.wake_cell, GridWeight::mass);
    const WakeSpectrum spectrum = sheared_power_spectrum(surface, h.lx, h.ly, g.shear_offset);
    std::vector<double> acf = autocorrelation(spectrum);
    const WakeMeasure wake = dominant_wake(spectrum, acf);
    set("wake_wavelength", wake.wavelength);
    if (h.omega > 0 && surface.mean() > 0)
      set("wake_wavelength_critical",
          wake.wavelength / units::critical_wavelength(surface.mean(), h.omega));
    set("wake_pitch", wake.pitch_angle);
    set("wake_pitch_acf", wake.pitch_angle_acf);
    set("wake_peak_power", wake.peak_power);
    set("contrast_rms", wake.contrast_rms);
    const TauHistogram tau =
        local_optical_depth(comm, p, g, options.tau_cell, options.tau_bin, options.tau_bins);
    set("tau_dyn_local_sigma", tau.sigma);
    out.tau_histogram = tau.share;
    if (options.gap) {
      GapOptions gap_options;
      gap_options.centre = options.gap_centre;
      const GapProfile gap = gap_profile(comm, p, g, gap_options);
      set("gap_edge_inner", gap.inner_edge);
      set("gap_edge_outer", gap.outer_edge);
      set("gap_half_width", gap.half_width);
      set("edge_wavelength_inner", gap.inner_wavelength);
      set("edge_wavelength_outer", gap.outer_wavelength);
      set("edge_wavelength_theory", gap.predicted_wavelength);
      out.gap_profile = gap.radial_profile;
    }
    if (options.maps) {
      out.map_nx = spectrum.nx;
      out.map_ny = spectrum.ny;
      out.power_map = spectrum.power;
      out.acf_map = std::move(acf);
    }
  }
  set("scale_height", scale_height(comm, p));
  return out;
}

std::array<Average, column_names.size()> time_averages(const std::vector<Row>& rows,
                                                       double start_orbits) {
  std::array<Average, column_names.size()> out{};
  const std::size_t orbits = column("orbits"), alpha = column("alpha"),
                    alpha_err = column("alpha_err");
  for (std::size_t k = 0; k < column_names.size(); ++k) {
    std::vector<double> values, errors;
    for (const Row& r : rows)
      if (r[orbits] >= start_orbits && std::isfinite(r[k])) {
        values.push_back(r[k]);
        if (k == alpha) errors.push_back(std::isfinite(r[alpha_err]) ? r[alpha_err] : 0.0);
      }
    Average& a = out[k];
    a.samples = values.size();
    if (values.empty()) {
      a.mean = a.sigma = nan;
      continue;
    }
    for (double v : values) a.mean += v / static_cast<double>(values.size());
    double variance = 0;
    for (double v : values) variance += (v - a.mean) * (v - a.mean);
    variance = values.size() > 1 ? variance / static_cast<double>(values.size() - 1) : 0.0;
    double fit = 0;
    for (double e : errors) fit += e * e / static_cast<double>(errors.size());
    a.sigma = std::sqrt(variance + fit);
  }
  return out;
}

namespace {
std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}
}  // namespace

std::string rows_csv(const std::vector<Row>& rows) {
  std::ostringstream s;
  for (std::size_t k = 0; k < column_names.size(); ++k) s << (k ? "," : "") << column_names[k];
  s << "\n";
  for (const Row& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) s << (k ? "," : "") << number(r[k]);
    s << "\n";
  }
  return s.str();
}

std::string averages_csv(const std::array<Average, column_names.size()>& averages,
                         double start_orbits) {
  std::ostringstream s;
  s << "# time averages from orbit " << number(start_orbits)
    << " on (alpha's sigma includes the fit errors)\nquantity,mean,sigma,samples\n";
  for (std::size_t k = 0; k < column_names.size(); ++k)
    s << column_names[k] << "," << number(averages[k].mean) << "," << number(averages[k].sigma)
      << "," << averages[k].samples << "\n";
  return s.str();
}

std::vector<BodyRecord> body_records(double time, const std::vector<BodySize>& bodies,
                                     bool aggregates_only) {
  std::vector<BodyRecord> out;
  for (const BodySize& b : bodies) {
    if (aggregates_only && b.members < 2) continue;
    out.push_back(
        {time, b.aggregate, static_cast<std::int64_t>(b.members), b.mass, b.radius, b.density()});
  }
  return out;
}

namespace {

hid_t new_group(hid_t parent, const char* name) {
  const hid_t g = H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw std::runtime_error(std::string("cannot create group ") + name);
  return g;
}

void write_bodies(hid_t file, const char* name, const std::vector<BodyRecord>& bodies, hid_t xfer) {
  io::Hdf5Handle g(new_group(file, name), H5Gclose);
  auto column = [&](const char* field, auto get) {
    using T = decltype(get(bodies.front()));
    std::vector<T> values;
    values.reserve(bodies.size());
    for (const BodyRecord& b : bodies) values.push_back(get(b));
    io::write_rows(g.get(), field, bodies.size(), 1, 0, values, xfer);
  };
  if (bodies.empty()) return;
  column("Time", [](const BodyRecord& b) { return b.time; });
  column("AggregateID", [](const BodyRecord& b) { return b.aggregate; });
  column("Members", [](const BodyRecord& b) { return b.members; });
  column("Mass", [](const BodyRecord& b) { return b.mass; });
  column("Radius", [](const BodyRecord& b) { return b.radius; });
  column("Density", [](const BodyRecord& b) { return b.density; });
}

// A rows x (count / rows) block as a 2-D dataset (HDF5 layout: the last index fastest).
void write_block(hid_t group, const char* name, std::size_t rows, std::size_t width,
                 const std::vector<double>& values, hid_t xfer) {
  if (rows == 0 || width == 0) return;
  io::write_rows(group, name, rows, static_cast<int>(width), 0, values, xfer);
}

}  // namespace

void write_tables_hdf5(const std::string& path, const AnalysisTables& t) {
  io::write_hdf5_atomically(parallel::Communicator::self(), path, [&](hid_t file, hid_t xfer) {
    io::Hdf5Handle g(new_group(file, "/Analysis"), H5Gclose);
    for (std::size_t k = 0; k < column_names.size(); ++k) {
      std::vector<double> values;
      for (const Row& r : t.rows) values.push_back(r[k]);
      io::write_rows(g.get(), column_names[k], t.rows.size(), 1, 0, values, xfer);
    }
    if (t.tau_bins && t.tau_histograms.size() == t.rows.size() * t.tau_bins) {
      write_block(g.get(), "TauDynHistogram", t.rows.size(), t.tau_bins, t.tau_histograms, xfer);
      io::write_attribute(g.get(), "TauDynBinWidth", t.tau_bin);
    }
    if (!t.gap_profiles.empty() && t.gap_profiles.size() % t.rows.size() == 0)
      write_block(g.get(), "GapProfile", t.rows.size(), t.gap_profiles.size() / t.rows.size(),
                  t.gap_profiles, xfer);
    if (t.averages) {
      io::Hdf5Handle a(new_group(g.get(), "Averages"), H5Gclose);
      io::write_attribute(a.get(), "EquilibriumStart", t.equilibrium_start);
      for (std::size_t k = 0; k < column_names.size(); ++k)
        io::write_attribute(a.get(), column_names[k],
                            std::vector<double>{(*t.averages)[k].mean, (*t.averages)[k].sigma,
                                                static_cast<double>((*t.averages)[k].samples)});
    }
    write_bodies(file, "/Bodies", t.bodies, xfer);
    write_bodies(file, "/GravitationalBodies", t.gravitational, xfer);
    if (t.map_nx && t.map_ny) {
      io::Hdf5Handle w(new_group(file, "/Wakes"), H5Gclose);
      const std::size_t rows = t.rows.size();
      write_block(w.get(), "PowerSpectrum", rows * (t.map_ny / 2 + 1), t.map_nx, t.power_maps,
                  xfer);
      write_block(w.get(), "Autocorrelation", rows * t.map_ny, t.map_nx, t.acf_maps, xfer);
      io::write_attribute(
          w.get(), "GridShape",
          std::vector<double>{static_cast<double>(rows), static_cast<double>(t.map_ny),
                              static_cast<double>(t.map_nx)});
    }
  });
}

}  // namespace ringpatch::analysis
