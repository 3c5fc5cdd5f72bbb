#pragma once
/// The vector kernel of engine/contact_kernel.hpp, written once over a lane type S (4 lanes with AVX2 in
/// contact_kernel_avx2.cpp, 8 with AVX-512 in contact_kernel_avx512.cpp) and a law's lane form L (the one law
/// with a vector form: joints::LinearCoulombLanes<S>). The engine's part is the relative-motion update of the
/// kept geometry, the re-detection test and the force sums; the law's part (stress update, strength, history)
/// is L's. Included only by those two units; it includes nothing but plain headers (core/simd/avx2.hpp says why).
///
/// L provides: Laws (its parameter view); step<kRun>(laws, law[W], same, history, slots, n, twist, shear
/// increment, overlap, area, count mask, out), which completes the lanes in its case, writes their history and
/// hands their forces, energies and event masks to `out` (joints/linear_coulomb_lanes.hpp); events(separated,
/// slipping, lane). Every lane does the scalar path's operations in the same order (no FMA: the units are
/// compiled with -ffp-contract=off), so each width is bitwise the scalar path.
#include "core/simd/vec3.hpp"
#include "engine/contact_kernel_args.hpp"

namespace talus::engine::detail {

using simd::V3;

// The engine's stores of W consecutive slots from `first` (a completed run), with contiguous stores.
template <class S>
[[gnu::always_inline]] inline void store_run(const KeptContactArgs& g, long long first, const V3<S>& p,
                                             typename S::D overlap, typename S::D drift, const V3<S>& f,
                                             typename S::D normal_force, typename S::D elastic) {
  S::store3(g.point + 3 * first, p.x, p.y, p.z);
  S::storeu(g.overlap + first, overlap);
  S::storeu(g.drift + first, drift);
  S::store3(g.force + 3 * first, f.x, f.y, f.z);
  S::storeu(g.normal_force + first, normal_force);
  S::storeu(g.elastic + first, elastic);
}

// The sums over the four lanes of x, y, z and w, each in lane order from lane 0's term, as one register (sum x,
// sum y, sum z, sum w): the order of the gather's scalar sums (ContactGather). Only the 4-lane type.
template <class S>
[[gnu::always_inline]] inline typename S::D lane_sums(typename S::D x, typename S::D y, typename S::D z,
                                                      typename S::D w) {
  S::transpose4(x, y, z, w);
  return S::add(S::add(S::add(x, y), z), w);
}

// Bit l of a 4-lane mask spread to byte l of a 32-bit word (little endian).
inline std::uint32_t spread4(unsigned m) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__);
  return static_cast<std::uint32_t>((m & 1u) | (m & 2u) << 7 | (m & 4u) << 14 | (m & 8u) << 21);
}

// The pair's resultant (engine/contact_kernel_args.hpp) of the forces f at the points p of a run of 4: the gather's
// terms, summed here while they are in registers, so that the gather reads one record per pair instead of each
// slot's force and point. Only the 4-lane type.
template <class S>
[[gnu::always_inline]] inline void store_resultant(double* resultant, double stamp, const V3<S>& f, const V3<S>& p,
                                                   const V3<S>& xa, const V3<S>& xb) {
  const typename S::D magnitude = S::sqrt(simd::dot<S>(f, f)), zero = S::set1(0.0);
  const V3<S> ta = simd::cross<S>(simd::sub<S>(p, xa), f), tb = simd::cross<S>(simd::sub<S>(p, xb), f);
  S::storeu(resultant + kResultantForce, lane_sums<S>(f.x, f.y, f.z, magnitude));
  S::storeu(resultant + kResultantTorqueA, lane_sums<S>(ta.x, ta.y, ta.z, zero));
  S::storeu(resultant + kResultantTorqueB, lane_sums<S>(tb.x, tb.y, tb.z, zero));
  resultant[kResultantStamp] = stamp;
}

// The engine's stores of the lanes `mask` of slots `s` one by one: point, overlap, drift, force, normal force,
// elastic energy, the event bits (L's), the re-detection test and the slip dissipation (into slip[l]).
template <class S, class L>
[[gnu::always_inline]] inline void store_lanes(const KeptContactArgs& g, const std::size_t (&s)[S::W], int count,
                                               unsigned mask, const V3<S>& p, typename S::D overlap,
                                               typename S::D drift, const V3<S>& f, typename S::D normal_force,
                                               typename S::D elastic, typename S::D slip_energy, unsigned separated,
                                               unsigned slipping, unsigned exceeded, double* slip) {
  constexpr int W = S::W;
  alignas(64) double out[11][W];
  const typename S::D rows[11] = {p.x, p.y, p.z, overlap, drift, f.x, f.y, f.z, normal_force, elastic, slip_energy};
  for (int row = 0; row < 11; ++row) S::store(out[row], rows[row]);
  for (int l = 0; l < count; ++l) {
    if (!(mask >> l & 1u)) continue;
    const std::size_t sl = s[l];
    double* pt = g.point + 3 * sl;
    pt[0] = out[0][l], pt[1] = out[1][l], pt[2] = out[2][l];
    g.overlap[sl] = out[3][l];
    g.drift[sl] = out[4][l];
    double* fs = g.force + 3 * sl;
    fs[0] = out[5][l], fs[1] = out[6][l], fs[2] = out[7][l];
    g.normal_force[sl] = out[8][l];
    g.elastic[sl] = out[9][l];
    g.events[sl] = L::events(separated, slipping, l);
    g.exceeded[sl] = static_cast<std::uint8_t>(exceeded >> l & 1u);
    slip[l] = out[10][l];
  }
}

// The kernel over the W lanes `s` (lanes past `count` repeat the last one: read, never written). kRun: the
// lanes are one pair's W consecutive slots (see kept_contact), read with contiguous loads and broadcasts.
template <class S, class L, bool kRun>
inline unsigned kept_contact_lanes(const KeptContactArgs& g, const typename L::Laws& laws, const std::size_t (&s)[S::W],
                                   int count, double* slip, double* resultant, double stamp) {
  using D = typename S::D;
  constexpr int W = S::W;
  long long ia[W], ib[W], i3a[W], i3b[W], i3s[W], i1s[W];
  int law[W];
  bool same = true;
  for (int l = 0; l < W; ++l) {
    ia[l] = g.a[s[l]], ib[l] = g.b[s[l]];
    i1s[l] = static_cast<long long>(s[l]);
    if constexpr (!kRun) {
      i3a[l] = 3 * ia[l], i3b[l] = 3 * ib[l];
      i3s[l] = 3 * i1s[l];
    }
    law[l] = g.law_of[s[l]];
    same = same && law[l] == law[0];
  }
  const D h = S::set1(g.h), half = S::set1(0.5);
  const auto body3 = [&](const double* base, const long long(&index3)[W], long long body) {
    if constexpr (kRun) return V3<S>{S::set1(base[3 * body]), S::set1(base[3 * body + 1]), S::set1(base[3 * body + 2])};
    else return simd::gather3<S>(base, S::index(index3));
  };
  const auto slot_v3 = [&](const double* base) {
    V3<S> v;
    if constexpr (kRun) S::load3(base + 3 * i1s[0], v.x, v.y, v.z);
    else v = simd::gather3<S>(base, S::index(i3s));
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
  const V3<S> dw = simd::sub<S>(wb, wa);
  const D spin_drift = S::mul(S::mul(S::sqrt(simd::dot<S>(dw, dw)), S::set1(2.0)), radii);

  const V3<S> n = slot_v3(g.normal);
  V3<S> p = slot_v3(g.point);
  // Rigid-motion advance of the geometry.
  const V3<S> va = simd::add<S>(ua, simd::cross<S>(wa, simd::sub<S>(p, xa)));
  const V3<S> vb = simd::add<S>(ub, simd::cross<S>(wb, simd::sub<S>(p, xb)));
  const V3<S> dv = simd::sub<S>(vb, va);
  const D overlap = S::sub(slot_d(g.overlap), S::mul(simd::dot<S>(dv, n), h));
  const D drift = S::add(slot_d(g.drift), S::mul(S::add(S::sqrt(simd::dot<S>(dv, dv)), spin_drift), h));
  p = simd::add<S>(p, simd::scale<S>(h, simd::scale<S>(half, simd::add<S>(va, vb))));
  const V3<S> v_rel = simd::sub<S>(simd::add<S>(ub, simd::cross<S>(wb, simd::sub<S>(p, xb))),
                                   simd::add<S>(ua, simd::cross<S>(wa, simd::sub<S>(p, xa))));
  const D twist = S::mul(S::mul(half, h), simd::dot<S>(n, simd::add<S>(wa, wb)));

  // The law at the moved point; its stores of the completed lanes are the law's (the history), then these.
  // The re-detection test of the normal-margin rule on the advanced drift: 2 drift > margin + t (r_a + r_b).
  const unsigned exceeded_mask =
      S::bits(S::gt(S::mul(S::set1(2.0), drift), S::add(slot_d(g.margin), S::mul(S::set1(g.tolerance), radii))));
  const auto store = [&](unsigned mask, D normal_force, const V3<S>& shear_force, D elastic, D slip_energy,
                         unsigned separated, unsigned slipping) {
    const V3<S> f = simd::add<S>(simd::scale<S>(normal_force, n), shear_force);
    if constexpr (kRun) {
      if (mask == (1u << W) - 1u) {
        // The whole run completed: contiguous stores, and the four event and test bytes one 32-bit store each.
        store_run<S>(g, i1s[0], p, overlap, drift, f, normal_force, elastic);
        const std::uint32_t events = spread4(separated) * joints::kSeparated +
            spread4(slipping & ~separated) * joints::kSlipping,
                            tests = spread4(exceeded_mask);
        __builtin_memcpy(g.events + i1s[0], &events, 4);
        __builtin_memcpy(g.exceeded + i1s[0], &tests, 4);
        S::storeu(slip, slip_energy);
        if (resultant != nullptr) store_resultant<S>(resultant, stamp, f, p, xa, xb);
        return;
      }
    }
    store_lanes<S, L>(g, s, count, mask, p, overlap, drift, f, normal_force, elastic, slip_energy, separated, slipping,
                      exceeded_mask, slip);
  };
  return L::template step<kRun>(laws, law, same, g.history, i1s, n, twist, simd::scale<S>(h, v_rel), overlap,
                                slot_d(g.area), (1u << count) - 1u, store);
}

template <class S, class L>
inline unsigned kept_contact(const KeptContactArgs& g, const typename L::Laws& laws, const std::size_t* slots,
                             int count, double* slip) {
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
    if (run) return kept_contact_lanes<S, L, true>(g, laws, s, count, slip, nullptr, 0.0);
  }
  return kept_contact_lanes<S, L, false>(g, laws, s, count, slip, nullptr, 0.0);
}

// The run form for a caller that knows its four slots from `first` are one pair's (kept_coulomb_run_avx2).
template <class S, class L>
inline unsigned kept_contact_run(const KeptContactArgs& g, const typename L::Laws& laws, std::size_t first,
                                 double* slip, double* resultant, double stamp) {
  static_assert(S::W == 4);
  const std::size_t s[4] = {first, first + 1, first + 2, first + 3};
  return kept_contact_lanes<S, L, true>(g, laws, s, 4, slip, resultant, stamp);
}

}  // namespace talus::engine::detail
