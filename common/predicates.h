// Exact geometric predicates on doubles: orient2d, orient3d, incircle, insphere.
//
// Every predicate returns the sign of a determinant of the input coordinates, and that sign is
// EXACT (as if computed with rational arithmetic), never a rounding artefact, for all inputs in the
// supported range below. The determinant itself is never rounded to a decision.
//
// Conventions
//  - Points are `const double*` to x,y (2D) or x,y,z (3D): `OpenMesh::Vec3d::data()`,
//    `std::array<double,3>::data()` or a raw array. The 2D predicates read only x and y, so a 2D mesh
//    stored with z == 0 in 3-vectors can be passed as is.
//  - orient2d(a, b, c) = sign | ax-cx  ay-cy ; bx-cx  by-cy |
//      Positive when a, b, c turn counter-clockwise, Negative clockwise, Zero when collinear
//      (or two points coincide).
//  - orient3d(a, b, c, d) = sign det[b-a, c-a, d-a]   (the three edge vectors as columns)
//      Positive when the tetrahedron (a, b, c, d) is positively oriented (right-handed): seen from d,
//      a, b, c turn counter-clockwise; equivalently d lies on the side of the plane (a, b, c) into
//      which (b-a) x (c-a) points. Zero when the four points are coplanar.
//      NB: this is the opposite sign of Shewchuk's orient3d (whose positive case is "d below the
//      counter-clockwise plane a, b, c").
//  - incircle(a, b, c, d) = sign | ax-dx ay-dy (ax-dx)^2+(ay-dy)^2 ; (same for b) ; (same for c) |
//      When orient2d(a, b, c) is Positive: Positive when d lies strictly inside the circle through
//      a, b, c, Negative strictly outside, Zero when the four points are cocircular. When a, b, c are
//      clockwise the sign is reversed (Positive means outside); when they are collinear it is just
//      the sign of the determinant (which side of the line d lies on, up to the line's direction).
//  - insphere(a, b, c, d, e) = -sign det4 with rows (p-e, |p-e|^2) for p = a, b, c, d
//      When orient3d(a, b, c, d) is Positive: Positive when e lies strictly inside the sphere through
//      a, b, c, d, Negative strictly outside, Zero when the five points are cospherical. When
//      orient3d(a, b, c, d) is Negative the sign is reversed (Positive means outside): in general
//      insphere = orient3d(a, b, c, d) * (inside ? +1 : -1) for non-coplanar a, b, c, d.
//  - Swapping any two arguments flips the sign of every predicate (incircle and insphere are
//    lifted determinants, alternating in all their points, the last one included).
//
// How it is computed
//  1. Filter: the determinant is evaluated in double precision from the coordinate differences, and
//     with it the "permanent" (the same expression with every product replaced by its absolute
//     value). Shewchuk's static error bound errbound = C * permanent (C = (3+16e)e for orient2d,
//     (7+56e)e orient3d, (10+96e)e incircle, (16+224e)e insphere, e = 2^-53) bounds the rounding
//     error, so |det| > errbound decides the sign. This costs ~15 (orient2d) to ~130 (insphere)
//     flops, two well-predicted comparisons and no allocation: it is what runs for almost every
//     call. (It lives in predicates.cpp, not inline in this header, so that it is always compiled
//     with the flags its error analysis needs; a call costs about a nanosecond more than inline.)
//     When the permanent is tiny (< 1e-200) or not finite, the filter does not decide (underflow
//     or overflow could otherwise fool it) and the exact stage runs.
//  2. Exact stage (rare: nearly or exactly degenerate input): the differences are computed exactly
//     as 2-component expansions (two_diff), and the determinant is evaluated exactly with
//     floating-point expansion arithmetic (Shewchuk's two_sum, Dekker's two_product, scale_expansion,
//     expansion sums with zero elimination, compress after every step) on fixed-capacity stack
//     buffers: no heap, no global or thread-local state, so every function is reentrant and
//     thread-safe. The sign of an expansion is the sign of its largest component.
//
// Supported range
//  Every coordinate must satisfy coordinate_in_range(): finite and 0 or kMinCoordinate <= |x| <=
//  kMaxCoordinate. Readers check this at input time (check_coordinate_in_range throws naming the
//  value). Inside the range no product of differences can underflow or overflow, so both stages
//  are exact (see predicates.cpp for the argument). Slightly outside (constructed points such as a
//  midpoint of 1e-40 and -0.9e-40) the predicates still work: the exact stage accepts each nonzero
//  |x| in a wider, per-predicate window where exactness still holds (orient2d 1e-137..1e148,
//  orient3d 1e-86..1e98, incircle 1e-60..1e73, insphere 1e-45..1e58); outside it (NaN, Inf,
//  subnormals, huge values) a call that reaches the exact stage throws std::invalid_argument naming
//  the coordinate, so a predicate never returns a wrong sign. (The filter still decides clear cases
//  with out-of-range coordinates, e.g. orient2d((1e-300, 0), (1, 0), (0, 1)): overflow never passes
//  it, and what underflow can add is far below its margin once the permanent is >= 1e-200.)
//
// Floating-point environment: IEEE 754 binary64, round to nearest, no x87 extended precision
// (FLT_EVAL_METHOD == 0, checked at compile time), no -ffast-math (an #error), and predicates.cpp
// compiled with -ffp-contract=off (core2d/CMakeLists.txt does this): the filter's error bounds are
// derived for separately rounded products and sums. The exact stage does not depend on it: on a
// target with hardware FMA it computes two_product with std::fma, elsewhere with Dekker's split
// (which contraction could break, but without FMA instructions there is no contraction).
#pragma once

#include <array>

namespace evomesh {

enum class Orientation { Negative = -1, Zero = 0, Positive = 1 };

/// The opposite orientation (Negative <-> Positive, Zero stays Zero).
constexpr Orientation operator-(Orientation o) { return static_cast<Orientation>(-static_cast<int>(o)); }

// ---- Predicates (exact sign) ---------------------------------------------------------------------

/// sign | ax-cx ay-cy ; bx-cx by-cy |: Positive when a, b, c are counter-clockwise.
Orientation orient2d(const double* a, const double* b, const double* c);
/// sign det[b-a, c-a, d-a]: Positive when the tetrahedron (a, b, c, d) is right-handed.
Orientation orient3d(const double* a, const double* b, const double* c, const double* d);
/// Positive when p lies strictly inside the circle with diameter a-b (the angle a-p-b exceeds 90
/// degrees: Ruppert's encroachment test), Zero on it, Negative outside: sign of -(a-p).(b-p).
/// Defined in predicates_diametral.cpp.
Orientation in_diametral_circle(const double* a, const double* b, const double* p);
/// Positive when d is strictly inside the circle through a, b, c, given a, b, c counter-clockwise
/// (reversed for clockwise a, b, c); Zero when cocircular.
Orientation incircle(const double* a, const double* b, const double* c, const double* d);
/// Positive when e is strictly inside the sphere through a, b, c, d, given orient3d(a, b, c, d) ==
/// Positive (reversed when it is Negative); Zero when cospherical.
Orientation insphere(const double* a, const double* b, const double* c, const double* d, const double* e);

// ---- Raw determinant values (fast, approximate) ---------------------------------------------------
// For constructions and ordering (areas, volumes, sorting), never for decisions: the sign of these
// values may be wrong for nearly degenerate input; use the predicates above to decide.

/// (ax-cx)(by-cy) - (ay-cy)(bx-cx): twice the signed area of triangle (a, b, c).
double orient2d_value(const double* a, const double* b, const double* c);
/// det[b-a, c-a, d-a]: six times the signed volume of tetrahedron (a, b, c, d).
double orient3d_value(const double* a, const double* b, const double* c, const double* d);

// ---- Supported coordinate range -----------------------------------------------------------------

constexpr double kMinCoordinate = 1e-40;
constexpr double kMaxCoordinate = 1e40;

/// True when x is finite and x == 0 or kMinCoordinate <= |x| <= kMaxCoordinate.
bool coordinate_in_range(double x) noexcept;
/// Throws std::invalid_argument naming the value (e.g. "coordinate 1e-41 is outside the supported
/// range ...") when !coordinate_in_range(x). For readers, at input time.
void check_coordinate_in_range(double x);

// ---- Convenience overloads ----------------------------------------------------------------------

inline Orientation orient2d(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return orient2d(a.data(), b.data(), c.data());
}
inline Orientation incircle(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c,
                            const std::array<double, 2>& d) {
  return incircle(a.data(), b.data(), c.data(), d.data());
}
inline Orientation orient3d(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
                            const std::array<double, 3>& d) {
  return orient3d(a.data(), b.data(), c.data(), d.data());
}
inline Orientation insphere(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
                            const std::array<double, 3>& d, const std::array<double, 3>& e) {
  return insphere(a.data(), b.data(), c.data(), d.data(), e.data());
}
inline double orient2d_value(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return orient2d_value(a.data(), b.data(), c.data());
}
inline double orient3d_value(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
                             const std::array<double, 3>& d) {
  return orient3d_value(a.data(), b.data(), c.data(), d.data());
}

namespace detail {
// The exact stage alone, skipping the filter (same conventions and exceptions as the predicates).
// For tests and benchmarks; library code calls the predicates above.
Orientation orient2d_exact(const double* a, const double* b, const double* c);
Orientation orient3d_exact(const double* a, const double* b, const double* c, const double* d);
Orientation incircle_exact(const double* a, const double* b, const double* c, const double* d);
Orientation insphere_exact(const double* a, const double* b, const double* c, const double* d, const double* e);
}  // namespace detail

}  // namespace evomesh
