// src/parallel/communicator.cpp — MPI calls behind Communicator.
#include "ringpatch/parallel/communicator.hpp"

#include <mpi.h>

#include <limits>

#include "ringpatch/core/error.hpp"

namespace ringpatch::parallel {
namespace {

MPI_Comm comm_of(const Communicator& c) {
  MPI_Comm comm;
  std::memcpy(&comm, c.native(), sizeof comm);
  return comm;
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw internal_error(std::string("MPI call failed: ") + what);
}

}  // namespace

static_assert(sizeof(MPI_Comm) <= sizeof(std::intptr_t));

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // Errors are reported by return code so we can turn them into messages.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

Communicator Communicator::world() {
  Communicator c;
  MPI_Comm comm = MPI_COMM_WORLD;
  std::memcpy(&c.handle_, &comm, sizeof comm);
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  return c;
}

Communicator Communicator::self() {
  Communicator c;
  MPI_Comm comm = MPI_COMM_SELF;
  std::memcpy(&c.handle_, &comm, sizeof comm);
  c.rank_ = 0;
  c.size_ = 1;
  return c;
}

// One all-reduce of a single value; a single rank skips MPI entirely.
template <class T>
T all_reduce(const Communicator& c, T v, MPI_Datatype type, MPI_Op op, const char* what) {
  T r = v;
  if (c.size() > 1) check(MPI_Allreduce(&v, &r, 1, type, op, comm_of(c)), what);
  return r;
}

double Communicator::sum(double v) const {
  return all_reduce(*this, v, MPI_DOUBLE, MPI_SUM, "sum");
}
std::uint64_t Communicator::sum(std::uint64_t v) const {
  return all_reduce(*this, v, MPI_UINT64_T, MPI_SUM, "sum");
}
double Communicator::max(double v) const {
  return all_reduce(*this, v, MPI_DOUBLE, MPI_MAX, "max");
}
double Communicator::min(double v) const {
  return all_reduce(*this, v, MPI_DOUBLE, MPI_MIN, "min");
}
std::int64_t Communicator::max(std::int64_t v) const {
  return all_reduce(*this, v, MPI_INT64_T, MPI_MAX, "max");
}
bool Communicator::any(bool v) const {
  return all_reduce(*this, v ? 1 : 0, MPI_INT, MPI_LOR, "any") != 0;
}
void Communicator::sum_in_place(std::vector<double>& values) const {
  if (size_ > 1 && !values.empty())
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE,
                        MPI_SUM, comm_of(*this)),
          "sum_in_place");
}
std::vector<std::uint64_t> Communicator::all_gather(std::uint64_t v) const {
  std::vector<std::uint64_t> out(static_cast<std::size_t>(size_), v);
  if (size_ > 1)
    check(MPI_Allgather(&v, 1, MPI_UINT64_T, out.data(), 1, MPI_UINT64_T, comm_of(*this)),
          "all_gather");
  return out;
}

void Communicator::broadcast(std::string& s, int root) const {
  if (size_ == 1) return;
  std::uint64_t n = s.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm_of(*this)), "broadcast");
  s.resize(n);
  if (n)
    check(MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, comm_of(*this)), "broadcast");
}

void Communicator::barrier() const {
  if (size_ > 1) check(MPI_Barrier(comm_of(*this)), "barrier");
}

void Communicator::abort(int exit_code) const {
  MPI_Abort(comm_of(*this), exit_code);
  std::abort();
}

std::vector<std::byte> Communicator::exchange_bytes(const std::vector<std::size_t>& bytes,
                                                    const std::vector<const void*>& data) const {
  const auto p = static_cast<std::size_t>(size_);
  if (bytes.size() != p) throw internal_error("exchange: one outgoing buffer per rank expected");
  std::vector<int> send_counts(p), recv_counts(p), send_displs(p), recv_displs(p);
  for (std::size_t r = 0; r < p; ++r) {
    if (bytes[r] > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw internal_error("exchange: message over 2 GiB");
    send_counts[r] = static_cast<int>(bytes[r]);
  }
  std::vector<std::byte> packed;
  std::size_t total = 0;
  for (std::size_t r = 0; r < p; ++r) {
    send_displs[r] = static_cast<int>(total);
    total += bytes[r];
  }
  packed.resize(total);
  for (std::size_t r = 0; r < p; ++r)
    if (bytes[r]) std::memcpy(packed.data() + send_displs[r], data[r], bytes[r]);
  if (size_ == 1) return packed;

  MPI_Comm comm = comm_of(*this);
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm),
        "exchange counts");
  std::size_t received = 0;
  for (std::size_t r = 0; r < p; ++r) {
    recv_displs[r] = static_cast<int>(received);
    received += static_cast<std::size_t>(recv_counts[r]);
  }
  std::vector<std::byte> in(received);
  check(MPI_Alltoallv(packed.data(), send_counts.data(), send_displs.data(), MPI_BYTE, in.data(),
                      recv_counts.data(), recv_displs.data(), MPI_BYTE, comm),
        "exchange");
  return in;
}

void collective(const Communicator& comm, const std::function<void()>& action) {
  int code = 0;
  std::string message;
  try {
    action();
  } catch (const Error& e) {
    code = static_cast<int>(e.code());
    message = e.what();
  }
  if (comm.size() == 1) {
    if (code) throw Error(static_cast<ExitCode>(code), message);
    return;
  }
  // Lowest failing rank speaks for all.
  const double failing = comm.min(code ? static_cast<double>(comm.rank()) : 1e300);
  if (failing == 1e300) return;
  const int root = static_cast<int>(failing);
  std::string payload = std::to_string(code) + "\n" + message;
  comm.broadcast(payload, root);
  const auto newline = payload.find('\n');
  throw Error(static_cast<ExitCode>(std::stoi(payload.substr(0, newline))),
              payload.substr(newline + 1));
}

}  // namespace ringpatch::parallel
