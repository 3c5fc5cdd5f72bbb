#pragma once
/// The vector law kernel of engine/coulomb_kernel.hpp, written once over a lane type S (4 lanes with AVX2 in
/// coulomb_kernel_avx2.cpp, 8 with AVX-512 in coulomb_kernel_avx512.cpp). Included only by those two units;
/// it includes nothing but plain headers (the argument header says why).
///
/// S provides: W (lanes), D (W doubles), M (a lane mask), I (W 64-bit indices); set1, add, sub, mul, div,
/// sqrt, max, min; lt, gt (ordered), neq (unordered); mand, mor, mandnot (~a & b); blend(a, b, m) = m ? b : a;
/// zero_where(m, x) = m ? +0 : x; keep_where(m, x) = m ? x : +0; bits(m); index(long long[W]); gather(base, I);
/// law(table, laws[W], same); residual(state); ones(x) (lanes with all bits set); store(p, x) (aligned),
/// storeu, loadu; load3, store3 (W consecutive 3-vectors); and, for the run form (4 lanes), transpose4.
/// Every lane does the scalar path's operations in the same order (no FMA: the units are compiled with
/// -ffp-contract=off), so each width is bitwise the scalar path.
#include "engine/coulomb_kernel_args.hpp"
#include "core/simd/vec3.hpp"

namespace talus::engine::detail::lanes {

using namespace ::talus::simd;

// joints::PlaneRotation for an unchanged normal n and a spin with Taylor cos_t, sin_t, applied where `apply`.
template <class S>
inline V3<S> spin(const V3<S>& v, const V3<S>& n, typename S::D cos_t, typename S::D sin_t, typename S::M apply) {
  const typename S::D one = S::set1(1.0), zero = S::set1(0.0);
  const typename S::M turn = S::mor(S::neq(sin_t, zero), S::neq(cos_t, one));
  V3<S> r = blend<S>(v, add<S>(scale<S>(cos_t, v), scale<S>(sin_t, cross<S>(n, v))), turn);
  const typename S::D d = dot<S>(n, r);
  r = sub<S>(r, scale<S>(d, n));
  return blend<S>(v, r, S::mand(apply, nonzero<S>(v)));
}

// The first 8 doubles of the history records of W consecutive slots from `first` (the LinearCoulomb part):
// two rows of four per record, transposed to one register per field. Only the 4-lane type has the transpose.
template <class S>
inline void load_history_run(const double* history, long long first, V3<S>& tau, V3<S>& us, typename S::D& shift,
                             typename S::D& state) {
  static_assert(kHistoryShear == 0 && kHistoryShearDisplacement == 3 && kHistoryNormalShift == 6 && kHistoryState == 7);
  if constexpr (S::W == 4) {
    const double* r = history + kHistoryDoubles * first;
    typename S::D a = S::loadu(r), b = S::loadu(r + kHistoryDoubles), c = S::loadu(r + 2 * kHistoryDoubles),
                  d = S::loadu(r + 3 * kHistoryDoubles);
    S::transpose4(a, b, c, d);
    tau = {a, b, c}, us.x = d;
    a = S::loadu(r + 4), b = S::loadu(r + kHistoryDoubles + 4), c = S::loadu(r + 2 * kHistoryDoubles + 4),
    d = S::loadu(r + 3 * kHistoryDoubles + 4);
    S::transpose4(a, b, c, d);
    us.y = a, us.z = b, shift = c, state = d;
  }
}

// What the kernel writes for W consecutive slots from `first` (a completed run), with contiguous stores; the
// inverse of the run's loads. Only the 4-lane type has the transpose.
template <class S>
inline void store_run(const KeptCoulombArgs& g, long long first, const V3<S>& p, typename S::D overlap,
                      typename S::D drift, const V3<S>& tau, const V3<S>& us, typename S::D shift, typename S::D state,
                      const V3<S>& f, typename S::D normal_force, typename S::D elastic) {
  if constexpr (S::W == 4) {
    S::store3(g.point + 3 * first, p.x, p.y, p.z);
    S::storeu(g.overlap + first, overlap);
    S::storeu(g.drift + first, drift);
    double* r = g.history + kHistoryDoubles * first;
    typename S::D a = tau.x, b = tau.y, c = tau.z, d = us.x;
    S::transpose4(a, b, c, d);
    S::storeu(r, a), S::storeu(r + kHistoryDoubles, b), S::storeu(r + 2 * kHistoryDoubles, c);
    S::storeu(r + 3 * kHistoryDoubles, d);
    a = us.y, b = us.z, c = shift, d = state;
    S::transpose4(a, b, c, d);
    S::storeu(r + 4, a), S::storeu(r + kHistoryDoubles + 4, b), S::storeu(r + 2 * kHistoryDoubles + 4, c);
    S::storeu(r + 3 * kHistoryDoubles + 4, d);
    S::store3(g.force + 3 * first, f.x, f.y, f.z);
    S::storeu(g.normal_force + first, normal_force);
    S::storeu(g.elastic + first, elastic);
  }
}

// The sums over the four lanes of x, y, z and w, each in lane order from lane 0's term, as one register (sum x,
// sum y, sum z, sum w): the order of the gather's scalar sums (ContactModel::gather). Only the 4-lane type.
template <class S>
inline typename S::D lane_sums(typename S::D x, typename S::D y, typename S::D z, typename S::D w) {
  S::transpose4(x, y, z, w);
  return S::add(S::add(S::add(x, y), z), w);
}

// The kernel over the W lanes `s` (lanes past `count` repeat the last one: read, never written). kRun: the
// lanes are one pair's W consecutive slots (see kept_coulomb), read with contiguous loads and broadcasts.
template <class S, bool kRun>
inline unsigned kept_coulomb_lanes(const KeptCoulombArgs& g, const std::size_t (&s)[S::W], int count, double* slip,
                                   double* resultant, double stamp) {
  using D = typename S::D;
  using M = typename S::M;
  constexpr int W = S::W;
  long long ia[W], ib[W], i3a[W], i3b[W], i3s[W], i1s[W], ih[W];
  int law[W];
  bool same = true;
  for (int l = 0; l < W; ++l) {
    ia[l] = g.a[s[l]], ib[l] = g.b[s[l]];
    i1s[l] = static_cast<long long>(s[l]);
    if constexpr (!kRun) {
      i3a[l] = 3 * ia[l], i3b[l] = 3 * ib[l];
      i3s[l] = 3 * i1s[l];
      ih[l] = kHistoryDoubles * i1s[l];
    }
    law[l] = g.law_of[s[l]];
    same = same && law[l] == law[0];
  }
  const D h = S::set1(g.h), half = S::set1(0.5), zero = S::set1(0.0);
  const auto table = [&](const double* t) { return S::law(t, law, same); };
  const auto body3 = [&](const double* base, const long long(&index3)[W], long long body) {
    if constexpr (kRun) return V3<S>{S::set1(base[3 * body]), S::set1(base[3 * body + 1]), S::set1(base[3 * body + 2])};
    else return gather3<S>(base, S::index(index3));
  };
  const auto slot_v3 = [&](const double* base) {
    V3<S> v;
    if constexpr (kRun) S::load3(base + 3 * i1s[0], v.x, v.y, v.z);
    else v = gather3<S>(base, S::index(i3s));
    return v;
  };
  const auto slot_d = [&](const double* base) {
    if constexpr (kRun) return S::loadu(base + i1s[0]);
    else return S::gather(base, S::index(i1s));
  };

  const V3<S> xa = body3(g.position, i3a, ia[0]), xb = body3(g.position, i3b, ib[0]);
  const V3<S> ua = body3(g.velocity, i3a, ia[0]), ub = body3(g.velocity, i3b, ib[0]);
  const V3<S> wa = body3(g.omega, i3a, ia[0]), wb = body3(g.omega, i3b, ib[0]);
  D radii;
  if constexpr (kRun) radii = S::add(S::set1(g.radius[ia[0]]), S::set1(g.radius[ib[0]]));
  else radii = S::add(S::gather(g.radius, S::index(ia)), S::gather(g.radius, S::index(ib)));
  // (w_b - w_a).norm() * 2 * (r_a + r_b)
  const V3<S> dw = sub<S>(wb, wa);
  const D spin_drift = S::mul(S::mul(S::sqrt(dot<S>(dw, dw)), S::set1(2.0)), radii);

  const V3<S> n = slot_v3(g.normal);
  V3<S> p = slot_v3(g.point);
  // Rigid-motion advance of the geometry.
  const V3<S> va = add<S>(ua, cross<S>(wa, sub<S>(p, xa))), vb = add<S>(ub, cross<S>(wb, sub<S>(p, xb)));
  const V3<S> dv = sub<S>(vb, va);
  const D overlap = S::sub(slot_d(g.overlap), S::mul(dot<S>(dv, n), h));
  const D drift = S::add(slot_d(g.drift), S::mul(S::add(S::sqrt(dot<S>(dv, dv)), spin_drift), h));
  p = add<S>(p, scale<S>(h, scale<S>(half, add<S>(va, vb))));
  const V3<S> v_rel = sub<S>(add<S>(ub, cross<S>(wb, sub<S>(p, xb))), add<S>(ua, cross<S>(wa, sub<S>(p, xa))));
  const D twist = S::mul(S::mul(half, h), dot<S>(n, add<S>(wa, wb)));

  // LinearCoulomb::evaluate with normal_old == normal: rotate (a spin about n) when twist != 0.
  V3<S> tau_stored, us_stored;
  D shift, state;
  if constexpr (kRun) {
    load_history_run<S>(g.history, i1s[0], tau_stored, us_stored, shift, state);
  } else {
    const typename S::I hi = S::index(ih);
    tau_stored = gather3<S>(g.history + kHistoryShear, hi);
    us_stored = gather3<S>(g.history + kHistoryShearDisplacement, hi);
    shift = S::gather(g.history + kHistoryNormalShift, hi);
    state = S::gather(g.history + kHistoryState, hi);
  }
  const M residual = S::test_bit(state, kStateResidual);
  const D abs_twist = S::abs(twist);
  const M turned = S::neq(twist, zero);
  M done = S::lt(abs_twist, S::set1(1e-3));  // else std::cos/std::sin: scalar
  const D t2 = S::mul(twist, twist);
  const D cos_t = S::sub(S::set1(1.0), S::mul(t2, S::sub(half, S::mul(t2, S::set1(1.0 / 24.0)))));
  const D sin_t =
      S::mul(twist, S::sub(S::set1(1.0), S::mul(t2, S::sub(S::set1(1.0 / 6.0), S::mul(t2, S::set1(1.0 / 120.0))))));
  const V3<S> tau_old = spin<S>(tau_stored, n, cos_t, sin_t, turned);
  const V3<S> us_old = spin<S>(us_stored, n, cos_t, sin_t, turned);
  // respond(): tangential increment, trial shear, strength.
  const V3<S> si = scale<S>(h, v_rel);
  const V3<S> du = sub<S>(si, scale<S>(dot<S>(n, si), n));
  const V3<S> us_new = add<S>(us_old, du);
  const D area = slot_d(g.area);
  const D kn = table(g.laws.kn), ks = table(g.laws.ks);
  const D tensile = S::blend(table(g.laws.tensile), table(g.laws.tensile_residual), residual);
  const D cohesion = S::blend(table(g.laws.cohesion), table(g.laws.cohesion_residual), residual);
  const D tan_phi = S::blend(table(g.laws.tan_phi), table(g.laws.tan_phi_residual), residual);
  const D sigma = S::mul(kn, S::add(overlap, shift));
  // Tension cut-off (sigma < -T): no force; the stored shear is released. A first opening (peak strength
  // lost) is left to the scalar path.
  const M open = S::lt(sigma, S::sub(zero, tensile));
  const V3<S> trial = sub<S>(tau_old, scale<S>(ks, du));
  const D trial2 = dot<S>(trial, trial);
  const D a = S::sqrt(trial2);
  // std::max(x, y) is (x < y) ? y : x, which is S::max(y, x); std::min(x, y) is S::min(y, x).
  const D cap = S::max(S::add(cohesion, S::mul(sigma, tan_phi)), zero);
  // Sliding at the residual strength without dilation: radial return to the cap.
  const M slide = S::mandnot(open, S::gt(a, cap));
  done = S::mandnot(S::mandnot(residual, S::mor(open, slide)), done);       // peak lost: scalar
  done = S::mandnot(S::mand(slide, S::ones(table(g.laws.dilates))), done);  // dilation: scalar
  const unsigned mask = S::bits(done) & ((1u << count) - 1u);
  if (mask == 0) return 0;
  // The re-detection test of the normal-margin rule on the advanced drift: 2 drift > margin + t (r_a + r_b).
  const unsigned exceeded_mask =
      S::bits(S::gt(S::mul(S::set1(2.0), drift), S::add(slot_d(g.margin), S::mul(S::set1(g.tolerance), radii))));
  // The quantities of sliding and of opening lanes are computed only when some lane slides or opens: each
  // costs divisions, the slowest vector operations, and most batches do neither.
  const unsigned open_mask = S::bits(open), slide_mask = S::bits(slide);
  V3<S> tau = trial;
  D tau2 = trial2, slip_energy = zero, plastic = zero;
  if (slide_mask != 0) {
    tau = blend<S>(trial, scale<S>(S::div(cap, a), trial), slide);
    tau2 = S::blend(trial2, dot<S>(tau, tau), slide);
    // return_dissipation(a, cap, cap, |du|, ks) of the sliding lanes
    const D du_len = S::sqrt(dot<S>(du, du));
    const D slid = S::min(du_len, S::div(S::max(zero, S::sub(a, cap)), ks));
    const D ad = S::max(cap, S::sub(a, S::mul(ks, slid)));
    const D returned = S::add(S::mul(cap, slid), S::div(S::mul(half, S::sub(S::mul(ad, ad), S::mul(cap, cap))), ks));
    slip_energy = S::keep_where(slide, S::mul(area, returned));
    plastic = S::div(S::sub(a, cap), ks);
  }
  if (open_mask != 0) {
    // the energy at the limit, released on opening: 0.5 A (T^2 / kn + |tau_old|^2 / ks)
    const D open_slip =
        S::mul(S::mul(half, area), S::add(S::div(S::mul(tensile, tensile), kn), S::div(dot<S>(tau_old, tau_old), ks)));
    slip_energy = S::blend(slip_energy, open_slip, open);
  }
  const D normal_force = S::zero_where(open, S::mul(sigma, area));
  const V3<S> shear_force = scale<S>(area, tau);
  const D elastic =
      S::zero_where(open, S::mul(S::mul(half, area), S::add(S::div(S::mul(sigma, sigma), kn), S::div(tau2, ks))));
  const V3<S> f = zero_where<S>(open, add<S>(scale<S>(normal_force, n), shear_force));
  const V3<S> tau_kept = zero_where<S>(open, tau);
  if (kRun && mask == (1u << W) - 1u) {
    // The whole run completed: contiguous stores (the history's shift and state written back unchanged).
    store_run<S>(g, i1s[0], p, overlap, drift, tau_kept, us_new, shift, state, f, normal_force, elastic);
    // The four event and test bytes, one 32-bit store each: bit l of a mask spread to byte l (little endian).
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__);
    const auto spread = [](unsigned m) {
      return static_cast<std::uint32_t>((m & 1u) | (m & 2u) << 7 | (m & 4u) << 14 | (m & 8u) << 21);
    };
    const std::uint32_t events = spread(open_mask) * kEventSeparated + spread(slide_mask & ~open_mask) * kEventSlipping;
    const std::uint32_t tests = spread(exceeded_mask);
    __builtin_memcpy(g.events + i1s[0], &events, 4);
    __builtin_memcpy(g.exceeded + i1s[0], &tests, 4);
    if (slide_mask != 0) {
      alignas(64) double plastic_at[W];
      S::store(plastic_at, plastic);
      for (int l = 0; l < W; ++l)
        if (slide_mask >> l & 1u) g.history[kHistoryDoubles * i1s[l] + kHistoryPlasticShear] += plastic_at[l];
    }
    S::storeu(slip, slip_energy);
    // The pair's resultant (engine/coulomb_kernel_args.hpp): the gather's terms, summed here while they are in
    // registers, so that the gather reads one record per pair instead of each slot's force and point.
    if constexpr (W == 4) {
      if (resultant != nullptr) {
        const D magnitude = S::sqrt(dot<S>(f, f));
        const V3<S> ta = cross<S>(sub<S>(p, xa), f), tb = cross<S>(sub<S>(p, xb), f);
        S::storeu(resultant + kResultantForce, lane_sums<S>(f.x, f.y, f.z, magnitude));
        S::storeu(resultant + kResultantTorqueA, lane_sums<S>(ta.x, ta.y, ta.z, zero));
        S::storeu(resultant + kResultantTorqueB, lane_sums<S>(tb.x, tb.y, tb.z, zero));
        resultant[kResultantStamp] = stamp;
      }
    }
    return mask;
  }
  alignas(64) double out[18][W];
  const D rows[18] = {p.x,      p.y,      p.z, overlap, drift, tau_kept.x,   tau_kept.y, tau_kept.z,  us_new.x,
                      us_new.y, us_new.z, f.x, f.y,     f.z,   normal_force, elastic,    slip_energy, plastic};
  for (int row = 0; row < 18; ++row) S::store(out[row], rows[row]);
  for (int l = 0; l < count; ++l) {
    if (!(mask >> l & 1u)) continue;
    const std::size_t sl = s[l];
    double* pt = g.point + 3 * sl;
    pt[0] = out[0][l], pt[1] = out[1][l], pt[2] = out[2][l];
    g.overlap[sl] = out[3][l];
    g.drift[sl] = out[4][l];
    double* hs = g.history + kHistoryDoubles * static_cast<long long>(sl);
    hs[kHistoryShear] = out[5][l], hs[kHistoryShear + 1] = out[6][l], hs[kHistoryShear + 2] = out[7][l];
    hs[kHistoryShearDisplacement] = out[8][l], hs[kHistoryShearDisplacement + 1] = out[9][l];
    hs[kHistoryShearDisplacement + 2] = out[10][l];
    double* fs = g.force + 3 * sl;
    fs[0] = out[11][l], fs[1] = out[12][l], fs[2] = out[13][l];
    g.normal_force[sl] = out[14][l];
    g.elastic[sl] = out[15][l];
    g.events[sl] = (open_mask >> l & 1u) ? kEventSeparated : (slide_mask >> l & 1u) ? kEventSlipping : 0;
    g.exceeded[sl] = static_cast<std::uint8_t>(exceeded_mask >> l & 1u);
    if (slide_mask >> l & 1u) hs[kHistoryPlasticShear] += out[17][l];
    slip[l] = out[16][l];
  }
  return mask;
}

template <class S>
inline unsigned kept_coulomb(const KeptCoulombArgs& g, const std::size_t* slots, int count, double* slip) {
  constexpr int W = S::W;
  // The indices are built in registers from scalar loads: the caller has just stored `slots` one by one, and a
  // vector load of them would wait for the stores (a failed store forwarding, 8 % of the kernel).
  std::size_t s[W];
  for (int l = 0; l < W; ++l) s[l] = slots[l < count ? l : count - 1];
  if constexpr (W == 4) {
    // One pair's W consecutive slots (a face-face pair of four on AVX2, the common batch: the caller gives such
    // a pair a batch of its own): the slot arrays are read with contiguous loads and the blocks' with
    // broadcasts, instead of gathers, which cost four loads and three inserts each on AVX2. Same values.
    bool run = count == W;
    for (int l = 1; l < W && run; ++l) run = s[l] == s[0] + l && g.a[s[l]] == g.a[s[0]] && g.b[s[l]] == g.b[s[0]];
    if (run) return kept_coulomb_lanes<S, true>(g, s, count, slip, nullptr, 0.0);
  }
  return kept_coulomb_lanes<S, false>(g, s, count, slip, nullptr, 0.0);
}

// The run form for a caller that knows its four slots from `first` are one pair's (kept_coulomb_run_avx2).
template <class S>
inline unsigned kept_coulomb_run(const KeptCoulombArgs& g, std::size_t first, double* slip, double* resultant,
                                 double stamp) {
  static_assert(S::W == 4);
  const std::size_t s[4] = {first, first + 1, first + 2, first + 3};
  return kept_coulomb_lanes<S, true>(g, s, 4, slip, resultant, stamp);
}

}  // namespace talus::engine::detail::lanes
