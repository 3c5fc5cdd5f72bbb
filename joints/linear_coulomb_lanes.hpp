#pragma once
/// The vector form of LinearCoulomb (joints/linear_coulomb.hpp): its step for W sub-contacts at once over a
/// lane type S (core/simd/avx2.hpp, core/simd/avx512.hpp), for the common case of a kept sub-contact whose
/// normal did not change: the plane spin of the stored shear, the stress update, the tension cut-off and the
/// radial return at a residual strength, the slip dissipation and the history. Every lane does
/// LinearCoulomb::evaluate's operations in the same order (no FMA: the units that instantiate it are compiled
/// with -ffp-contract=off), so the results are bitwise those of the scalar law. A lane that leaves the
/// common case is reported, not completed, and the caller steps it with the scalar law: a strength drop from
/// the peak, slip with dilation, a spin of 1e-3 rad or more (std::cos and std::sin instead of the Taylor
/// polynomials).
///
/// The engine's vector kernel (engine/contact_kernel_lanes.hpp) calls it between its relative-motion update
/// and its force sums; test: tests/engine/test_coulomb_kernel.cpp (bitwise against the scalar law).
/// A plain header: only the kernel units include it (core/simd/avx2.hpp says why).
#include <cstdint>

#include "core/simd/vec3.hpp"
#include "joints/contact_history.hpp"

namespace talus::joints {

/// The LinearCoulomb parameters of a law table, by law index (LinearCoulombTable's arrays; entries of other
/// laws are unused).
struct LinearCoulombLaws {
  const double *kn, *ks;                       ///< [Pa/m]
  const double *tan_phi, *tan_phi_residual;    ///< [-]
  const double *cohesion, *cohesion_residual;  ///< [Pa]
  const double *tensile, *tensile_residual;    ///< [Pa]
  const double* dilates;                       ///< all bits set if tan(psi) > 0 (a slip mask), else 0
};

template <class S>
struct LinearCoulombLanes {
  static constexpr int W = S::W;
  using D = typename S::D;
  using M = typename S::M;
  using V = simd::V3<S>;
  using Laws = LinearCoulombLaws;

  /// The ContactEvent bits of lane l from the event masks `separated` and `slipping` of a step.
  [[gnu::always_inline]] static std::uint8_t events(unsigned separated, unsigned slipping, int l) {
    return (separated >> l & 1u) ? kSeparated : (slipping >> l & 1u) ? kSlipping : 0;
  }

  /// LinearCoulomb::evaluate with normal_old == normal for the W sub-contacts whose history records are
  /// `slot[l]` of `history` (ContactHistory records as doubles; kRun: the W consecutive records from slot[0],
  /// read and written with contiguous loads and stores, 4 lanes only): `law` the law index of each lane (`same`:
  /// all equal), `n` the normal, `twist` the plane spin [rad], `shear_increment` the relative displacement of the
  /// step [m], `overlap` [m], `area` [m^2]. Completes the lanes of `count_mask` in the kernel's case and returns
  /// their mask (0: nothing written); for those it writes the history, then calls
  ///   out(mask, normal_force [N], shear_force [N], elastic [J], slip [J], separated, slipping)
  /// with the force on B (+0 where open) and the event masks, for the caller's stores. One function, so that its
  /// intermediate lanes stay in registers.
  template <bool kRun, class Out>
  [[gnu::always_inline]] static unsigned step(const Laws& laws, const int (&law)[W], bool same, double* history,
                                              const long long (&slot)[W], const V& n, D twist, const V& shear_increment,
                                              D overlap, D area, unsigned count_mask, Out&& out) {
    const D half = S::set1(0.5), zero = S::set1(0.0);
    const auto table = [&](const double* t) { return S::law(t, law, same); };
    V tau_stored, us_stored;
    D shift, state;
    load<kRun>(history, slot, tau_stored, us_stored, shift, state);
    const M residual = S::test_bit(state, kResidual);
    // The spin about n (PlaneRotation with an unchanged normal), by the Taylor polynomials of
    // small_angle_cos_sin; a larger spin is the scalar law's (std::cos and std::sin).
    const M turned = S::neq(twist, zero);
    M done = S::lt(S::abs(twist), S::set1(1e-3));
    const D t2 = S::mul(twist, twist);
    const D cos_t = S::sub(S::set1(1.0), S::mul(t2, S::sub(half, S::mul(t2, S::set1(1.0 / 24.0)))));
    const D sin_t =
        S::mul(twist, S::sub(S::set1(1.0), S::mul(t2, S::sub(S::set1(1.0 / 6.0), S::mul(t2, S::set1(1.0 / 120.0))))));
    const V tau_old = spin(tau_stored, n, cos_t, sin_t, turned);
    const V us_old = spin(us_stored, n, cos_t, sin_t, turned);
    // respond(): tangential increment, trial shear, strength.
    const V du = simd::sub<S>(shear_increment, simd::scale<S>(simd::dot<S>(n, shear_increment), n));
    const V us_new = simd::add<S>(us_old, du);
    const D kn = table(laws.kn), ks = table(laws.ks);
    const D tensile = S::blend(table(laws.tensile), table(laws.tensile_residual), residual);
    const D cohesion = S::blend(table(laws.cohesion), table(laws.cohesion_residual), residual);
    const D tan_phi = S::blend(table(laws.tan_phi), table(laws.tan_phi_residual), residual);
    const D sigma = S::mul(kn, S::add(overlap, shift));
    // Tension cut-off (sigma < -T): no force; the stored shear is released. A first opening (peak strength
    // lost) is left to the scalar law.
    const M open = S::lt(sigma, S::sub(zero, tensile));
    const V trial = simd::sub<S>(tau_old, simd::scale<S>(ks, du));
    const D trial2 = simd::dot<S>(trial, trial);
    const D a = S::sqrt(trial2);
    // std::max(x, y) is (x < y) ? y : x, which is S::max(y, x); std::min(x, y) is S::min(y, x).
    const D cap = S::max(S::add(cohesion, S::mul(sigma, tan_phi)), zero);
    // Sliding at the residual strength without dilation: radial return to the cap.
    const M slide = S::mandnot(open, S::gt(a, cap));
    done = S::mandnot(S::mandnot(residual, S::mor(open, slide)), done);     // peak lost: scalar
    done = S::mandnot(S::mand(slide, S::ones(table(laws.dilates))), done);  // dilation: scalar
    const unsigned mask = S::bits(done) & count_mask;
    if (mask == 0) return 0;
    // The quantities of sliding and of opening lanes are computed only when some lane slides or opens: each
    // costs divisions, the slowest vector operations, and most batches do neither.
    const unsigned open_mask = S::bits(open), slide_mask = S::bits(slide);
    V tau = trial;
    D tau2 = trial2, slip = zero, plastic = zero;
    if (slide_mask != 0) {
      tau = simd::blend<S>(trial, simd::scale<S>(S::div(cap, a), trial), slide);
      tau2 = S::blend(trial2, simd::dot<S>(tau, tau), slide);
      // return_dissipation(a, cap, cap, |du|, ks) of the sliding lanes
      const D du_len = S::sqrt(simd::dot<S>(du, du));
      const D slid = S::min(du_len, S::div(S::max(zero, S::sub(a, cap)), ks));
      const D ad = S::max(cap, S::sub(a, S::mul(ks, slid)));
      const D returned = S::add(S::mul(cap, slid), S::div(S::mul(half, S::sub(S::mul(ad, ad), S::mul(cap, cap))), ks));
      slip = S::keep_where(slide, S::mul(area, returned));
      plastic = S::div(S::sub(a, cap), ks);
    }
    if (open_mask != 0) {
      // the energy at the limit, released on opening: 0.5 A (T^2 / kn + |tau_old|^2 / ks)
      const D open_slip = S::mul(
          S::mul(half, area), S::add(S::div(S::mul(tensile, tensile), kn), S::div(simd::dot<S>(tau_old, tau_old), ks)));
      slip = S::blend(slip, open_slip, open);
    }
    const D normal_force = S::zero_where(open, S::mul(sigma, area));
    const V tau_kept = simd::zero_where<S>(open, tau);
    const V shear_force = simd::scale<S>(area, tau_kept);  // +0 where open (the area of such a lane is > 0)
    const D elastic =
        S::zero_where(open, S::mul(S::mul(half, area), S::add(S::div(S::mul(sigma, sigma), kn), S::div(tau2, ks))));
    store<kRun>(history, slot, mask, slide_mask, tau_kept, us_new, shift, state, plastic);
    out(mask, normal_force, shear_force, elastic, slip, open_mask, slide_mask);
    return mask;
  }

 private:
  // The LinearCoulomb part of the records `slot` (the first cache line of each). kRun: two rows of four doubles
  // per record of W consecutive records, transposed to one register per field (contact_history.hpp asserts the
  // order); else gathers.
  template <bool kRun>
  [[gnu::always_inline]] static void load(const double* history, const long long (&slot)[W], V& shear,
                                          V& shear_displacement, D& normal_shift, D& state) {
    using namespace history_layout;
    if constexpr (kRun) {
      static_assert(W == 4, "the run form has 4 lanes");
      const double* r = history + kDoubles * slot[0];
      D a = S::loadu(r), b = S::loadu(r + kDoubles), c = S::loadu(r + 2 * kDoubles), d = S::loadu(r + 3 * kDoubles);
      S::transpose4(a, b, c, d);
      shear = {a, b, c}, shear_displacement.x = d;
      a = S::loadu(r + 4), b = S::loadu(r + kDoubles + 4), c = S::loadu(r + 2 * kDoubles + 4);
      d = S::loadu(r + 3 * kDoubles + 4);
      S::transpose4(a, b, c, d);
      shear_displacement.y = a, shear_displacement.z = b, normal_shift = c, state = d;
    } else {
      long long ih[W];
      for (int l = 0; l < W; ++l) ih[l] = kDoubles * slot[l];
      const typename S::I hi = S::index(ih);
      shear = simd::gather3<S>(history + kShear, hi);
      shear_displacement = simd::gather3<S>(history + kShearDisplacement, hi);
      normal_shift = S::gather(history + kNormalShift, hi);
      state = S::gather(history + kState, hi);
    }
  }

  // The history of the lanes `mask`: shear and u_s, and the plastic shear of the sliding lanes. A whole run is the
  // inverse of load's (normal_shift and state written back unchanged); other lanes one by one.
  template <bool kRun>
  [[gnu::always_inline]] static void store(double* history, const long long (&slot)[W], unsigned mask,
                                           unsigned slide_mask, const V& shear, const V& shear_displacement,
                                           D normal_shift, D state, D plastic) {
    using namespace history_layout;
    if constexpr (kRun) {
      if (mask == (1u << W) - 1u) {
        double* r = history + kDoubles * slot[0];
        D a = shear.x, b = shear.y, c = shear.z, d = shear_displacement.x;
        S::transpose4(a, b, c, d);
        S::storeu(r, a), S::storeu(r + kDoubles, b), S::storeu(r + 2 * kDoubles, c), S::storeu(r + 3 * kDoubles, d);
        a = shear_displacement.y, b = shear_displacement.z, c = normal_shift, d = state;
        S::transpose4(a, b, c, d);
        S::storeu(r + 4, a), S::storeu(r + kDoubles + 4, b), S::storeu(r + 2 * kDoubles + 4, c);
        S::storeu(r + 3 * kDoubles + 4, d);
        if (slide_mask != 0) {
          alignas(64) double plastic_at[W];
          S::store(plastic_at, plastic);
          for (int l = 0; l < W; ++l)
            if (slide_mask >> l & 1u) history[kDoubles * slot[l] + kPlasticShear] += plastic_at[l];
        }
        return;
      }
    }
    alignas(64) double rows[7][W];
    const D values[7] = {shear.x, shear.y, shear.z, shear_displacement.x, shear_displacement.y, shear_displacement.z,
                         plastic};
    for (int row = 0; row < 7; ++row) S::store(rows[row], values[row]);
    for (int l = 0; l < W; ++l) {
      if (!(mask >> l & 1u)) continue;
      double* h = history + kDoubles * slot[l];
      h[kShear] = rows[0][l], h[kShear + 1] = rows[1][l], h[kShear + 2] = rows[2][l];
      h[kShearDisplacement] = rows[3][l], h[kShearDisplacement + 1] = rows[4][l];
      h[kShearDisplacement + 2] = rows[5][l];
      if (slide_mask >> l & 1u) h[kPlasticShear] += rows[6][l];
    }
  }

  // PlaneRotation for an unchanged normal n and a spin with Taylor cos_t, sin_t, applied where `apply`.
  [[gnu::always_inline]] static V spin(const V& v, const V& n, D cos_t, D sin_t, M apply) {
    const D one = S::set1(1.0), zero = S::set1(0.0);
    const M turn = S::mor(S::neq(sin_t, zero), S::neq(cos_t, one));
    V r = simd::blend<S>(v, simd::add<S>(simd::scale<S>(cos_t, v), simd::scale<S>(sin_t, simd::cross<S>(n, v))), turn);
    const D d = simd::dot<S>(n, r);
    r = simd::sub<S>(r, simd::scale<S>(d, n));
    return simd::blend<S>(v, r, S::mand(apply, simd::nonzero<S>(v)));
  }
};

}  // namespace talus::joints
