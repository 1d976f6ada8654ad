// tests/unit/test_checkpoint_files.cpp — dataset checksums of checkpoints: known answers from an
// independent (Python) implementation of the hash, detection of changed values, and the same
// checksum from 1, 2 or 3 ranks writing the same data; verify_checkpoint on a changed dataset and
// on a changed restart attribute.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/io/hdf5_handle.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/parallel/migration.hpp"

namespace {

using namespace ringpatch;
using parallel::Communicator;

// Values computed in Python with integers of any size:
// sum(m(bits ^ m(index + 0x9e3779b97f4a7c15))) mod 2^64, m = the SplitMix64 finalizer.
TEST(CheckpointChecksum, MatchesAnIndependentImplementation) {
  EXPECT_EQ(io::element_hash(0, 0), 0x48218226ff3cd4bfULL);
  const std::vector<double> values{1.5, -2.25, 0.0, 1e300, 3.0};
  EXPECT_EQ(io::partial_checksum(values.data(), values.size(), 0), 0x050b77c030ac39f1ULL);
  EXPECT_EQ(io::partial_checksum(values.data(), values.size(), 7), 0x4e0e220e8693a0daULL);
  const std::vector<std::uint64_t> ints{0, 1, ~std::uint64_t{0}};
  EXPECT_EQ(io::partial_checksum(ints.data(), ints.size(), 0), 0xb544c68931d46e99ULL);
}

TEST(CheckpointChecksum, EverySingleChangedBitAndSwapIsDetected) {
  std::vector<double> values(64);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.1 * static_cast<double>(i) - 3.0;
  const std::uint64_t whole = io::partial_checksum(values.data(), values.size(), 0);
  for (std::size_t i = 0; i < values.size(); ++i)
    for (int bit = 0; bit < 64; ++bit) {
      std::vector<double> changed = values;
      std::uint64_t bits;
      std::memcpy(&bits, &changed[i], sizeof bits);
      bits ^= std::uint64_t{1} << bit;
      std::memcpy(&changed[i], &bits, sizeof bits);
      ASSERT_NE(io::partial_checksum(changed.data(), changed.size(), 0), whole)
          << "element " << i << " bit " << bit;
    }
  std::vector<double> swapped = values;
  std::swap(swapped[3], swapped[40]);
  EXPECT_NE(io::partial_checksum(swapped.data(), swapped.size(), 0), whole);
  // Parts of any split add up to the whole (what lets every rank sum its own rows).
  for (std::size_t cut : {std::size_t{0}, std::size_t{1}, std::size_t{33}, values.size()})
    EXPECT_EQ(io::partial_checksum(values.data(), cut, 0) +
                  io::partial_checksum(values.data() + cut, values.size() - cut, cut),
              whole);
}

// A checkpoint of n particles with values fixed by their id, this rank holding the ids r, r + P,
// r + 2P, ... (not its file block, so the writer's redistribution is exercised too).
ParticleStore particles_of_rank(const Communicator& comm, std::uint64_t n) {
  ParticleStore p;
  for (std::uint64_t id = static_cast<std::uint64_t>(comm.rank()); id < n;
       id += static_cast<std::uint64_t>(comm.size())) {
    const double x = static_cast<double>(id);
    ParticleRecord r{id, -1, 1.0 + x, 0.5, {x, -2 * x, 0.25 * x}, {0.1, x, -x}, {0, 0, x}, 3 * x};
    p.append(r);
  }
  return p;
}

std::string shared_path(const Communicator& comm, const std::string& stem) {
  std::string path =
      (std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + ".h5"))
          .string();
  comm.broadcast(path);
  return path;
}

TEST(CheckpointChecksum, TheSameOnAnyRankCountAndVerifiedOnRead) {
  const Communicator comm = Communicator::world();
  constexpr std::uint64_t n = 1001;
  const std::string path = shared_path(comm, "ringpatch_checksum_test");
  const config::Params params = config::Params::parse("", "test");
  io::StateHeader header{1.0, 10, n, 1e-4, 60.0, 150.0, std::nullopt};
  io::RunProgress progress;
  progress.domain_rows = std::vector<double>(5, 0.0);
  progress.domain_ranks = comm.size();
  io::write_state_file(comm, path, header, particles_of_rank(comm, n), params, &progress);

  // The expected checksum of Coordinates, from the whole array in id order on one process.
  std::vector<double> coordinates;
  for (std::uint64_t id = 0; id < n; ++id) {
    const double x = static_cast<double>(id);
    coordinates.insert(coordinates.end(), {x, -2 * x, 0.25 * x});
  }
  const std::uint64_t expected = io::partial_checksum(coordinates.data(), coordinates.size(), 0);
  if (comm.is_root()) {
    io::Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    io::Hdf5Handle set(H5Dopen2(file.get(), "/PartType1/Coordinates", H5P_DEFAULT), H5Dclose);
    EXPECT_EQ(io::read_attribute_uint(set.get(), "Checksum"), expected);
  }
  EXPECT_TRUE(io::verify_checkpoint(comm, path));
  const io::StateFile f = io::read_checkpoint(comm, path);
  EXPECT_TRUE(f.checksums_verified);

  // One value changed behind the writer's back: the file is damaged, named with its dataset.
  if (comm.is_root()) {
    io::Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    io::Hdf5Handle set(H5Dopen2(file.get(), "/PartType1/Velocities", H5P_DEFAULT), H5Dclose);
    io::Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
    const hsize_t start[2] = {500, 1}, count[2] = {1, 1};
    H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    io::Hdf5Handle memory(H5Screate_simple(2, count, nullptr), H5Sclose);
    const double changed = 500.0000000000001;
    ASSERT_GE(
        H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, memory.get(), space.get(), H5P_DEFAULT, &changed),
        0);
  }
  comm.barrier();
  try {
    io::read_checkpoint(comm, path);
    ADD_FAILURE() << "a changed value was not detected";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::io);
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("'/PartType1/Velocities' does not match its checksum"),
              std::string::npos)
        << message;
  }
  comm.barrier();
  if (comm.is_root()) std::filesystem::remove(path);
}

TEST(CheckpointChecksum, AChangedRestartAttributeIsDetected) {
  const Communicator comm = Communicator::world();
  const std::string path = shared_path(comm, "ringpatch_attribute_checksum_test");
  io::StateHeader header{1.0, 10, 5, 1e-4, 60.0, 150.0, std::nullopt};
  io::RunProgress progress;
  progress.domain_ranks = comm.size();
  io::write_state_file(comm, path, header, particles_of_rank(comm, 5),
                       config::Params::parse("", "test"), &progress);
  EXPECT_TRUE(io::verify_checkpoint(comm, path));
  if (comm.is_root()) {
    io::Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    io::Hdf5Handle h(H5Gopen2(file.get(), "/Header", H5P_DEFAULT), H5Gclose);
    io::write_attribute(h.get(), "Time", 1.0000000000000002);
  }
  comm.barrier();
  try {
    io::verify_checkpoint(comm, path);
    ADD_FAILURE() << "a changed /Header Time was not detected";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::io);
    EXPECT_NE(std::string(e.what()).find("/Header Time and Step"), std::string::npos) << e.what();
  }
  comm.barrier();
  if (comm.is_root()) std::filesystem::remove(path);
}

}  // namespace
