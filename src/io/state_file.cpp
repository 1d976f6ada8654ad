// src/io/state_file.cpp — collective HDF5 writing and reading of particle states.
#include "ringpatch/io/state_file.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iterator>
#include <stdexcept>

#include "ringpatch/core/build_info.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/io/hdf5_handle.hpp"
#include "ringpatch/parallel/hdf5_access.hpp"
#include "ringpatch/parallel/migration.hpp"
#include "ringpatch/parallel/orb_decomposition.hpp"

namespace ringpatch::io {
namespace {

namespace fs = std::filesystem;

// Why our own checksums rather than HDF5's Fletcher32 filter: Fletcher32 works with collective
// writes here (parallel HDF5 1.10.8, 1 to 3 ranks, ranks without rows included), but it needs
// chunked datasets and the filtered collective write path, it is lost when a file is repacked
// with other filters (h5repack -f GZIP=1 drops it, and long runs' checkpoints are kept
// gzip-repacked), and a per-chunk 32-bit sum checks bytes, not the values a restart uses. A sum
// over values of a 64-bit hash (hdf5_handle.hpp) is the same for any rank count and layout and
// costs one exchange.
constexpr const char* checksum_attribute = "Checksum";
// On /Checkpoint: present when every dataset of the file carries its checksum.
constexpr const char* checksums_attribute = "DatasetChecksums";
// On /Checkpoint: the same sum over the attributes a restart continues from (restart_values).
constexpr const char* attribute_checksum_attribute = "AttributeChecksum";
constexpr const char* checksum_algorithm =
    "sum mod 2^64 over the elements of m(bits ^ m(row-major index + 0x9e3779b97f4a7c15)), "
    "m = the SplitMix64 finalizer";

template <class T>
std::vector<T> interleave(const std::array<std::vector<T>, 3>& c) {
  std::vector<T> out(3 * c[0].size());
  for (std::size_t i = 0; i < c[0].size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = c[k][i];
  return out;
}

void deinterleave(const std::vector<double>& in, std::array<std::vector<double>, 3>& c) {
  const std::size_t n = in.size() / 3;
  for (int k = 0; k < 3; ++k) {
    c[k].resize(n);
    for (std::size_t i = 0; i < n; ++i) c[k][i] = in[3 * i + k];
  }
}

// The attributes a restart continues from, as 64-bit patterns in a fixed order: /Header Time and
// Step, the /Checkpoint schedule, /Aggregates NextID.
std::uint64_t restart_attribute_checksum(double time, std::int64_t step, const RunProgress& r,
                                         std::int64_t next_aggregate_id) {
  auto bits = [](auto v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  const std::uint64_t values[] = {bits(time),
                                  bits(step),
                                  bits(r.start_time),
                                  bits(r.domain_ranks),
                                  bits(r.next_snapshot_index),
                                  bits(r.next_snapshot_time),
                                  bits(r.next_checkpoint_index),
                                  bits(r.next_checkpoint_time),
                                  bits(next_aggregate_id)};
  return partial_checksum(values, std::size(values), 0);
}

// Writes datasets (write_rows) and keeps this rank's part of each one's checksum, in writing
// order, which every rank shares because the writes are collective.
class RowWriter {
 public:
  explicit RowWriter(hid_t transfer) : transfer_(transfer) {}
  template <class T>
  void rows(hid_t group, const std::string& name, std::uint64_t total_rows, int width,
            std::uint64_t first_row, const std::vector<T>& data) {
    parts_.push_back(write_rows(group, name, total_rows, width, first_row, data, transfer_));
    paths_.push_back(object_path(group) + "/" + name);
  }
  // Collective: sums every dataset's parts over the ranks in one exchange and stores the sum as
  // the dataset's "Checksum" attribute.
  void store_checksums(const parallel::Communicator& comm, hid_t file) const {
    const std::vector<std::uint64_t> all = comm.all_gather(parts_);
    for (std::size_t k = 0; k < paths_.size(); ++k) {
      std::uint64_t sum = 0;  // modulo 2^64, so the order of the ranks does not matter
      for (std::size_t r = 0; r < static_cast<std::size_t>(comm.size()); ++r)
        sum += all[r * paths_.size() + k];
      Hdf5Handle set(H5Dopen2(file, paths_[k].c_str(), H5P_DEFAULT), H5Dclose);
      if (!set.valid()) throw std::runtime_error("cannot open dataset '" + paths_[k] + "'");
      write_attribute(set.get(), checksum_attribute, sum);
    }
  }

 private:
  static std::string object_path(hid_t group) {
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(H5Iget_name(group, nullptr, 0), 0)),
                     '\0');
    H5Iget_name(group, name.data(), name.size() + 1);
    return name;
  }
  hid_t transfer_;
  std::vector<std::uint64_t> parts_;
  std::vector<std::string> paths_;
};

Hdf5Handle make_group(hid_t file, const char* name) {
  Hdf5Handle g(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw std::runtime_error(std::string("cannot create group ") + name);
  return g;
}

void write_header(hid_t file, const StateHeader& h) {
  auto g = make_group(file, "/Header");
  const std::vector<std::uint64_t> counts{0, h.particle_count, 0, 0, 0, 0}, zeros(6, 0);
  write_attribute(g.get(), "Time", h.time);
  write_attribute(g.get(), "NumPart_Total", counts);
  write_attribute(g.get(), "NumPart_ThisFile", counts);
  write_attribute(g.get(), "NumPart_Total_HighWord", zeros);
  write_attribute(g.get(), "MassTable", std::vector<double>(6, 0.0));
  write_attribute(g.get(), "BoxSize", std::max(h.lx, h.ly));
  write_attribute(g.get(), "Dimension", std::int64_t{3});
  write_attribute(g.get(), "Code", std::string("ringpatch"));
  write_attribute(g.get(), "FormatVersion", format_version);
  write_attribute(g.get(), "PatchSize", std::vector<double>{h.lx, h.ly, 0.0});
  write_attribute(g.get(), "OrbitalFrequency", h.omega);
  write_attribute(g.get(), "Step", h.step);
  // Keys GADGET readers (yt, pynbody) look for; a ring patch has no cosmology.
  write_attribute(g.get(), "NumFilesPerSnapshot", std::int64_t{1});
  write_attribute(g.get(), "Redshift", 0.0);
  write_attribute(g.get(), "Omega0", 0.0);
  write_attribute(g.get(), "OmegaLambda", 0.0);
  write_attribute(g.get(), "HubbleParam", 1.0);
  for (const char* flag :
       {"Flag_Sfr", "Flag_Cooling", "Flag_Feedback", "Flag_StellarAge", "Flag_Metals"})
    write_attribute(g.get(), flag, std::int64_t{0});
  if (h.collisions) {
    // Perrine (2011) §2.3.6: the overlap census of this state, and the collision counts.
    auto c = make_group(file, "/Collisions");
    write_attribute(c.get(), "OverlapCount", static_cast<std::int64_t>(h.collisions->overlaps));
    write_attribute(c.get(), "DeepestOverlap", h.collisions->deepest_overlap);
    write_attribute(c.get(), "OverlapVolumeFraction", h.collisions->overlap_volume_fraction);
    write_attribute(c.get(), "CollisionsLastStep",
                    static_cast<std::int64_t>(h.collisions->collisions_last_step));
    write_attribute(c.get(), "CollisionsTotal",
                    static_cast<std::int64_t>(h.collisions->collisions_total));
    if (h.collisions->aggregates) {
      write_attribute(c.get(), "FrozenOverlapCount",
                      static_cast<std::int64_t>(h.collisions->frozen_overlaps));
      write_attribute(c.get(), "DeepestFrozenOverlap", h.collisions->deepest_frozen_overlap);
    }
  }
}

void write_units(hid_t file) {
  auto g = make_group(file, "/Units");
  write_attribute(g.get(), "UnitLength_in_cm", constants::unit_length_in_cm);
  write_attribute(g.get(), "UnitMass_in_g", constants::unit_mass_in_g);
  write_attribute(g.get(), "UnitTime_in_s", constants::unit_time_in_s);
  write_attribute(g.get(), "UnitVelocity_in_cm_per_s", constants::unit_velocity_in_cm_per_s);
}

void write_particles(hid_t file, const ParticleStore& b, std::uint64_t n, std::uint64_t first,
                     RowWriter& out) {
  auto g = make_group(file, "/PartType1");
  out.rows(g.get(), "Coordinates", n, 3, first, interleave(b.position));
  out.rows(g.get(), "Velocities", n, 3, first, interleave(b.velocity));
  out.rows(g.get(), "Masses", n, 1, first, b.mass);
  out.rows(g.get(), "Radii", n, 1, first, b.radius);
  out.rows(g.get(), "ParticleIDs", n, 1, first, b.id);
  out.rows(g.get(), "Spins", n, 3, first, interleave(b.spin));
  out.rows(g.get(), "AggregateIDs", n, 1, first, b.aggregate_id);
  out.rows(g.get(), "CanonicalMomentumY", n, 1, first, b.momentum_y);
}

// The /Aggregates group (docs/file_formats.md), one row per aggregate, plus the COM's P_y
// (MomentumY), the next free id (attribute NextID) and each body's members in /Aggregates/Members
// (ParticleIDs and body-frame Offsets, NumMembers rows per body, in body order), so that a file
// read back reproduces the bodies bit for bit. Written by rank 0 (the table is the same on every
// rank).
void write_aggregates(hid_t file, const aggregate::AggregateTable* table, bool root,
                      RowWriter& out) {
  auto g = make_group(file, "/Aggregates");
  std::vector<std::int64_t> ids, counts;
  std::vector<std::uint64_t> member_ids;
  std::vector<double> mass, centre, velocity, orientation, spin, moments, momentum_y, offsets;
  const std::uint64_t n = table ? table->bodies.size() : 0;
  std::uint64_t members = 0;
  if (table)
    for (const aggregate::RigidBody& b : table->bodies) members += b.members.size();
  if (table && root)
    for (const aggregate::RigidBody& b : table->bodies) {
      ids.push_back(b.id);
      counts.push_back(static_cast<std::int64_t>(b.members.size()));
      mass.push_back(b.mass);
      momentum_y.push_back(b.momentum_y);
      for (int k = 0; k < 3; ++k) {
        centre.push_back(b.centre[k]);
        velocity.push_back(b.velocity[k]);
        spin.push_back(b.spin[k]);
        moments.push_back(b.moments[k]);
      }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) orientation.push_back(b.orientation(r, c));
      for (const aggregate::Member& m : b.members) {
        member_ids.push_back(m.id);
        for (int k = 0; k < 3; ++k) offsets.push_back(m.offset[k]);
      }
    }
  out.rows(g.get(), "AggregateIDs", n, 1, 0, ids);
  out.rows(g.get(), "Mass", n, 1, 0, mass);
  out.rows(g.get(), "CentreOfMass", n, 3, 0, centre);
  out.rows(g.get(), "Velocity", n, 3, 0, velocity);
  out.rows(g.get(), "Orientation", n, 9, 0, orientation);
  out.rows(g.get(), "AngularVelocity", n, 3, 0, spin);
  out.rows(g.get(), "PrincipalMoments", n, 3, 0, moments);
  out.rows(g.get(), "NumMembers", n, 1, 0, counts);
  out.rows(g.get(), "MomentumY", n, 1, 0, momentum_y);
  write_attribute(g.get(), "NextID", table ? table->next_id : std::int64_t{0});
  auto m = make_group(file, "/Aggregates/Members");
  out.rows(m.get(), "ParticleIDs", members, 1, 0, member_ids);
  out.rows(m.get(), "Offsets", members, 3, 0, offsets);
}

// Every rank reads the whole (small) table. Files without member data give bodies without
// members (the run then assembles them from the particles).
aggregate::AggregateTable read_aggregates(hid_t file, hid_t xfer) {
  aggregate::AggregateTable t;
  Hdf5Handle g(H5Gopen2(file, "/Aggregates", H5P_DEFAULT), H5Gclose);
  const std::uint64_t n = dataset_rows(g.get(), "AggregateIDs");
  if (H5Aexists(g.get(), "NextID") > 0) t.next_id = read_attribute_int(g.get(), "NextID");
  if (n == 0) return t;
  const auto ids = read_rows<std::int64_t>(g.get(), "AggregateIDs", 1, 0, n, xfer);
  const bool full = has_link(g.get(), "Members") && has_link(g.get(), "NumMembers");
  // Without members (an initial-conditions file) the bodies are assembled from their particles:
  // only AngularVelocity (the inertial spin in the body axes of Orientation, identity when absent)
  // is taken from the row, when given. A file with members must hold every dataset.
  auto column = [&](const char* name, int width, double fill) {
    if (full || has_link(g.get(), name)) return read_rows<double>(g.get(), name, width, 0, n, xfer);
    std::vector<double> values(n * static_cast<std::uint64_t>(width), fill);
    if (width == 9)
      for (std::uint64_t k = 0; k < n; ++k)
        values[9 * k] = values[9 * k + 4] = values[9 * k + 8] = 1;
    return values;
  };
  t.spins_given = full || has_link(g.get(), "AngularVelocity");
  const auto mass = column("Mass", 1, 0);
  const auto centre = column("CentreOfMass", 3, 0);
  const auto velocity = column("Velocity", 3, 0);
  const auto orientation = column("Orientation", 9, 0);
  const auto spin = column("AngularVelocity", 3, 0);
  const auto moments = column("PrincipalMoments", 3, 0);
  std::vector<std::int64_t> counts;
  std::vector<std::uint64_t> member_ids;
  std::vector<double> offsets, momentum_y;
  if (full) {
    counts = read_rows<std::int64_t>(g.get(), "NumMembers", 1, 0, n, xfer);
    Hdf5Handle m(H5Gopen2(g.get(), "Members", H5P_DEFAULT), H5Gclose);
    const std::uint64_t members = dataset_rows(m.get(), "ParticleIDs");
    member_ids = read_rows<std::uint64_t>(m.get(), "ParticleIDs", 1, 0, members, xfer);
    offsets = read_rows<double>(m.get(), "Offsets", 3, 0, members, xfer);
    if (has_link(g.get(), "MomentumY"))
      momentum_y = read_rows<double>(g.get(), "MomentumY", 1, 0, n, xfer);
  }
  std::size_t next_member = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    aggregate::RigidBody b;
    b.id = ids[k];
    b.mass = mass[k];
    for (int c = 0; c < 3; ++c) {
      b.centre[c] = centre[3 * k + c];
      b.velocity[c] = velocity[3 * k + c];
      b.spin[c] = spin[3 * k + c];
      b.moments[c] = moments[3 * k + c];
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.orientation(r, c) = orientation[9 * k + 3 * r + c];
    if (full) {
      b.momentum_y = momentum_y.empty() ? b.velocity[1] : momentum_y[k];
      for (std::int64_t m = 0; m < counts[k]; ++m, ++next_member) {
        const Vec3 offset(offsets[3 * next_member], offsets[3 * next_member + 1],
                          offsets[3 * next_member + 2]);
        b.members.push_back({member_ids[next_member], offset, 0.0, 0.0});
      }
    }
    t.bodies.push_back(std::move(b));
  }
  return t;
}

void write_parameters(hid_t file, const config::Params& params) {
  auto g = make_group(file, "/RunParameters");
  for (const auto& [name, value] : params.values()) {
    std::visit(
        [&, &n = name](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, bool>)
            write_attribute(g.get(), n, std::int64_t{v ? 1 : 0});
          else
            write_attribute(g.get(), n, v);
        },
        value);
  }
  write_attribute(g.get(), "parameter_file", params.source_text());
  write_attribute(g.get(), "parameter_source", params.source_name());
}

void write_code(hid_t file, int ranks) {
  auto g = make_group(file, "/Code");
  write_attribute(g.get(), "version", build_info::version());
  write_attribute(g.get(), "git_revision", build_info::git_revision());
  write_attribute(g.get(), "compiler", build_info::compiler());
  write_attribute(g.get(), "libraries", build_info::library_versions());
  write_attribute(g.get(), "ranks", std::int64_t{ranks});
}

void write_progress(hid_t file, const RunProgress& r, bool root, RowWriter& out) {
  auto g = make_group(file, "/Checkpoint");
  // Domain cuts: rank 0 writes the rows, the others take part in the collective write.
  constexpr int width = parallel::OrbDecomposition::row_width;
  const std::uint64_t rows = r.domain_rows.size() / width;
  out.rows(g.get(), "DomainCuts", rows, width, 0, root ? r.domain_rows : std::vector<double>{});
  write_attribute(g.get(), "domain_ranks", r.domain_ranks);
  write_attribute(g.get(), "start_time", r.start_time);
  write_attribute(g.get(), "next_snapshot_index", r.next_snapshot_index);
  write_attribute(g.get(), "next_snapshot_time", r.next_snapshot_time);
  write_attribute(g.get(), "next_checkpoint_index", r.next_checkpoint_index);
  write_attribute(g.get(), "next_checkpoint_time", r.next_checkpoint_time);
}

// The output schedule and rank count of a /Checkpoint group, as write_progress stores them (the
// domain cuts are a dataset, read where they are needed).
RunProgress read_schedule(hid_t checkpoint) {
  RunProgress r;
  r.start_time = read_attribute_double(checkpoint, "start_time");
  r.next_snapshot_index = read_attribute_int(checkpoint, "next_snapshot_index");
  r.next_snapshot_time = read_attribute_double(checkpoint, "next_snapshot_time");
  r.next_checkpoint_index = read_attribute_int(checkpoint, "next_checkpoint_index");
  r.next_checkpoint_time = read_attribute_double(checkpoint, "next_checkpoint_time");
  if (H5Aexists(checkpoint, "domain_ranks") > 0)
    r.domain_ranks = read_attribute_int(checkpoint, "domain_ranks");
  return r;
}

struct AccelerationRecord {
  std::uint64_t id;
  double a[3];
};

// The accelerations of this rank's id block, interleaved (N x 3).
std::vector<double> acceleration_block(const parallel::Communicator& comm,
                                       const ParticleStore& local,
                                       const ParticleStore::VectorColumns& a, std::uint64_t n) {
  std::vector<AccelerationRecord> records(local.size());
  for (std::size_t i = 0; i < local.size(); ++i)
    records[i] = {local.id[i], {a[0][i], a[1][i], a[2][i]}};
  std::vector<double> out;
  for (const auto& r : parallel::gather_id_block(comm, records, n))
    out.insert(out.end(), r.a, r.a + 3);
  return out;
}

}  // namespace

void write_state_file(const parallel::Communicator& comm, const std::string& path,
                      const StateHeader& header, const ParticleStore& local,
                      const config::Params& params, const RunProgress* checkpoint,
                      const ParticleStore::VectorColumns* accelerations,
                      const aggregate::AggregateTable* aggregates) {
  silence_hdf5_errors();
  const ParticleStore block = parallel::gather_id_block(comm, local, header.particle_count);
  const std::vector<double> acceleration_rows =
      accelerations ? acceleration_block(comm, local, *accelerations, header.particle_count)
                    : std::vector<double>{};
  const auto first = parallel::id_block(header.particle_count, comm.rank(), comm.size()).first;
  write_hdf5_atomically(comm, path, [&](hid_t file, hid_t xfer) {
    RowWriter out(xfer);
    write_header(file, header);
    write_units(file);
    write_particles(file, block, header.particle_count, first, out);
    if (accelerations) {
      Hdf5Handle g(H5Gopen2(file, "/PartType1", H5P_DEFAULT), H5Gclose);
      out.rows(g.get(), "Accelerations", header.particle_count, 3, first, acceleration_rows);
    }
    write_aggregates(file, aggregates, comm.is_root(), out);
    write_parameters(file, params);
    write_code(file, comm.size());
    if (checkpoint) {
      write_progress(file, *checkpoint, comm.is_root(), out);
      // Checkpoints carry a checksum per dataset, verified when a restart reads them, so that a
      // damaged one is known as such and `--restart auto` can fall back to an older one.
      out.store_checksums(comm, file);
      Hdf5Handle c(H5Gopen2(file, "/Checkpoint", H5P_DEFAULT), H5Gclose);
      write_attribute(c.get(), checksums_attribute, std::string(checksum_algorithm));
      write_attribute(c.get(), attribute_checksum_attribute,
                      restart_attribute_checksum(header.time, header.step, *checkpoint,
                                                 aggregates ? aggregates->next_id : 0));
    }
  });
}

void write_hdf5_atomically(const parallel::Communicator& comm, const std::string& path,
                           const std::function<void(hid_t file, hid_t transfer)>& body) {
  silence_hdf5_errors();
  const std::string temporary = path + ".tmp";
  parallel::collective(comm, [&] {
    try {
      Hdf5Handle fapl(parallel::collective_file_access(comm), H5Pclose);
      Hdf5Handle xfer(parallel::collective_transfer(), H5Pclose);
      Hdf5Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                      H5Fclose);
      if (!file.valid()) throw std::runtime_error("cannot create the file");
      body(file.get(), xfer.get());
      // Closing flushes the data: its failure (disk full) is a failed write.
      if (H5Fclose(file.release()) < 0) throw std::runtime_error("cannot close the file");
    } catch (const std::runtime_error& e) {
      if (comm.is_root()) {
        std::error_code ignored;
        fs::remove(temporary, ignored);
      }
      throw io_error("cannot write '" + path + "': " + e.what());
    }
  });
  comm.barrier();
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) {
      fs::remove(temporary, ec);
      throw io_error("cannot rename '" + temporary + "' to '" + path + "': " + ec.message());
    }
  });
}

StateFile read_state_file(const parallel::Communicator& comm, const std::string& path) {
  silence_hdf5_errors();
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    if (!fs::exists(path)) throw input_error("'" + path + "' does not exist");
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw input_error("'" + path + "' is not a readable HDF5 file (truncated or not HDF5?)");
  });
  StateFile out;
  parallel::collective(comm, [&] {
    try {
      Hdf5Handle fapl(parallel::collective_file_access(comm), H5Pclose);
      Hdf5Handle xfer(parallel::collective_transfer(), H5Pclose);
      Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
      if (!file.valid()) throw std::runtime_error("cannot open it as HDF5 (truncated?)");
      if (!has_link(file.get(), "/PartType1"))
        throw std::runtime_error("missing group '/PartType1'");
      Hdf5Handle g(H5Gopen2(file.get(), "/PartType1", H5P_DEFAULT), H5Gclose);
      const std::uint64_t n = dataset_rows(g.get(), "Coordinates");
      const auto [first, last] = parallel::id_block(n, comm.rank(), comm.size());
      const std::uint64_t rows = last - first;
      ParticleStore& p = out.particles;
      p.resize(rows);
      deinterleave(read_rows<double>(g.get(), "Coordinates", 3, first, rows, xfer.get()),
                   p.position);
      deinterleave(read_rows<double>(g.get(), "Velocities", 3, first, rows, xfer.get()),
                   p.velocity);
      p.mass = read_rows<double>(g.get(), "Masses", 1, first, rows, xfer.get());
      p.radius = read_rows<double>(g.get(), "Radii", 1, first, rows, xfer.get());
      for (const char* name : {"Velocities", "Masses", "Radii"})
        if (dataset_rows(g.get(), name) != n)
          throw std::runtime_error(std::string("dataset '") + name + "' has " +
                                   std::to_string(dataset_rows(g.get(), name)) +
                                   " rows but "
                                   "Coordinates has " +
                                   std::to_string(n));
      if (has_link(g.get(), "Spins"))
        deinterleave(read_rows<double>(g.get(), "Spins", 3, first, rows, xfer.get()), p.spin);
      if (has_link(g.get(), "AggregateIDs"))
        p.aggregate_id =
            read_rows<std::int64_t>(g.get(), "AggregateIDs", 1, first, rows, xfer.get());
      else
        std::fill(p.aggregate_id.begin(), p.aggregate_id.end(), -1);
      out.has_momentum_y = has_link(g.get(), "CanonicalMomentumY");
      if (out.has_momentum_y)
        p.momentum_y = read_rows<double>(g.get(), "CanonicalMomentumY", 1, first, rows, xfer.get());
      for (std::uint64_t i = 0; i < rows; ++i) p.id[i] = first + i;
      for (std::uint64_t i = 0; i < rows; ++i)
        if (!(p.mass[i] > 0) || !(p.radius[i] > 0))
          throw std::runtime_error("particle " + std::to_string(first + i) +
                                   " has a non-positive mass or radius");

      out.header.particle_count = n;
      if (has_link(file.get(), "/Aggregates"))
        out.aggregates = read_aggregates(file.get(), xfer.get());
      if (has_link(file.get(), "/Header")) {
        Hdf5Handle h(H5Gopen2(file.get(), "/Header", H5P_DEFAULT), H5Gclose);
        if (H5Aexists(h.get(), "Time") > 0)
          out.header.time = read_attribute_double(h.get(), "Time");
        if (H5Aexists(h.get(), "Step") > 0) out.header.step = read_attribute_int(h.get(), "Step");
        // The patch, when the file says (snapshots do; initial conditions need not).
        if (H5Aexists(h.get(), "OrbitalFrequency") > 0)
          out.header.omega = read_attribute_double(h.get(), "OrbitalFrequency");
        if (H5Aexists(h.get(), "PatchSize") > 0) {
          const auto size = read_attribute_doubles(h.get(), "PatchSize");
          if (size.size() >= 2) {
            out.header.lx = size[0];
            out.header.ly = size[1];
          }
        }
      }
      if (has_link(file.get(), "/Checkpoint")) {
        Hdf5Handle c(H5Gopen2(file.get(), "/Checkpoint", H5P_DEFAULT), H5Gclose);
        RunProgress r = read_schedule(c.get());
        if (H5Aexists(c.get(), "domain_ranks") > 0) {
          const std::uint64_t cuts = dataset_rows(c.get(), "DomainCuts");
          r.domain_rows = read_rows<double>(
              c.get(), "DomainCuts", parallel::OrbDecomposition::row_width, 0, cuts, xfer.get());
        }
        out.progress = r;
      }
      if (has_link(file.get(), "/RunParameters")) {
        Hdf5Handle rp(H5Gopen2(file.get(), "/RunParameters", H5P_DEFAULT), H5Gclose);
        if (H5Aexists(rp.get(), "parameter_file") > 0)
          out.parameter_text = read_attribute_string(rp.get(), "parameter_file");
      }
    } catch (const std::runtime_error& e) {
      throw input_error("'" + path + "': " + e.what());
    }
  });
  return out;
}

namespace {

// Every dataset of the file, by path, sorted (the same list on every rank).
std::vector<std::string> dataset_paths(hid_t file) {
  struct Visit {
    hid_t file;
    std::vector<std::string> paths;
  } visit{file, {}};
  H5Lvisit(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        auto& v = *static_cast<Visit*>(data);
        Hdf5Handle object(H5Oopen(v.file, name, H5P_DEFAULT), H5Oclose);
        if (object.valid() && H5Iget_type(object.get()) == H5I_DATASET)
          v.paths.push_back(std::string("/") + name);
        return 0;
      },
      &visit);
  std::sort(visit.paths.begin(), visit.paths.end());
  return visit.paths;
}

Error damaged(const std::string& path, const std::string& why) {
  return io_error("checkpoint '" + path + "' is damaged: " + why);
}

}  // namespace

bool verify_checkpoint(const parallel::Communicator& comm, const std::string& path) {
  silence_hdf5_errors();
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    if (!fs::exists(path)) throw input_error("checkpoint '" + path + "' does not exist");
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw damaged(path, "it is not an HDF5 file (no HDF5 signature: truncated or overwritten)");
  });
  bool has_checksums = false;
  std::vector<std::string> paths;
  std::vector<std::uint64_t> parts, stored;
  parallel::collective(comm, [&] {
    try {
      Hdf5Handle fapl(parallel::collective_file_access(comm), H5Pclose);
      Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
      if (!file.valid())
        throw std::runtime_error("HDF5 cannot open it (" + hdf5_error_detail() + ")");
      if (!has_link(file.get(), "/Checkpoint") ||
          !has_link(file.get(), "/PartType1/CanonicalMomentumY"))
        throw input_error("'" + path +
                          "' is not a checkpoint (no /Checkpoint group); use it as initial.file "
                          "instead");
      Hdf5Handle c(H5Gopen2(file.get(), "/Checkpoint", H5P_DEFAULT), H5Gclose);
      has_checksums = H5Aexists(c.get(), checksums_attribute) > 0;
      if (has_checksums) {
        Hdf5Handle h(H5Gopen2(file.get(), "/Header", H5P_DEFAULT), H5Gclose);
        Hdf5Handle a(H5Gopen2(file.get(), "/Aggregates", H5P_DEFAULT), H5Gclose);
        if (!h.valid() || !a.valid()) throw std::runtime_error("no /Header or /Aggregates group");
        const RunProgress r = read_schedule(c.get());
        if (restart_attribute_checksum(read_attribute_double(h.get(), "Time"),
                                       read_attribute_int(h.get(), "Step"), r,
                                       read_attribute_int(a.get(), "NextID")) !=
            read_attribute_uint(c.get(), attribute_checksum_attribute))
          throw std::runtime_error(
              "the attributes a restart continues from (/Header Time and Step, /Checkpoint's "
              "schedule, /Aggregates NextID) do not match their checksum");
      }
      // Every dataset is read whole (each rank its block of rows), so a truncated one shows even
      // in a file written before checksums existed.
      paths = dataset_paths(file.get());
      for (const std::string& name : paths) {
        Hdf5Handle set(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
        if (!set.valid()) throw std::runtime_error("cannot open dataset '" + name + "'");
        if (has_checksums) {
          if (H5Aexists(set.get(), checksum_attribute) <= 0)
            throw std::runtime_error("dataset '" + name + "' has no checksum");
          stored.push_back(read_attribute_uint(set.get(), checksum_attribute));
        }
        Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
        hsize_t dims[2] = {0, 0};
        if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 1)
          throw std::runtime_error("dataset '" + name + "' has no rows");
        const auto [first, last] = parallel::id_block(dims[0], comm.rank(), comm.size());
        parts.push_back(partial_checksum_of_rows(set.get(), name, first, last - first));
      }
    } catch (const Error&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw damaged(path, e.what());
    }
  });
  const std::vector<std::uint64_t> all = comm.all_gather(parts);
  parallel::collective(comm, [&] {
    if (!has_checksums) return;
    for (std::size_t k = 0; k < paths.size(); ++k) {
      std::uint64_t sum = 0;
      for (std::size_t r = 0; r < static_cast<std::size_t>(comm.size()); ++r)
        sum += all[r * paths.size() + k];
      if (sum != stored[k])
        throw damaged(path, "dataset '" + paths[k] +
                                "' does not match its checksum (its values changed after it was "
                                "written)");
    }
  });
  return has_checksums;
}

StateFile read_checkpoint(const parallel::Communicator& comm, const std::string& path) {
  const bool verified = verify_checkpoint(comm, path);
  StateFile f = read_state_file(comm, path);
  f.checksums_verified = verified;
  return f;
}

StateHeader read_header(const std::string& path) {
  silence_hdf5_errors();
  StateHeader h;
  try {
    Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw std::runtime_error("not a readable HDF5 file");
    Hdf5Handle g(H5Gopen2(file.get(), "/Header", H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw std::runtime_error("missing group '/Header'");
    h.time = read_attribute_double(g.get(), "Time");
    h.step = read_attribute_int(g.get(), "Step");
    h.omega = read_attribute_double(g.get(), "OrbitalFrequency");
    const auto size = read_attribute_doubles(g.get(), "PatchSize");
    if (size.size() >= 2) {
      h.lx = size[0];
      h.ly = size[1];
    }
    Hdf5Handle p(H5Gopen2(file.get(), "/PartType1", H5P_DEFAULT), H5Gclose);
    h.particle_count = p.valid() ? dataset_rows(p.get(), "Coordinates") : 0;
  } catch (const std::runtime_error& e) {
    throw input_error("'" + path + "': " + e.what());
  }
  return h;
}

}  // namespace ringpatch::io
