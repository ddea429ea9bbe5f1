// A movement stage on a mesh that is one part of a larger mesh (the distributed cycle,
// distributed/distributed_motion.h): what the stage needs from the other parts, behind an interface
// so that the core knows no transport.
//
// The part's mesh holds its elements only; where it meets another part its border facets carry
// interface_tag(). Those facets are no boundary of the domain: their vertices (the shared vertices)
// are unknowns of the scheme unless they also lie on a facet of the domain's boundary. A scheme
// assembled from elements (the Jacobi edge scheme: sigma_0k and S_0 of eq 10 are sums over the
// elements at an edge) is then the serial scheme exactly, once every shared vertex's element sums are
// added over the parts that hold it: sum_shared does that, with the same result, bit for bit, on
// every part, so that the copies of a shared vertex never part. The monitor's verdict (inverted,
// the smallest sigma_min) and the solver's scale and residual are reduced with min / max, so that
// every part takes the same sub-steps.
//
// Everything here is collective: every part calls the same functions in the same order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace evomesh {

class MotionExchange {
public:
  virtual ~MotionExchange() = default;
  /// The tag of the facets where this part meets another.
  virtual int interface_tag() const = 0;
  /// Called by each movement stage at its start: the stable id (mesh.id) of every vertex slot, -1
  /// for deleted slots. The exchange finds its shared vertices among them.
  virtual void bind(const std::vector<std::int64_t>& vertex_ids) = 0;
  /// `values` holds `stride` numbers per vertex slot (n_slots of them); at every shared vertex they
  /// are replaced by their sum over the parts that hold the vertex, added in the same order on each
  /// (so the same bits everywhere), elsewhere left alone.
  virtual void sum_shared(double* values, std::size_t n_slots, int stride) = 0;
  /// The same with the largest value instead of the sum, component by component (a part that has no
  /// say passes -infinity).
  virtual void max_shared(double* values, std::size_t n_slots, int stride) = 0;
  virtual double max(double value) = 0;  // over the parts
  virtual double min(double value) = 0;
  virtual double sum(double value) = 0;  // the same bits on every part
  /// A shared vertex's key, the same on every part that holds it (after bind; -1 for a slot that is
  /// not shared), and the slot of a key on this part (-1 when it does not hold that vertex).
  virtual double key_of(std::size_t slot) const = 0;
  virtual std::int64_t slot_of(double key) const = 0;
  /// Questions for the other parts about points this part cannot answer for (a vertex moved out of
  /// its elements through the cut): `queries` holds query_stride values per question, the first the
  /// key of a shared vertex near the point; every other part that holds that vertex answers with
  /// `answer(question, out)` (true when it can, writing answer_stride values). `answers` gets per
  /// question a flag (1: answered) and answer_stride values: the answer of the part of the lowest
  /// rank that could, so every part reading the same question gets the same bits.
  virtual void ask_other_parts(const std::vector<double>& queries, int query_stride, int answer_stride,
                               const std::function<bool(const double* question, double* out)>& answer, std::vector<double>& answers) = 0;
};

/// The stable ids of a mesh's vertex slots, for MotionExchange::bind.
template <class Mesh>
std::vector<std::int64_t> vertex_slot_ids(const Mesh& mesh) {
  std::vector<std::int64_t> ids(mesh.n_vertex_slots(), -1);
  for (std::size_t v = 0; v < ids.size(); ++v)
    if (mesh.is_vertex_live(static_cast<int>(v))) ids[v] = mesh.id(static_cast<int>(v));
  return ids;
}

}  // namespace evomesh
