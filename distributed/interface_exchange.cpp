#include "distributed/interface_exchange.h"

#include "common/error.h"
#include "distributed/bytes.h"
#include "distributed/communicator.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace evomesh::distributed {

InterfaceExchange::InterfaceExchange(const std::vector<std::int64_t>& global_ids, const std::vector<std::int64_t>& stable_ids,
                                     int interface_tag, const Communicator& comm)
    : comm_(comm), interface_tag_(interface_tag) {
  EVOMESH_ASSERT(global_ids.size() == stable_ids.size());
  std::vector<std::size_t> order(global_ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return global_ids[a] < global_ids[b]; });
  std::vector<std::int64_t> sorted(order.size());
  stable_.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted[i] = global_ids[order[i]];
    stable_[i] = stable_ids[order[i]];
  }
  std::vector<char> bytes;
  ByteWriter(bytes).put_array(sorted.data(), sorted.size());
  const std::vector<std::vector<char>> all = comm.all_gather(bytes);
  for (int q = 0; q < comm.size(); ++q) {
    if (q == comm.rank()) continue;
    const std::vector<char>& theirs = all[static_cast<std::size_t>(q)];
    std::vector<std::int64_t> other(theirs.size() / sizeof(std::int64_t));
    ByteReader(theirs).get_array(other.data(), other.size());
    std::vector<std::size_t> common;
    for (std::size_t i = 0, j = 0; i < sorted.size() && j < other.size();) {  // both ascending
      if (sorted[i] < other[j]) ++i;
      else if (other[j] < sorted[i]) ++j;
      else { common.push_back(i); ++i; ++j; }
    }
    if (common.empty()) continue;
    ranks_.push_back(q);
    lists_.push_back(std::move(common));
  }
  send_.resize(ranks_.size());
  receive_.resize(ranks_.size());
  slot_.assign(stable_.size(), -1);
}

InterfaceExchange InterfaceExchange::of_part(const std::vector<std::int64_t>& global_ids, const std::vector<char>& on_interface,
                                             int interface_tag, const Communicator& comm) {
  std::vector<std::int64_t> shared_global, shared_stable;
  for (std::size_t i = 0; i < on_interface.size(); ++i)
    if (on_interface[i]) {
      shared_global.push_back(global_ids[i]);
      shared_stable.push_back(static_cast<std::int64_t>(i));
    }
  return InterfaceExchange(shared_global, shared_stable, interface_tag, comm);
}

void InterfaceExchange::bind(const std::vector<std::int64_t>& vertex_ids) {
  std::unordered_map<std::int64_t, std::int64_t> index;
  index.reserve(stable_.size());
  for (std::size_t i = 0; i < stable_.size(); ++i) index.emplace(stable_[i], static_cast<std::int64_t>(i));
  std::fill(slot_.begin(), slot_.end(), -1);
  for (std::size_t v = 0; v < vertex_ids.size(); ++v) {
    if (vertex_ids[v] < 0) continue;
    const auto it = index.find(vertex_ids[v]);
    if (it != index.end()) slot_[static_cast<std::size_t>(it->second)] = static_cast<std::int64_t>(v);
  }
  // A shared vertex is frozen (never removed): every one is in the mesh.
  for (std::int64_t slot : slot_)
    if (slot < 0) throw InternalError("a shared vertex of a part is missing from its mesh");
}

template <class Combine>
void InterfaceExchange::combine(double* values, std::size_t n_slots, int stride, double start, Combine op) {
  const std::size_t k = static_cast<std::size_t>(stride);
  for (std::size_t i = 0; i < stable_.size(); ++i) EVOMESH_ASSERT(static_cast<std::size_t>(slot_[i]) < n_slots);
  for (std::size_t n = 0; n < ranks_.size(); ++n) {
    send_[n].resize(lists_[n].size() * k);
    receive_[n].resize(lists_[n].size() * k);
    for (std::size_t j = 0; j < lists_[n].size(); ++j)
      for (std::size_t c = 0; c < k; ++c) send_[n][j * k + c] = values[static_cast<std::size_t>(slot_[lists_[n][j]]) * k + c];
  }
  comm_.neighbour_exchange(ranks_, send_, receive_);
  // Each vertex's values taken in the order of its holders' ranks: this rank's own among them.
  combined_.assign(stable_.size() * k, start);
  auto own = [&] {
    for (std::size_t i = 0; i < stable_.size(); ++i)
      for (std::size_t c = 0; c < k; ++c) combined_[i * k + c] = op(combined_[i * k + c], values[static_cast<std::size_t>(slot_[i]) * k + c]);
  };
  bool own_done = false;
  for (std::size_t n = 0; n < ranks_.size(); ++n) {
    if (!own_done && ranks_[n] > comm_.rank()) {
      own();
      own_done = true;
    }
    for (std::size_t j = 0; j < lists_[n].size(); ++j)
      for (std::size_t c = 0; c < k; ++c) {
        double& x = combined_[lists_[n][j] * k + c];
        x = op(x, receive_[n][j * k + c]);
      }
  }
  if (!own_done) own();
  for (std::size_t i = 0; i < stable_.size(); ++i)
    for (std::size_t c = 0; c < k; ++c) values[static_cast<std::size_t>(slot_[i]) * k + c] = combined_[i * k + c];
}

void InterfaceExchange::sum_shared(double* values, std::size_t n_slots, int stride) {
  combine(values, n_slots, stride, 0.0, [](double a, double b) { return a + b; });
}

void InterfaceExchange::max_shared(double* values, std::size_t n_slots, int stride) {
  combine(values, n_slots, stride, -std::numeric_limits<double>::infinity(), [](double a, double b) { return std::max(a, b); });
}

double InterfaceExchange::max(double value) { return comm_.max_real(value); }
double InterfaceExchange::min(double value) { return comm_.min_real(value); }
double InterfaceExchange::sum(double value) { return comm_.sum_real(value); }

}  // namespace evomesh::distributed
