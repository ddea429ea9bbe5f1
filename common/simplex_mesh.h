// The small mesh interface of the generic drivers (STYLE rule 16): what a driver written once for
// both dimensions may ask of a mesh. core2d::TriMesh (triangles, over OpenMesh) and core3d::TetMesh
// (tetrahedra, flat arrays) both provide it as members, with these names and meanings; everything
// else a driver needs of one dimension (an edge collapse, a swap, the exact boundary shapes) is an
// operator of that dimension, reached through MeshTraits<Mesh> (below).
//
// Index spaces
//  Vertices and elements are numbered by slot, deleted slots included until the mesh is compacted:
//    static constexpr int dim            2 (triangles) or 3 (tetrahedra)
//    std::size_t n_vertex_slots()        every vertex index is in [0, n_vertex_slots())
//    std::size_t n_element_slots()       every element index is in [0, n_element_slots())
//    std::size_t n_elements()            the live elements
//    bool is_vertex_live(int v)          not deleted
//    bool is_element_live(int e)         not deleted
//    std::array<int, dim + 1> element_vertices(int e)
//                                        positively oriented (exact orient2d / orient3d); 2D:
//                                        OpenMesh's face-vertex order, 3D: tet2vert
//    double element_measure(int e)       signed area / volume (positive on a valid mesh)
//    int element_region(int e)           the element's physical tag (0 when none)
//    void for_each_boundary_facet(F)     F(const std::array<int, dim>& vertices, int tag) for every
//                                        boundary edge (2D) / face (3D), in the mesh's order
//    void for_each_constrained_facet(F)  the same for every facet the operators hold as a
//                                        constraint: the boundary and the interfaces between
//                                        regions or along tagged internal curves (the drivers
//                                        treat both alike: Dirichlet data of the movement and of
//                                        rho, split and coarsened along themselves)
//    compact()                           removes deleted slots (indices held elsewhere go stale)
//
// Attributes (a vertex by its index; events and reports name it by its stable id)
//    Point3 position(int v), set_position(int v, const Point3&)
//    std::int64_t id(int v)              stable across compaction
//    double rho(int v), set_rho(int v, double), bool has_rho(), set_has_rho(bool)
//
// Fields (common/field_set.h): one accessor shape for both meshes
//    int n_fields(), const FieldInfo& field_info(int i), int find_field(name), add_field(info),
//    remove_field(i)
//    double field(int entity, int i, int component)   (and a mutable overload): component c of
//                                        field i at `entity`; every field is a vertex field so far,
//                                        so `entity` is a vertex index (an element field would be
//                                        reached the same way, by element index)
#pragma once

#include "common/point.h"

#include <vector>

namespace evomesh {

/// The positions of every vertex slot (deleted ones included), by vertex index.
template <class Mesh>
std::vector<Point3> positions(const Mesh& mesh) {
  std::vector<Point3> out(mesh.n_vertex_slots());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = mesh.position(static_cast<int>(v));
  return out;
}

/// The per-dimension operators and hooks a generic driver reaches for Mesh: specialized next to each
/// mesh type (core2d/mesh_traits.h, core3d/mesh_traits.h). The primary template is never defined.
template <class Mesh>
struct MeshTraits;

template <class Mesh>
struct PipelineOptions;  // common/pipeline.h (the traits name it in their recipes)

}  // namespace evomesh
