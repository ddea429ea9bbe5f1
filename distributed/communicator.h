// The few collective operations the distributed layer needs, over MPI (Debian's OpenMPI): byte
// buffers exchanged all to all, gathered to and scattered from a root, broadcast, and reductions of
// one integer. Nothing here knows a mesh; distributed/bytes.h packs what travels.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace evomesh::distributed {

class Communicator {
public:
  explicit Communicator(MPI_Comm comm = MPI_COMM_WORLD);
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm handle() const { return comm_; }

  /// send[d] goes to rank d (send has size() buffers); returns the buffers received, by source.
  std::vector<std::vector<char>> exchange(const std::vector<std::vector<char>>& send) const;
  /// Every rank's buffer at the root, by source (empty elsewhere).
  std::vector<std::vector<char>> gather(const std::vector<char>& send, int root = 0) const;
  /// The root's send[r] to rank r (send is read at the root only).
  std::vector<char> scatter(const std::vector<std::vector<char>>& send, int root = 0) const;
  /// The root's bytes on every rank.
  void broadcast(std::vector<char>& bytes, int root = 0) const;
  /// Every rank's buffer on every rank, by source.
  std::vector<std::vector<char>> all_gather(const std::vector<char>& send) const;
  /// Point to point with a few neighbours (the halo of a distributed scheme): send[i] goes to
  /// ranks[i], receive[i] (sized by the caller: both sides know the counts) comes from it. Every
  /// neighbour must call it with this rank in its list.
  void neighbour_exchange(const std::vector<int>& ranks, const std::vector<std::vector<double>>& send,
                          std::vector<std::vector<double>>& receive) const;
  double max_real(double value) const;  // (named apart: an int would be ambiguous)
  double min_real(double value) const;
  /// The sum over the ranks, added at rank 0 and broadcast: the same bits on every rank.
  double sum_real(double value) const;
  std::int64_t sum(std::int64_t value) const;
  std::int64_t max(std::int64_t value) const;
  /// Element-wise sums over the ranks (the same vector length on every rank).
  std::vector<double> sum(const std::vector<double>& values) const;
  /// The sum of the values of the ranks below this one (0 on rank 0).
  std::int64_t exclusive_prefix_sum(std::int64_t value) const;
  /// Every rank's value, by rank.
  std::vector<std::int64_t> all_gather(std::int64_t value) const;
  void barrier() const;
  /// The bytes this rank has sent through this communicator (exchange, gather, scatter from the
  /// root, broadcast from the root), for the reports' communication volumes.
  std::int64_t bytes_sent() const { return bytes_sent_; }

private:
  MPI_Comm comm_;
  mutable std::int64_t bytes_sent_ = 0;
  int rank_ = 0, size_ = 1;
};

/// MPI is started by the command only under mpirun with more than one rank (apps/main.cpp): true
/// when it is initialised and not finalised.
bool mpi_running();

}  // namespace evomesh::distributed
