#include "distributed/communicator.h"

#include "common/error.h"

#include <limits>
#include <numeric>
#include <string>

namespace evomesh::distributed {

namespace {

int checked_count(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw RequestError("a message of " + std::to_string(bytes) + " bytes between ranks exceeds MPI's 2 GiB count: use more ranks");
  return static_cast<int>(bytes);
}

void check(int status, const char* what) {
  if (status != MPI_SUCCESS) throw InternalError(std::string("MPI: ") + what + " failed");
}

}  // namespace

Communicator::Communicator(MPI_Comm comm) : comm_(comm) {
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

std::vector<std::vector<char>> Communicator::exchange(const std::vector<std::vector<char>>& send) const {
  EVOMESH_ASSERT(static_cast<int>(send.size()) == size_);
  std::vector<int> send_counts(static_cast<std::size_t>(size_)), recv_counts(static_cast<std::size_t>(size_));
  std::vector<int> send_offsets(static_cast<std::size_t>(size_), 0), recv_offsets(static_cast<std::size_t>(size_), 0);
  std::size_t total_send = 0;
  for (int r = 0; r < size_; ++r) {
    send_counts[static_cast<std::size_t>(r)] = checked_count(send[static_cast<std::size_t>(r)].size());
    send_offsets[static_cast<std::size_t>(r)] = checked_count(total_send);
    total_send += send[static_cast<std::size_t>(r)].size();
  }
  checked_count(total_send);
  bytes_sent_ += static_cast<std::int64_t>(total_send - send[static_cast<std::size_t>(rank_)].size());
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
  std::size_t total_recv = 0;
  for (int r = 0; r < size_; ++r) {
    recv_offsets[static_cast<std::size_t>(r)] = checked_count(total_recv);
    total_recv += static_cast<std::size_t>(recv_counts[static_cast<std::size_t>(r)]);
  }
  checked_count(total_recv);
  std::vector<char> out(total_send), in(total_recv);
  for (int r = 0; r < size_; ++r)
    std::copy(send[static_cast<std::size_t>(r)].begin(), send[static_cast<std::size_t>(r)].end(), out.begin() + send_offsets[static_cast<std::size_t>(r)]);
  check(MPI_Alltoallv(out.data(), send_counts.data(), send_offsets.data(), MPI_BYTE, in.data(), recv_counts.data(), recv_offsets.data(), MPI_BYTE, comm_),
        "MPI_Alltoallv");
  std::vector<std::vector<char>> received(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const auto begin = in.begin() + recv_offsets[static_cast<std::size_t>(r)];
    received[static_cast<std::size_t>(r)].assign(begin, begin + recv_counts[static_cast<std::size_t>(r)]);
  }
  return received;
}

std::vector<std::vector<char>> Communicator::gather(const std::vector<char>& send, int root) const {
  const int count = checked_count(send.size());
  if (rank_ != root) bytes_sent_ += count;
  std::vector<int> counts(static_cast<std::size_t>(size_), 0), offsets(static_cast<std::size_t>(size_), 0);
  check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm_), "MPI_Gather");
  std::size_t total = 0;
  if (rank_ == root)
    for (int r = 0; r < size_; ++r) {
      offsets[static_cast<std::size_t>(r)] = checked_count(total);
      total += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]);
    }
  checked_count(total);
  std::vector<char> in(total);
  check(MPI_Gatherv(send.data(), count, MPI_BYTE, in.data(), counts.data(), offsets.data(), MPI_BYTE, root, comm_), "MPI_Gatherv");
  std::vector<std::vector<char>> received;
  if (rank_ != root) return received;
  received.resize(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const auto begin = in.begin() + offsets[static_cast<std::size_t>(r)];
    received[static_cast<std::size_t>(r)].assign(begin, begin + counts[static_cast<std::size_t>(r)]);
  }
  return received;
}

std::vector<char> Communicator::scatter(const std::vector<std::vector<char>>& send, int root) const {
  std::vector<int> counts(static_cast<std::size_t>(size_), 0), offsets(static_cast<std::size_t>(size_), 0);
  std::vector<char> out;
  if (rank_ == root) {
    EVOMESH_ASSERT(static_cast<int>(send.size()) == size_);
    std::size_t total = 0;
    for (int r = 0; r < size_; ++r) {
      counts[static_cast<std::size_t>(r)] = checked_count(send[static_cast<std::size_t>(r)].size());
      offsets[static_cast<std::size_t>(r)] = checked_count(total);
      total += send[static_cast<std::size_t>(r)].size();
    }
    checked_count(total);
    bytes_sent_ += static_cast<std::int64_t>(total - send[static_cast<std::size_t>(rank_)].size());
    out.reserve(total);
    for (const auto& s : send) out.insert(out.end(), s.begin(), s.end());
  }
  int count = 0;
  check(MPI_Scatter(counts.data(), 1, MPI_INT, &count, 1, MPI_INT, root, comm_), "MPI_Scatter");
  std::vector<char> in(static_cast<std::size_t>(count));
  check(MPI_Scatterv(out.data(), counts.data(), offsets.data(), MPI_BYTE, in.data(), count, MPI_BYTE, root, comm_), "MPI_Scatterv");
  return in;
}

void Communicator::broadcast(std::vector<char>& bytes, int root) const {
  std::int64_t n = static_cast<std::int64_t>(bytes.size());
  check(MPI_Bcast(&n, 1, MPI_INT64_T, root, comm_), "MPI_Bcast");
  bytes.resize(static_cast<std::size_t>(n));
  if (rank_ == root) bytes_sent_ += n * (size_ - 1);
  check(MPI_Bcast(bytes.data(), checked_count(bytes.size()), MPI_BYTE, root, comm_), "MPI_Bcast");
}

std::int64_t Communicator::sum(std::int64_t value) const {
  std::int64_t out = 0;
  check(MPI_Allreduce(&value, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "MPI_Allreduce");
  return out;
}

std::vector<double> Communicator::sum(const std::vector<double>& values) const {
  std::vector<double> out(values.size());
  check(MPI_Allreduce(values.data(), out.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
  return out;
}

std::int64_t Communicator::max(std::int64_t value) const {
  std::int64_t out = 0;
  check(MPI_Allreduce(&value, &out, 1, MPI_INT64_T, MPI_MAX, comm_), "MPI_Allreduce");
  return out;
}

std::int64_t Communicator::exclusive_prefix_sum(std::int64_t value) const {
  std::int64_t out = 0;
  check(MPI_Exscan(&value, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "MPI_Exscan");
  return rank_ == 0 ? 0 : out;  // (MPI leaves rank 0's result undefined)
}

std::vector<std::int64_t> Communicator::all_gather(std::int64_t value) const {
  std::vector<std::int64_t> out(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&value, 1, MPI_INT64_T, out.data(), 1, MPI_INT64_T, comm_), "MPI_Allgather");
  return out;
}

std::vector<std::vector<char>> Communicator::all_gather(const std::vector<char>& send) const {
  const int count = checked_count(send.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_), 0);
  check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "MPI_Allgather");
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[static_cast<std::size_t>(r)] = checked_count(total);
    total += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]);
  }
  checked_count(total);
  bytes_sent_ += static_cast<std::int64_t>(send.size()) * (size_ - 1);
  std::vector<char> in(total);
  check(MPI_Allgatherv(send.data(), count, MPI_BYTE, in.data(), counts.data(), offsets.data(), MPI_BYTE, comm_), "MPI_Allgatherv");
  std::vector<std::vector<char>> out(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const auto begin = in.begin() + offsets[static_cast<std::size_t>(r)];
    out[static_cast<std::size_t>(r)].assign(begin, begin + counts[static_cast<std::size_t>(r)]);
  }
  return out;
}

void Communicator::neighbour_exchange(const std::vector<int>& ranks, const std::vector<std::vector<double>>& send,
                                      std::vector<std::vector<double>>& receive) const {
  EVOMESH_ASSERT(send.size() == ranks.size() && receive.size() == ranks.size());
  std::vector<MPI_Request> requests(2 * ranks.size());
  constexpr int kTag = 7;
  for (std::size_t i = 0; i < ranks.size(); ++i)
    check(MPI_Irecv(receive[i].data(), checked_count(receive[i].size()), MPI_DOUBLE, ranks[i], kTag, comm_, &requests[i]), "MPI_Irecv");
  for (std::size_t i = 0; i < ranks.size(); ++i) {
    bytes_sent_ += static_cast<std::int64_t>(send[i].size() * sizeof(double));
    check(MPI_Isend(send[i].data(), checked_count(send[i].size()), MPI_DOUBLE, ranks[i], kTag, comm_, &requests[ranks.size() + i]), "MPI_Isend");
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
}

double Communicator::max_real(double value) const {
  double out = 0.0;
  check(MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  return out;
}

double Communicator::sum_real(double value) const {
  double out = 0.0;
  check(MPI_Reduce(&value, &out, 1, MPI_DOUBLE, MPI_SUM, 0, comm_), "MPI_Reduce");
  check(MPI_Bcast(&out, 1, MPI_DOUBLE, 0, comm_), "MPI_Bcast");
  return out;
}

double Communicator::min_real(double value) const {
  double out = 0.0;
  check(MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MIN, comm_), "MPI_Allreduce");
  return out;
}

void Communicator::barrier() const { check(MPI_Barrier(comm_), "MPI_Barrier"); }

bool mpi_running() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized && !finalized;
}

}  // namespace evomesh::distributed
