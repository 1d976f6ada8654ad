// ringpatch/parallel/communicator.hpp — the only door to MPI. Physics and I/O code talk to other
// ranks through this class with plain, trivially copyable data; no other folder includes mpi.h
// (parallel HDF5 gets its MPI handle through parallel/hdf5_access.hpp). With one rank every call
// is a cheap local operation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace ringpatch::parallel {

// MPI_Init / MPI_Finalize for the lifetime of the program.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

class Communicator {
 public:
  static Communicator world();
  // This rank alone (MPI_COMM_SELF): for work every rank repeats on data all ranks hold.
  static Communicator self();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }

  double sum(double v) const;
  std::uint64_t sum(std::uint64_t v) const;
  double max(double v) const;
  double min(double v) const;
  std::int64_t max(std::int64_t v) const;
  bool any(bool v) const;
  // Element-wise sum over ranks, in place.
  void sum_in_place(std::vector<double>& values) const;
  std::vector<std::uint64_t> all_gather(std::uint64_t v) const;

  void broadcast(std::string& s, int root = 0) const;
  void barrier() const;
  // Aborts every rank (for errors only one rank knows about mid-collective).
  [[noreturn]] void abort(int exit_code) const;

  // All-to-all personalised exchange: outgoing[r] goes to rank r; returns everything received,
  // ordered by source rank.
  template <class T>
  std::vector<T> exchange(const std::vector<std::vector<T>>& outgoing) const {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<std::size_t> bytes(outgoing.size());
    std::vector<const void*> data(outgoing.size());
    for (std::size_t r = 0; r < outgoing.size(); ++r) {
      bytes[r] = outgoing[r].size() * sizeof(T);
      data[r] = outgoing[r].data();
    }
    const std::vector<std::byte> in = exchange_bytes(bytes, data);
    std::vector<T> received(in.size() / sizeof(T));
    if (!in.empty()) std::memcpy(received.data(), in.data(), in.size());
    return received;
  }

  // Every rank's `mine`, concatenated in rank order, on every rank.
  template <class T>
  std::vector<T> all_gather(const std::vector<T>& mine) const {
    return exchange(std::vector<std::vector<T>>(static_cast<std::size_t>(size_), mine));
  }
  // Every rank's `mine`, concatenated in rank order, on the root only (empty elsewhere).
  template <class T>
  std::vector<T> gather_to_root(const std::vector<T>& mine) const {
    std::vector<std::vector<T>> outgoing(static_cast<std::size_t>(size_));
    outgoing[0] = mine;
    return exchange(outgoing);
  }

  // Opaque MPI_Comm, for parallel/ only.
  const void* native() const { return &handle_; }

 private:
  Communicator() = default;
  std::vector<std::byte> exchange_bytes(const std::vector<std::size_t>& bytes,
                                        const std::vector<const void*>& data) const;
  int rank_ = 0;
  int size_ = 1;
  std::intptr_t handle_ = 0;  // MPI_Comm stored opaquely (an int or a pointer, by MPI flavour)
};

// Runs `action` on every rank; if it throws ringpatch::Error on any rank, every rank throws the
// same Error (code and message of the lowest failing rank). Keeps ranks from hanging in a later
// collective when only some of them failed.
void collective(const Communicator& comm, const std::function<void()>& action);

}  // namespace ringpatch::parallel
