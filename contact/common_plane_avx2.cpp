// The AVX2 kernels of the common-plane search (contact/detail/common_plane_avx2.hpp). Compiled with the
// target attribute per function, so the rest of the library runs on any x86-64 CPU.
#include "contact/detail/common_plane_avx2.hpp"

#if defined(__x86_64__)
#include <immintrin.h>

#include "contact/detail/features.hpp"

namespace talus::contact::detail {

__attribute__((target("avx2"))) void face_minima_avx2(const ConvexPolyhedron& faces, const ConvexPolyhedron& other,
                                                      double* lo) {
  alignas(32) double n[3][8] = {};
  const int count = int(faces.face_normals.size());
  for (int f = 0; f < count; ++f)
    for (int k = 0; k < 3; ++k) n[k][f] = faces.face_normals[f][k];
  const __m256d nx0 = _mm256_load_pd(&n[0][0]), ny0 = _mm256_load_pd(&n[1][0]), nz0 = _mm256_load_pd(&n[2][0]);
  const __m256d nx1 = _mm256_load_pd(&n[0][4]), ny1 = _mm256_load_pd(&n[1][4]), nz1 = _mm256_load_pd(&n[2][4]);
  __m256d lo0 = _mm256_set1_pd(kInf), lo1 = lo0;
  for (const Vec3& v : other.vertices) {
    const __m256d x = _mm256_set1_pd(v.x()), y = _mm256_set1_pd(v.y()), z = _mm256_set1_pd(v.z());
    const __m256d h0 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx0, x), _mm256_mul_pd(ny0, y)), _mm256_mul_pd(nz0, z));
    const __m256d h1 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx1, x), _mm256_mul_pd(ny1, y)), _mm256_mul_pd(nz1, z));
    lo0 = _mm256_min_pd(h0, lo0);
    lo1 = _mm256_min_pd(h1, lo1);
  }
  _mm256_storeu_pd(lo, lo0);
  _mm256_storeu_pd(lo + 4, lo1);
}

__attribute__((target("avx2"))) bool gauss_crossings_avx2(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                                          std::uint64_t* crossing) {
  // (No lambdas here: they would not inherit the target attribute.)
  const int fa = int(a.face_normals.size()), fb = int(b.face_normals.size());
  const auto& ea = a.topology->edges;
  const auto& eb = b.topology->edges;
  const int na = int(ea.size()), nb = int(eb.size());
  if (fa > 8 || fb > 8 || nb > 64) return false;
  const int groups = (nb + 3) / 4;
  alignas(32) double bn[3][8] = {};         // b's face normals, by axis
  alignas(32) double arc_b[3][64] = {};     // b's edge arcs n_right x n_left, by axis
  alignas(32) double vb[8][64];             // vb[g][j] = n_ag . arc_j
  alignas(32) std::int32_t pick[2][64][2];  // per edge j of b and side (left, right): float lanes of the face
  alignas(32) double high[2][64];           // ... and whether the face is in the upper register (all ones)
  for (int f = 0; f < fb; ++f)
    for (int k = 0; k < 3; ++k) bn[k][f] = b.face_normals[f][k];
  for (int j = 0; j < groups * 4; ++j) {
    const bool real = j < nb;
    if (real) {
      const Vec3 arc = b.face_normals[eb[j].right].cross(b.face_normals[eb[j].left]);  // D x C = B2 x B1
      for (int k = 0; k < 3; ++k) arc_b[k][j] = arc[k];
    }
    const int face[2] = {real ? eb[j].left : 0, real ? eb[j].right : 0};
    for (int side = 0; side < 2; ++side) {
      pick[side][j][0] = 2 * (face[side] & 3);
      pick[side][j][1] = 2 * (face[side] & 3) + 1;
      high[side][j] = face[side] >= 4 ? -0.0 : 0.0;  // blendv selects on the sign bit
    }
  }
  for (int g = 0; g < fa; ++g) {
    const Vec3& n = a.face_normals[g];
    const __m256d nx = _mm256_set1_pd(n.x()), ny = _mm256_set1_pd(n.y()), nz = _mm256_set1_pd(n.z());
    for (int q = 0; q < groups; ++q) {
      const __m256d v = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_load_pd(&arc_b[0][4 * q])),
                                                    _mm256_mul_pd(ny, _mm256_load_pd(&arc_b[1][4 * q]))),
                                      _mm256_mul_pd(nz, _mm256_load_pd(&arc_b[2][4 * q])));
      _mm256_store_pd(&vb[g][4 * q], v);
    }
  }
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m256d bx0 = _mm256_load_pd(&bn[0][0]), by0 = _mm256_load_pd(&bn[1][0]), bz0 = _mm256_load_pd(&bn[2][0]);
  const __m256d bx1 = _mm256_load_pd(&bn[0][4]), by1 = _mm256_load_pd(&bn[1][4]), bz1 = _mm256_load_pd(&bn[2][4]);
  for (int i = 0; i < na; ++i) {
    const Vec3 arc = a.face_normals[ea[i].right].cross(a.face_normals[ea[i].left]);  // B x A
    const __m256d ax = _mm256_set1_pd(arc.x()), ay = _mm256_set1_pd(arc.y()), az = _mm256_set1_pd(arc.z());
    // Row i of va: faces 0-3 and 4-7 of b.
    const __m256 va0 = _mm256_castpd_ps(_mm256_xor_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(bx0, ax), _mm256_mul_pd(by0, ay)), _mm256_mul_pd(bz0, az)), sign));
    const __m256 va1 = _mm256_castpd_ps(_mm256_xor_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(bx1, ax), _mm256_mul_pd(by1, ay)), _mm256_mul_pd(bz1, az)), sign));
    const double* vbl = vb[ea[i].left];
    const double* vbr = vb[ea[i].right];
    std::uint64_t mask = 0;
    for (int q = 0; q < groups; ++q) {
      const __m256i pl = _mm256_load_si256(reinterpret_cast<const __m256i*>(&pick[0][4 * q][0]));
      const __m256i pr = _mm256_load_si256(reinterpret_cast<const __m256i*>(&pick[1][4 * q][0]));
      const __m256d cba =
          _mm256_blendv_pd(_mm256_castps_pd(_mm256_permutevar8x32_ps(va0, pl)),
                           _mm256_castps_pd(_mm256_permutevar8x32_ps(va1, pl)), _mm256_load_pd(&high[0][4 * q]));
      const __m256d dba =
          _mm256_blendv_pd(_mm256_castps_pd(_mm256_permutevar8x32_ps(va0, pr)),
                           _mm256_castps_pd(_mm256_permutevar8x32_ps(va1, pr)), _mm256_load_pd(&high[1][4 * q]));
      const __m256d adc = _mm256_load_pd(vbl + 4 * q), bdc = _mm256_load_pd(vbr + 4 * q);
      const __m256d cross = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_mul_pd(cba, dba), zero, _CMP_LT_OQ),
                                                        _mm256_cmp_pd(_mm256_mul_pd(adc, bdc), zero, _CMP_LT_OQ)),
                                          _mm256_cmp_pd(_mm256_mul_pd(cba, bdc), zero, _CMP_GT_OQ));
      mask |= std::uint64_t(_mm256_movemask_pd(cross)) << (4 * q);
    }
    crossing[i] = mask;
  }
  return true;
}

}  // namespace talus::contact::detail
#endif
