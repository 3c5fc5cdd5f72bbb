#pragma once
/// Internal to contact/: the AVX2 kernels of the common-plane search (contact/common_plane_avx2.cpp), each
/// bitwise the scalar loop it replaces. Callers check simd::runs(lanes, 4) first.
#include <cstdint>

#include "contact/shape.hpp"

namespace talus::contact::detail {

#if defined(__x86_64__)
/// lo[f] = min over the vertices v of `other` of n_f . v for each face f of `faces` (at most 8), four faces
/// per AVX2 register: the products and sums of Vec3::dot in its order and the minima in vertex order, as
/// `lo = std::min(lo, n.dot(v))` does (_mm256_min_pd(h, lo) is h < lo ? h : lo), so bitwise the scalar
/// result.
void face_minima_avx2(const ConvexPolyhedron& faces, const ConvexPolyhedron& other, double* lo);
/// The Gauss-map test of polyhedron_polyhedron_common_plane for every edge pair, four edges of b per AVX2
/// register: bit j of crossing[i] is set when the arc of edge i of a and the negated arc of edge j of b
/// cross. The same tables as the scalar search (va[i][f] = -n_bf . arc_i, vb[j][g] = n_ag . arc_j, the
/// products and sums of Vec3::dot in its order, no fused multiply-add) and the same test (cba dba < 0,
/// adc bdc < 0, cba bdc > 0), so the result is bitwise the scalar one. cba = va[i][left_j] is picked from
/// the two registers holding row i by a lane permutation, so both bodies may have at most 8 faces; b at
/// most 64 edges. Returns false (nothing written) for larger shapes.
bool gauss_crossings_avx2(const ConvexPolyhedron& a, const ConvexPolyhedron& b, std::uint64_t* crossing);
#endif

}  // namespace talus::contact::detail
