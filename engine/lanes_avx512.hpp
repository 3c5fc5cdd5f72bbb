#pragma once
/// The 8-lane type (AVX-512 F and DQ) of the vector kernels (engine/coulomb_kernel_lanes.hpp). Included only by
/// the units compiled with -mavx512f -mavx512dq -ffp-contract=off. Like the kernels it includes only plain headers
/// (engine/coulomb_kernel_args.hpp says why), and its type has internal linkage: no other unit shares it.
// GCC 12's AVX-512 intrinsics pass _mm512_undefined_pd() as the unused source of sqrt, min, max (and the
// gathers), which it then reports as used uninitialized; the warning points into the header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "engine/coulomb_kernel_args.hpp"

namespace talus::engine::detail {
namespace {

struct Avx512 {
  static constexpr int W = 8;
  using D = __m512d;
  using M = __mmask8;
  using I = __m512i;
  static D set1(double x) { return _mm512_set1_pd(x); }
  static D add(D a, D b) { return _mm512_add_pd(a, b); }
  static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
  static D div(D a, D b) { return _mm512_div_pd(a, b); }
  static D sqrt(D a) { return _mm512_sqrt_pd(a); }
  static D max(D a, D b) { return _mm512_max_pd(a, b); }
  static D min(D a, D b) { return _mm512_min_pd(a, b); }
  static D abs(D a) { return _mm512_andnot_pd(_mm512_set1_pd(-0.0), a); }
  static M lt(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static M gt(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static M neq(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
  static M mand(M a, M b) { return static_cast<M>(a & b); }
  static M mor(M a, M b) { return static_cast<M>(a | b); }
  static M mandnot(M a, M b) { return static_cast<M>(~a & b); }
  static D blend(D a, D b, M m) { return _mm512_mask_blend_pd(m, a, b); }
  static D zero_where(M m, D x) { return _mm512_maskz_mov_pd(static_cast<M>(~m), x); }
  static D keep_where(M m, D x) { return _mm512_maskz_mov_pd(m, x); }
  static unsigned bits(M m) { return m; }
  static I index(const long long (&v)[W]) { return _mm512_set_epi64(v[7], v[6], v[5], v[4], v[3], v[2], v[1], v[0]); }
  static D gather(const double* base, I index) { return _mm512_i64gather_pd(index, base, 8); }
  // Most batches have one law for all eight lanes, read with a broadcast.
  static D law(const double* table, const int (&l)[W], bool same) {
    if (same) return _mm512_set1_pd(table[l[0]]);
    return _mm512_i32gather_pd(_mm256_set_epi32(l[7], l[6], l[5], l[4], l[3], l[2], l[1], l[0]), table, 8);
  }
  static M residual(D state) {
    return _mm512_test_epi64_mask(_mm512_castpd_si512(state), _mm512_set1_epi64(kStateResidual));
  }
  static M ones(D x) { return _mm512_test_epi64_mask(_mm512_castpd_si512(x), _mm512_castpd_si512(x)); }
  static void store(double* p, D x) { _mm512_store_pd(p, x); }
};

}  // namespace
}  // namespace talus::engine::detail
