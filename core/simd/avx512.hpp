#pragma once
/// The 8-lane type (AVX-512 F and DQ) of the vector kernels, with the operations of core/simd/avx2.hpp (which
/// says how a kernel unit uses it). Included only by the units compiled with -mavx512f -mavx512dq
/// -ffp-contract=off; its type has internal linkage.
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

namespace talus::simd {
namespace {

struct Avx512 {
  static constexpr int W = 8;
  using D = __m512d;
  using M = __mmask8;
  using I = __m512i;
  static D set1(double x) { return _mm512_set1_pd(x); }
  static D loadu(const double* p) { return _mm512_loadu_pd(p); }
  static D add(D a, D b) { return _mm512_add_pd(a, b); }
  static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
  static D div(D a, D b) { return _mm512_div_pd(a, b); }
  static D sqrt(D a) { return _mm512_sqrt_pd(a); }
  static D max(D a, D b) { return _mm512_max_pd(a, b); }
  static D min(D a, D b) { return _mm512_min_pd(a, b); }
  static D abs(D a) { return _mm512_andnot_pd(_mm512_set1_pd(-0.0), a); }
  static D neg(D a) { return _mm512_xor_pd(_mm512_set1_pd(-0.0), a); }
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
  static M test_bit(D x, long long bit) {
    return _mm512_test_epi64_mask(_mm512_castpd_si512(x), _mm512_set1_epi64(bit));
  }
  static M ones(D x) { return _mm512_test_epi64_mask(_mm512_castpd_si512(x), _mm512_castpd_si512(x)); }
  static void store(double* p, D x) { _mm512_store_pd(p, x); }
  static void storeu(double* p, D x) { _mm512_storeu_pd(p, x); }
  // W consecutive 3-vectors (24 doubles at p, lane l at p + 3 l) to and from one register per component:
  // component j of lane l is element 3 l + j, taken from (or put into) the first two registers of the three
  // by one permutation and from (into) the third by another.
  static void load3(const double* p, D& x, D& y, D& z) {
    const D a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8), c = _mm512_loadu_pd(p + 16);
    x = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), b),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13), c);
    y = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), b),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14), c);
    z = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), b),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15), c);
  }
  static void store3(double* p, D x, D y, D z) {
    _mm512_storeu_pd(p,
                     _mm512_permutex2var_pd(_mm512_permutex2var_pd(x, _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10), y),
                                            _mm512_setr_epi64(0, 1, 8, 3, 4, 9, 6, 7), z));
    _mm512_storeu_pd(p + 8,
                     _mm512_permutex2var_pd(_mm512_permutex2var_pd(x, _mm512_setr_epi64(0, 3, 11, 0, 4, 12, 0, 5), y),
                                            _mm512_setr_epi64(10, 1, 2, 11, 4, 5, 12, 7), z));
    _mm512_storeu_pd(p + 16,
                     _mm512_permutex2var_pd(_mm512_permutex2var_pd(x, _mm512_setr_epi64(13, 0, 6, 14, 0, 7, 15, 0), y),
                                            _mm512_setr_epi64(0, 13, 2, 3, 14, 5, 6, 15), z));
  }
  // W consecutive 4-vectors (32 doubles at p, lane l at p + 4 l): an 8 x 4 transpose in two rounds of
  // permutations (pairs of components of 4 lanes, then the components).
  static void load4(const double* p, D& x, D& y, D& z, D& w) {
    const __m512i xy = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13), zw = _mm512_setr_epi64(2, 6, 10, 14, 3, 7, 11, 15);
    const __m512i low = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11),
                  high = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
    const D a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8), c = _mm512_loadu_pd(p + 16),
            d = _mm512_loadu_pd(p + 24);
    const D xy_0123 = _mm512_permutex2var_pd(a, xy, b), zw_0123 = _mm512_permutex2var_pd(a, zw, b);
    const D xy_4567 = _mm512_permutex2var_pd(c, xy, d), zw_4567 = _mm512_permutex2var_pd(c, zw, d);
    x = _mm512_permutex2var_pd(xy_0123, low, xy_4567);
    y = _mm512_permutex2var_pd(xy_0123, high, xy_4567);
    z = _mm512_permutex2var_pd(zw_0123, low, zw_4567);
    w = _mm512_permutex2var_pd(zw_0123, high, zw_4567);
  }
  static void store4(double* p, D x, D y, D z, D w) {
    const __m512i low = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11),
                  high = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
    const __m512i even = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13),
                  odd = _mm512_setr_epi64(2, 6, 10, 14, 3, 7, 11, 15);
    const D xy_0123 = _mm512_permutex2var_pd(x, low, y), xy_4567 = _mm512_permutex2var_pd(x, high, y);
    const D zw_0123 = _mm512_permutex2var_pd(z, low, w), zw_4567 = _mm512_permutex2var_pd(z, high, w);
    _mm512_storeu_pd(p, _mm512_permutex2var_pd(xy_0123, even, zw_0123));
    _mm512_storeu_pd(p + 8, _mm512_permutex2var_pd(xy_0123, odd, zw_0123));
    _mm512_storeu_pd(p + 16, _mm512_permutex2var_pd(xy_4567, even, zw_4567));
    _mm512_storeu_pd(p + 24, _mm512_permutex2var_pd(xy_4567, odd, zw_4567));
  }
};

}  // namespace
}  // namespace talus::simd
