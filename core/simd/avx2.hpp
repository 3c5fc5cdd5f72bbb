#pragma once
/// The 4-lane type (AVX2) of the vector kernels: a kernel body is written once as a template over a lane type
/// (this one or core/simd/avx512.hpp) and instantiated in a unit of its own per width, compiled with that
/// width's ISA flags (-mavx2 -ffp-contract=off here) and called only where the CPU has it (core/simd/dispatch.hpp).
///
/// Such a unit includes only plain headers: types, constants and templates of its own, no inline function of
/// another header that other units also use (an inline function is emitted by every unit that uses it, the
/// linker keeps one copy, and a copy compiled with AVX instructions would fault on a CPU without them). For
/// the same reason the lane type has internal linkage: no other unit shares it.
///
/// The lane type S provides: W (lanes), D (W doubles), M (a lane mask), I (W 64-bit indices); set1, loadu, add,
/// sub, mul, div, sqrt, max, min, abs, neg; lt, gt (ordered), neq (unordered); mand, mor, mandnot (~a & b);
/// blend(a, b, m) = m ? b : a; zero_where(m, x) = m ? +0 : x; keep_where(m, x) = m ? x : +0; bits(m);
/// index(long long[W]); gather(base, I); law(table, laws[W], same) (a per-law table entry per lane);
/// test_bit(x, bit) (the lanes whose 64-bit pattern has the single bit `bit` set); ones(x) (the lanes with all
/// bits set); store(p, x) (aligned), storeu; load3, store3 (W consecutive 3-vectors); load4, store4 (W
/// consecutive 4-vectors); and, on 4 lanes only, transpose4.
#include <immintrin.h>

namespace talus::simd {
namespace {

struct Avx2 {
  static constexpr int W = 4;
  using D = __m256d;
  using M = __m256d;  // all bits set in a true lane
  using I = __m256i;
  static D set1(double x) { return _mm256_set1_pd(x); }
  static D loadu(const double* p) { return _mm256_loadu_pd(p); }
  static D add(D a, D b) { return _mm256_add_pd(a, b); }
  static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
  static D div(D a, D b) { return _mm256_div_pd(a, b); }
  static D sqrt(D a) { return _mm256_sqrt_pd(a); }
  static D max(D a, D b) { return _mm256_max_pd(a, b); }
  static D min(D a, D b) { return _mm256_min_pd(a, b); }
  static D abs(D a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
  static D neg(D a) { return _mm256_xor_pd(_mm256_set1_pd(-0.0), a); }
  static M lt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static M gt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static M neq(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
  static M mand(M a, M b) { return _mm256_and_pd(a, b); }
  static M mor(M a, M b) { return _mm256_or_pd(a, b); }
  static M mandnot(M a, M b) { return _mm256_andnot_pd(a, b); }
  static D blend(D a, D b, M m) { return _mm256_blendv_pd(a, b, m); }
  static D zero_where(M m, D x) { return _mm256_andnot_pd(m, x); }
  static D keep_where(M m, D x) { return _mm256_and_pd(m, x); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }
  static I index(const long long (&v)[W]) { return _mm256_set_epi64x(v[3], v[2], v[1], v[0]); }
  // Gathers as four scalar loads, not vgatherqpd: on AMD Zen 3 (family 25) the instruction is slower than the
  // loads (the law pass ran 11 % slower with it). Same values.
  static D gather(const double* base, I index) {
    alignas(32) long long i[W];
    _mm256_store_si256(reinterpret_cast<__m256i*>(i), index);
    return _mm256_set_pd(base[i[3]], base[i[2]], base[i[1]], base[i[0]]);
  }
  // Most batches have one law for all four lanes, read with a broadcast.
  static D law(const double* table, const int (&l)[W], bool same) {
    if (same) return _mm256_broadcast_sd(table + l[0]);
    return _mm256_set_pd(table[l[3]], table[l[2]], table[l[1]], table[l[0]]);
  }
  static M test_bit(D x, long long bit) {
    const __m256i r = _mm256_set1_epi64x(bit);
    return _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(_mm256_castpd_si256(x), r), r));
  }
  static M ones(D x) { return x; }
  static void store(double* p, D x) { _mm256_store_pd(p, x); }
  static void storeu(double* p, D x) { _mm256_storeu_pd(p, x); }
  // W consecutive 3-vectors (12 doubles at p, lane l at p + 3 l) to and from one register per component:
  // a = (x0 y0 z0 x1), b = (y1 z1 x2 y2), c = (z2 x3 y3 z3) <-> P = (x0 y0 x2 y2), Q = (z0 x1 z2 x3),
  // R = (y1 z1 y3 z3) by 128-bit halves <-> x, y, z by elements.
  static void load3(const double* p, D& x, D& y, D& z) {
    const D a = _mm256_loadu_pd(p), b = _mm256_loadu_pd(p + 4), c = _mm256_loadu_pd(p + 8);
    const D P = _mm256_permute2f128_pd(a, b, 0x30), Q = _mm256_permute2f128_pd(a, c, 0x21);
    const D R = _mm256_permute2f128_pd(b, c, 0x30);
    x = _mm256_shuffle_pd(P, Q, 0b1010);
    y = _mm256_shuffle_pd(P, R, 0b0101);
    z = _mm256_shuffle_pd(Q, R, 0b1010);
  }
  static void store3(double* p, D x, D y, D z) {
    const D P = _mm256_unpacklo_pd(x, y), Q = _mm256_shuffle_pd(z, x, 0b1010), R = _mm256_unpackhi_pd(y, z);
    _mm256_storeu_pd(p, _mm256_permute2f128_pd(P, Q, 0x20));
    _mm256_storeu_pd(p + 4, _mm256_permute2f128_pd(R, P, 0x30));
    _mm256_storeu_pd(p + 8, _mm256_permute2f128_pd(Q, R, 0x31));
  }
  // W consecutive 4-vectors (16 doubles at p, lane l at p + 4 l): a 4 x 4 transpose, its own inverse.
  static void transpose4(D& a, D& b, D& c, D& d) {
    const D t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
    const D t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
    a = _mm256_permute2f128_pd(t0, t2, 0x20);
    b = _mm256_permute2f128_pd(t1, t3, 0x20);
    c = _mm256_permute2f128_pd(t0, t2, 0x31);
    d = _mm256_permute2f128_pd(t1, t3, 0x31);
  }
  static void load4(const double* p, D& x, D& y, D& z, D& w) {
    x = _mm256_loadu_pd(p), y = _mm256_loadu_pd(p + 4), z = _mm256_loadu_pd(p + 8), w = _mm256_loadu_pd(p + 12);
    transpose4(x, y, z, w);
  }
  static void store4(double* p, D x, D y, D z, D w) {
    transpose4(x, y, z, w);
    _mm256_storeu_pd(p, x), _mm256_storeu_pd(p + 4, y), _mm256_storeu_pd(p + 8, z), _mm256_storeu_pd(p + 12, w);
  }
};

}  // namespace
}  // namespace talus::simd
