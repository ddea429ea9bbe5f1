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
  std::vector<std::int64_t>& sorted = gids_;
  sorted.resize(order.size());
  stable_.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted[i] = global_ids[order[i]];
    stable_[i] = stable_ids[order[i]];
  }
  // Who else holds each shared vertex, by a rendezvous (no all-gather: the messages are the size of
  // this rank's interface, whatever the number of ranks): each global id has a home rank (id mod
  // P), which hears from every holder and tells each the others.
  const int P = comm.size();
  const auto home = [P](std::int64_t gid) { return static_cast<int>(gid % P); };
  std::vector<std::vector<std::int64_t>> to_home(static_cast<std::size_t>(P));
  for (std::int64_t gid : sorted) to_home[static_cast<std::size_t>(home(gid))].push_back(gid);  // ascending per home
  std::vector<std::vector<char>> send(static_cast<std::size_t>(P));
  for (int q = 0; q < P; ++q)
    if (!to_home[static_cast<std::size_t>(q)].empty())
      ByteWriter(send[static_cast<std::size_t>(q)]).put_array(to_home[static_cast<std::size_t>(q)].data(), to_home[static_cast<std::size_t>(q)].size());
  const std::vector<std::vector<char>> heard = comm.exchange(send);
  // At the home: the holders of each id, in rank order; then to each holder, per id it sent (in its
  // order), the number of other holders and their ranks.
  std::vector<std::vector<std::int64_t>> sent_by(static_cast<std::size_t>(P));
  std::unordered_map<std::int64_t, std::vector<int>> holders;
  for (int q = 0; q < P; ++q) {
    const std::vector<char>& b = heard[static_cast<std::size_t>(q)];
    std::vector<std::int64_t>& ids = sent_by[static_cast<std::size_t>(q)];
    ids.resize(b.size() / sizeof(std::int64_t));
    if (!ids.empty()) ByteReader(b).get_array(ids.data(), ids.size());
    for (std::int64_t gid : ids) holders[gid].push_back(q);
  }
  std::vector<std::vector<char>> reply(static_cast<std::size_t>(P));
  for (int q = 0; q < P; ++q) {
    if (sent_by[static_cast<std::size_t>(q)].empty()) continue;
    ByteWriter w(reply[static_cast<std::size_t>(q)]);
    for (std::int64_t gid : sent_by[static_cast<std::size_t>(q)]) {
      const std::vector<int>& h = holders[gid];
      w.put<std::int32_t>(static_cast<std::int32_t>(h.size() - 1));
      for (int r : h)
        if (r != q) w.put<std::int32_t>(r);
    }
  }
  const std::vector<std::vector<char>> told = comm.exchange(reply);
  // This rank's shared ids, by index into `sorted`, per other holder.
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) index.emplace(sorted[i], i);
  std::vector<std::vector<std::size_t>> common(static_cast<std::size_t>(P));
  for (int q = 0; q < P; ++q) {
    const std::vector<std::int64_t>& ids = to_home[static_cast<std::size_t>(q)];
    if (ids.empty()) continue;
    ByteReader r(told[static_cast<std::size_t>(q)]);
    for (std::int64_t gid : ids) {
      const std::int32_t n = r.get<std::int32_t>();
      for (std::int32_t k = 0; k < n; ++k) common[static_cast<std::size_t>(r.get<std::int32_t>())].push_back(index.at(gid));
    }
    EVOMESH_ASSERT_MSG(r.done(), "an interface reply with trailing bytes");
  }
  for (int q = 0; q < P; ++q) {
    std::vector<std::size_t>& c = common[static_cast<std::size_t>(q)];
    if (c.empty()) continue;
    std::sort(c.begin(), c.end());  // ascending id, as the neighbour lists it
    ranks_.push_back(q);
    lists_.push_back(std::move(c));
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
  gid_to_slot_.clear();
  slot_to_gid_.clear();
  for (std::size_t i = 0; i < slot_.size(); ++i) {
    gid_to_slot_.emplace(gids_[i], slot_[i]);
    slot_to_gid_.emplace(slot_[i], gids_[i]);
  }
}

double InterfaceExchange::key_of(std::size_t slot) const {
  const auto it = slot_to_gid_.find(static_cast<std::int64_t>(slot));
  return it == slot_to_gid_.end() ? -1.0 : static_cast<double>(it->second);
}

std::int64_t InterfaceExchange::slot_of(double key) const {
  const auto it = gid_to_slot_.find(static_cast<std::int64_t>(key));
  return it == gid_to_slot_.end() ? -1 : it->second;
}

void InterfaceExchange::ask_other_parts(const std::vector<double>& queries, int query_stride, int answer_stride,
                                        const std::function<bool(const double* question, double* out)>& answer, std::vector<double>& answers) {
  const std::size_t qs = static_cast<std::size_t>(query_stride), as = static_cast<std::size_t>(answer_stride);
  const std::size_t n = queries.size() / qs;
  // Every question to every neighbour (a part that does not hold the key says no).
  const int P = comm_.size();
  std::vector<std::vector<char>> send(static_cast<std::size_t>(P));
  if (n > 0)
    for (int q : ranks_) ByteWriter(send[static_cast<std::size_t>(q)]).put_array(queries.data(), queries.size());
  const std::vector<std::vector<char>> asked = comm_.exchange(send);
  std::vector<std::vector<char>> reply(static_cast<std::size_t>(P));
  std::vector<double> question(qs), out(as);
  for (int q = 0; q < P; ++q) {
    const std::vector<char>& b = asked[static_cast<std::size_t>(q)];
    if (b.empty()) continue;
    const std::size_t m = b.size() / (sizeof(double) * qs);
    ByteReader r(b);
    ByteWriter w(reply[static_cast<std::size_t>(q)]);
    for (std::size_t k = 0; k < m; ++k) {
      r.get_array(question.data(), qs);
      std::fill(out.begin(), out.end(), 0.0);
      const bool ok = slot_of(question[0]) >= 0 && answer(question.data(), out.data());
      w.put<double>(ok ? 1.0 : 0.0);
      w.put_array(out.data(), as);
    }
  }
  const std::vector<std::vector<char>> replies = comm_.exchange(reply);
  answers.assign(n * (as + 1), 0.0);
  std::vector<double> got(as + 1);
  for (int q : ranks_) {  // ascending: the lowest rank that answered wins
    const std::vector<char>& b = replies[static_cast<std::size_t>(q)];
    if (b.empty()) continue;
    ByteReader r(b);
    for (std::size_t k = 0; k < n; ++k) {
      r.get_array(got.data(), as + 1);
      if (got[0] == 1.0 && answers[k * (as + 1)] == 0.0) std::copy(got.begin(), got.end(), answers.begin() + static_cast<std::ptrdiff_t>(k * (as + 1)));
    }
  }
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
