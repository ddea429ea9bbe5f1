// The exchange of a distributed movement stage over MPI (common/motion_exchange.h): the halo of a
// part is its shared vertices, the ones on its interface to other parts; each neighbour rank and
// this one list the vertices they share in the order of their global ids, so one message per
// neighbour and per call carries them, point to point (Communicator::neighbour_exchange).
//
// A shared vertex's values are combined over its holders in the order of their ranks, so every
// holder computes the same sum with the same roundings: the copies of a vertex moved by the
// distributed Jacobi scheme agree bit for bit (migration checks it).
//
// Which ranks share a vertex is found once per exchange by a rendezvous: every holder sends the
// vertex's global id to its home rank (the id modulo the number of ranks), which answers each
// holder with the others (two all-to-all exchanges whose messages are the size of a rank's own
// interface, a few percent of its vertices: distributed_adaptation's interface share, whatever
// the number of ranks; it was an all-gather of every rank's shared ids, P times that).
#pragma once

#include "common/motion_exchange.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace evomesh::distributed {

class Communicator;

class InterfaceExchange : public MotionExchange {
public:
  /// This part's shared vertices: their global ids and their stable ids in the part's mesh (one
  /// each, in any order). Collective.
  InterfaceExchange(const std::vector<std::int64_t>& global_ids, const std::vector<std::int64_t>& stable_ids, int interface_tag,
                    const Communicator& comm);

  /// The exchange of a part's mesh as a first round of distributed adaptation hands it over
  /// (distributed_adaptation.h's FirstRound: global ids and interface flags by stable id).
  static InterfaceExchange of_part(const std::vector<std::int64_t>& global_ids, const std::vector<char>& on_interface, int interface_tag,
                                   const Communicator& comm);

  int interface_tag() const override { return interface_tag_; }
  void bind(const std::vector<std::int64_t>& vertex_ids) override;
  void sum_shared(double* values, std::size_t n_slots, int stride) override;
  void max_shared(double* values, std::size_t n_slots, int stride) override;
  double max(double value) override;
  double min(double value) override;
  double sum(double value) override;
  double key_of(std::size_t slot) const override;
  std::int64_t slot_of(double key) const override;
  void ask_other_parts(const std::vector<double>& queries, int query_stride, int answer_stride,
                       const std::function<bool(const double* question, double* out)>& answer, std::vector<double>& answers) override;

  /// The ranks this part shares vertices with, ascending.
  const std::vector<int>& neighbours() const { return ranks_; }
  std::size_t n_shared() const { return stable_.size(); }

private:
  template <class Combine>
  void combine(double* values, std::size_t n_slots, int stride, double start, Combine op);

  const Communicator& comm_;
  int interface_tag_;
  std::vector<std::int64_t> gids_;           // per shared vertex i: its global id, ascending
  std::vector<std::int64_t> stable_;         // per shared vertex i (by global id): its stable id
  std::vector<std::int64_t> slot_;           // per shared vertex: its slot after bind, -1 if absent
  std::vector<int> ranks_;                   // the neighbours, ascending
  std::vector<std::vector<std::size_t>> lists_;  // per neighbour: the shared vertices i it holds, by global id
  std::vector<std::vector<double>> send_, receive_;
  std::vector<double> combined_;
  std::unordered_map<std::int64_t, std::int64_t> gid_to_slot_, slot_to_gid_;  // after bind
};

}  // namespace evomesh::distributed
