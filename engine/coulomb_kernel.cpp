#include "engine/coulomb_kernel.hpp"

#include <immintrin.h>

#include <cstddef>
#include <cstring>
#include <variant>

namespace talus::engine::detail {

// The kernel gathers the first line of a history record as doubles 0..7.
static_assert(offsetof(joints::ContactHistory, shear) == 0 && offsetof(joints::ContactHistory, shear_displacement) == 24);
static_assert(offsetof(joints::ContactHistory, normal_shift) == 48 && offsetof(joints::ContactHistory, state) == 56);

CoulombTable::CoulombTable(const std::vector<joints::JointLaw>& laws) {
  const std::size_t n = laws.size();
  for (auto* v : {&kn, &ks, &tan_phi, &tan_phi_residual, &cohesion, &cohesion_residual, &tensile, &tensile_residual})
    v->assign(n, 0.0);
  dilates.assign(n, 0.0);
  is_coulomb.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto* law = std::get_if<joints::LinearCoulomb>(&laws[i]);
    if (!law) continue;
    const joints::LinearCoulomb::Params& p = law->params();
    is_coulomb[i] = 1;
    kn[i] = p.normal_stiffness;
    ks[i] = p.shear_stiffness;
    tan_phi[i] = law->tan_friction();
    tan_phi_residual[i] = law->tan_residual_friction();
    cohesion[i] = p.cohesion;
    cohesion_residual[i] = p.residual_cohesion;
    tensile[i] = p.tensile_strength;
    tensile_residual[i] = p.residual_tensile_strength;
    if (law->tan_dilation() > 0.0) {
      const std::uint64_t ones = ~std::uint64_t{0};
      std::memcpy(&dilates[i], &ones, sizeof ones);
    }
  }
}

bool kept_coulomb_kernel_available() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

namespace {

// Four lanes of a 3-vector. Every helper does, per lane, the operations of the Eigen expression it stands
// for in the same order: cross (a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0), dot ((a0 b0 + a1 b1) + a2 b2).
struct V3 {
  __m256d x, y, z;
};

#define TALUS_AVX2 __attribute__((target("avx2"), always_inline)) inline

TALUS_AVX2 V3 add(const V3& a, const V3& b) { return {_mm256_add_pd(a.x, b.x), _mm256_add_pd(a.y, b.y), _mm256_add_pd(a.z, b.z)}; }
TALUS_AVX2 V3 sub(const V3& a, const V3& b) { return {_mm256_sub_pd(a.x, b.x), _mm256_sub_pd(a.y, b.y), _mm256_sub_pd(a.z, b.z)}; }
TALUS_AVX2 V3 scale(__m256d s, const V3& a) { return {_mm256_mul_pd(s, a.x), _mm256_mul_pd(s, a.y), _mm256_mul_pd(s, a.z)}; }
TALUS_AVX2 V3 cross(const V3& a, const V3& b) {
  return {_mm256_sub_pd(_mm256_mul_pd(a.y, b.z), _mm256_mul_pd(a.z, b.y)),
          _mm256_sub_pd(_mm256_mul_pd(a.z, b.x), _mm256_mul_pd(a.x, b.z)),
          _mm256_sub_pd(_mm256_mul_pd(a.x, b.y), _mm256_mul_pd(a.y, b.x))};
}
TALUS_AVX2 __m256d dot(const V3& a, const V3& b) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a.x, b.x), _mm256_mul_pd(a.y, b.y)), _mm256_mul_pd(a.z, b.z));
}
TALUS_AVX2 V3 blend(const V3& a, const V3& b, __m256d mask) {  // mask ? b : a
  return {_mm256_blendv_pd(a.x, b.x, mask), _mm256_blendv_pd(a.y, b.y, mask), _mm256_blendv_pd(a.z, b.z, mask)};
}
// The masked forms: GCC 12 warns that the unmasked ones read an undefined source (-Wuninitialized).
TALUS_AVX2 __m256d gather(const double* base, __m256i index) {
  return _mm256_mask_i64gather_pd(_mm256_setzero_pd(), base, index, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
}
TALUS_AVX2 V3 gather3(const double* base, __m256i index3) {
  return {gather(base, index3), gather(base + 1, index3), gather(base + 2, index3)};
}
// The law indices of the four lanes; most batches have one law for all four, read with a broadcast.
struct Laws {
  __m128i index;
  int first;
  bool same;
};
TALUS_AVX2 __m256d law_gather(const Laws& law, const std::vector<double>& table) {
  if (law.same) return _mm256_broadcast_sd(table.data() + law.first);
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), table.data(), law.index, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
}
TALUS_AVX2 __m256d nonzero(const V3& a) {
  const __m256d zero = _mm256_setzero_pd();
  return _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(a.x, zero, _CMP_NEQ_UQ), _mm256_cmp_pd(a.y, zero, _CMP_NEQ_UQ)),
                      _mm256_cmp_pd(a.z, zero, _CMP_NEQ_UQ));
}
// joints::PlaneRotation for an unchanged normal n and a spin with Taylor cos_t, sin_t, applied where `apply`.
TALUS_AVX2 V3 spin(const V3& v, const V3& n, __m256d cos_t, __m256d sin_t, __m256d apply) {
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d turn = _mm256_or_pd(_mm256_cmp_pd(sin_t, zero, _CMP_NEQ_UQ), _mm256_cmp_pd(cos_t, one, _CMP_NEQ_UQ));
  V3 r = blend(v, add(scale(cos_t, v), scale(sin_t, cross(n, v))), turn);
  const __m256d d = dot(n, r);
  r = sub(r, scale(d, n));
  return blend(v, r, _mm256_and_pd(apply, nonzero(v)));
}

}  // namespace

__attribute__((target("avx2"))) unsigned kept_coulomb_avx2(const KeptCoulombArgs& g, const std::size_t slots[4], double slip[4]) {
  // The indices are built in registers from scalar loads: the caller has just stored `slots` one by one,
  // and a 32-byte load of them would wait for the stores (a failed store forwarding, 8 % of the kernel).
  const std::size_t s0 = slots[0], s1 = slots[1], s2 = slots[2], s3 = slots[3];
  const long long a0 = g.a[s0], a1 = g.a[s1], a2 = g.a[s2], a3 = g.a[s3];
  const long long b0 = g.b[s0], b1 = g.b[s1], b2 = g.b[s2], b3 = g.b[s3];
  const auto ll = [](std::size_t v) { return static_cast<long long>(v); };
  const long long record = static_cast<long long>(sizeof(joints::ContactHistory) / sizeof(double));
  const __m256i va_i = _mm256_set_epi64x(3 * a3, 3 * a2, 3 * a1, 3 * a0);
  const __m256i vb_i = _mm256_set_epi64x(3 * b3, 3 * b2, 3 * b1, 3 * b0);
  const __m256i slot3 = _mm256_set_epi64x(3 * ll(s3), 3 * ll(s2), 3 * ll(s1), 3 * ll(s0));
  const __m256i slot1 = _mm256_set_epi64x(ll(s3), ll(s2), ll(s1), ll(s0));
  const __m256i hi = _mm256_set_epi64x(record * ll(s3), record * ll(s2), record * ll(s1), record * ll(s0));
  const int l0 = g.law_of[s0], l1 = g.law_of[s1], l2 = g.law_of[s2], l3 = g.law_of[s3];
  const Laws li{_mm_set_epi32(l3, l2, l1, l0), l0, l0 == l1 && l0 == l2 && l0 == l3};
  const __m256i ra = _mm256_set_epi64x(a3, a2, a1, a0), rb = _mm256_set_epi64x(b3, b2, b1, b0);
  const __m256d h = _mm256_set1_pd(g.h), half = _mm256_set1_pd(0.5), zero = _mm256_setzero_pd();

  const V3 xa = gather3(g.position, va_i), xb = gather3(g.position, vb_i);
  const V3 ua = gather3(g.velocity, va_i), ub = gather3(g.velocity, vb_i);
  const V3 wa = gather3(g.omega, va_i), wb = gather3(g.omega, vb_i);
  const __m256d radii = _mm256_add_pd(gather(g.radius, ra), gather(g.radius, rb));
  // (w_b - w_a).norm() * 2 * (r_a + r_b)
  const V3 dw = sub(wb, wa);
  const __m256d spin_drift = _mm256_mul_pd(_mm256_mul_pd(_mm256_sqrt_pd(dot(dw, dw)), _mm256_set1_pd(2.0)), radii);

  const V3 n = gather3(g.normal, slot3);
  V3 p = gather3(g.point, slot3);
  // Rigid-motion advance of the geometry.
  const V3 va = add(ua, cross(wa, sub(p, xa))), vb = add(ub, cross(wb, sub(p, xb)));
  const V3 dv = sub(vb, va);
  const __m256d overlap = _mm256_sub_pd(gather(g.overlap, slot1), _mm256_mul_pd(dot(dv, n), h));
  const __m256d drift = _mm256_add_pd(gather(g.drift, slot1), _mm256_mul_pd(_mm256_add_pd(_mm256_sqrt_pd(dot(dv, dv)), spin_drift), h));
  p = add(p, scale(h, scale(half, add(va, vb))));
  const V3 v_rel = sub(add(ub, cross(wb, sub(p, xb))), add(ua, cross(wa, sub(p, xa))));
  const __m256d twist = _mm256_mul_pd(_mm256_mul_pd(half, h), dot(n, add(wa, wb)));

  // LinearCoulomb::evaluate with normal_old == normal: rotate (a spin about n) when twist != 0.
  const double* hist = reinterpret_cast<const double*>(g.history);
  const V3 tau_stored = gather3(hist + offsetof(joints::ContactHistory, shear) / sizeof(double), hi);
  const V3 us_stored = gather3(hist + offsetof(joints::ContactHistory, shear_displacement) / sizeof(double), hi);
  const __m256d shift = gather(hist + offsetof(joints::ContactHistory, normal_shift) / sizeof(double), hi);
  const __m256i state = _mm256_castpd_si256(gather(hist + offsetof(joints::ContactHistory, state) / sizeof(double), hi));
  const __m256d residual =
      _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(state, _mm256_set1_epi64x(joints::kResidual)), _mm256_set1_epi64x(joints::kResidual)));
  const __m256d abs_twist = _mm256_andnot_pd(_mm256_set1_pd(-0.0), twist);
  const __m256d turned = _mm256_cmp_pd(twist, zero, _CMP_NEQ_UQ);
  __m256d done = _mm256_cmp_pd(abs_twist, _mm256_set1_pd(1e-3), _CMP_LT_OQ);  // else std::cos/std::sin: scalar
  const __m256d t2 = _mm256_mul_pd(twist, twist);
  const __m256d cos_t = _mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(t2, _mm256_sub_pd(half, _mm256_mul_pd(t2, _mm256_set1_pd(1.0 / 24.0)))));
  const __m256d sin_t = _mm256_mul_pd(
      twist, _mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(t2, _mm256_sub_pd(_mm256_set1_pd(1.0 / 6.0), _mm256_mul_pd(t2, _mm256_set1_pd(1.0 / 120.0))))));
  const V3 tau_old = spin(tau_stored, n, cos_t, sin_t, turned);
  const V3 us_old = spin(us_stored, n, cos_t, sin_t, turned);
  // respond(): tangential increment, trial shear, strength.
  const V3 si = scale(h, v_rel);
  const V3 du = sub(si, scale(dot(n, si), n));
  const V3 us_new = add(us_old, du);
  const __m256d area = gather(g.area, slot1);
  const __m256d kn = law_gather(li, g.table->kn), ks = law_gather(li, g.table->ks);
  const __m256d tensile = _mm256_blendv_pd(law_gather(li, g.table->tensile), law_gather(li, g.table->tensile_residual), residual);
  const __m256d cohesion = _mm256_blendv_pd(law_gather(li, g.table->cohesion), law_gather(li, g.table->cohesion_residual), residual);
  const __m256d tan_phi = _mm256_blendv_pd(law_gather(li, g.table->tan_phi), law_gather(li, g.table->tan_phi_residual), residual);
  const __m256d sigma = _mm256_mul_pd(kn, _mm256_add_pd(overlap, shift));
  // Tension cut-off (sigma < -T): no force; the stored shear is released. A first opening (peak strength
  // lost) is left to the scalar path.
  const __m256d open = _mm256_cmp_pd(sigma, _mm256_sub_pd(zero, tensile), _CMP_LT_OQ);
  const V3 trial = sub(tau_old, scale(ks, du));
  const __m256d trial2 = dot(trial, trial);
  const __m256d a = _mm256_sqrt_pd(trial2);
  // std::max(x, y) is (x < y) ? y : x, which is _mm256_max_pd(y, x); std::min(x, y) is _mm256_min_pd(y, x).
  const __m256d cap = _mm256_max_pd(_mm256_add_pd(cohesion, _mm256_mul_pd(sigma, tan_phi)), zero);
  // Sliding at the residual strength without dilation: radial return to the cap.
  const __m256d slide = _mm256_andnot_pd(open, _mm256_cmp_pd(a, cap, _CMP_GT_OQ));
  done = _mm256_andnot_pd(_mm256_andnot_pd(residual, _mm256_or_pd(open, slide)), done);  // peak lost: scalar
  done = _mm256_andnot_pd(_mm256_and_pd(slide, law_gather(li, g.table->dilates)), done);  // dilation: scalar
  const unsigned mask = static_cast<unsigned>(_mm256_movemask_pd(done));
  if (mask == 0) return 0;
  const V3 tau = blend(trial, scale(_mm256_div_pd(cap, a), trial), slide);
  const __m256d tau2 = _mm256_blendv_pd(trial2, dot(tau, tau), slide);
  // return_dissipation(a, cap, cap, |du|, ks) of the sliding lanes
  const __m256d du_len = _mm256_sqrt_pd(dot(du, du));
  const __m256d slid = _mm256_min_pd(du_len, _mm256_div_pd(_mm256_max_pd(zero, _mm256_sub_pd(a, cap)), ks));
  const __m256d ad = _mm256_max_pd(cap, _mm256_sub_pd(a, _mm256_mul_pd(ks, slid)));
  const __m256d returned = _mm256_add_pd(
      _mm256_mul_pd(cap, slid), _mm256_div_pd(_mm256_mul_pd(half, _mm256_sub_pd(_mm256_mul_pd(ad, ad), _mm256_mul_pd(cap, cap))), ks));
  const __m256d slide_slip = _mm256_mul_pd(area, returned);
  const __m256d plastic = _mm256_div_pd(_mm256_sub_pd(a, cap), ks);
  // the energy at the limit, released on opening: 0.5 A (T^2 / kn + |tau_old|^2 / ks)
  const __m256d open_slip = _mm256_mul_pd(
      _mm256_mul_pd(half, area), _mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(tensile, tensile), kn), _mm256_div_pd(dot(tau_old, tau_old), ks)));
  const __m256d normal_force = _mm256_andnot_pd(open, _mm256_mul_pd(sigma, area));
  const V3 shear_force = scale(area, tau);
  const __m256d elastic = _mm256_andnot_pd(
      open, _mm256_mul_pd(_mm256_mul_pd(half, area),
                          _mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(sigma, sigma), kn), _mm256_div_pd(tau2, ks))));
  const V3 f_closed = add(scale(normal_force, n), shear_force);
  const V3 f = {_mm256_andnot_pd(open, f_closed.x), _mm256_andnot_pd(open, f_closed.y), _mm256_andnot_pd(open, f_closed.z)};
  const V3 tau_kept = {_mm256_andnot_pd(open, tau.x), _mm256_andnot_pd(open, tau.y), _mm256_andnot_pd(open, tau.z)};
  const __m256d slip_energy = _mm256_blendv_pd(_mm256_and_pd(slide, slide_slip), open_slip, open);
  const unsigned open_mask = static_cast<unsigned>(_mm256_movemask_pd(open));
  const unsigned slide_mask = static_cast<unsigned>(_mm256_movemask_pd(slide));
  alignas(32) double slip_out[4], plastic_out[4];
  _mm256_store_pd(slip_out, slip_energy);
  _mm256_store_pd(plastic_out, plastic);
  alignas(32) double out[16][4];
  const __m256d rows[16] = {p.x,     p.y,     p.z,      overlap,  drift, tau_kept.x, tau_kept.y, tau_kept.z,
                            us_new.x, us_new.y, us_new.z, f.x,      f.y,   f.z,     normal_force, elastic};
  for (int row = 0; row < 16; ++row) _mm256_store_pd(out[row], rows[row]);
  for (int l = 0; l < 4; ++l) {
    if (!(mask >> l & 1u)) continue;
    const std::size_t s = slots[l];
    double* pt = g.point + 3 * s;
    pt[0] = out[0][l], pt[1] = out[1][l], pt[2] = out[2][l];
    g.overlap[s] = out[3][l];
    g.drift[s] = out[4][l];
    joints::ContactHistory& hs = g.history[s];
    hs.shear = {out[5][l], out[6][l], out[7][l]};
    hs.shear_displacement = {out[8][l], out[9][l], out[10][l]};
    double* fs = g.force + 3 * s;
    fs[0] = out[11][l], fs[1] = out[12][l], fs[2] = out[13][l];
    g.normal_force[s] = out[14][l];
    g.elastic[s] = out[15][l];
    g.events[s] = (open_mask >> l & 1u) ? joints::kSeparated : (slide_mask >> l & 1u) ? joints::kSlipping : 0;
    if (slide_mask >> l & 1u) hs.plastic_shear += plastic_out[l];
    slip[l] = slip_out[l];
  }
  return mask;
}

}  // namespace talus::engine::detail
