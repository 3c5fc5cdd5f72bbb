#pragma once
/// The free-body kernel of engine/free_body_kernel.hpp, written once over a lane type S (4 lanes with AVX2 in
/// free_body_kernel_avx2.cpp, 8 with AVX-512 in free_body_kernel_avx512.cpp). Included only by those two units;
/// it includes nothing but plain headers (engine/free_body_kernel_args.hpp says why).
///
/// S is the lane type of engine/coulomb_kernel_lanes.hpp; this kernel also uses loadu(p) (W doubles), neg(x) (the
/// sign bit flipped, as unary minus), load3/store3 and load4/store4 (W consecutive 3- or 4-vectors, one register
/// per component). Every lane does the IEEE operations of the scalar path
/// (World::integrate, engine/rotation.hpp and the Eigen 3.4 code they run) in the same order, with no FMA (the
/// units are compiled with -ffp-contract=off), so each width is bitwise the scalar path.
#include "engine/free_body_kernel_args.hpp"
#include "core/simd/vec3.hpp"

namespace talus::engine::detail::lanes {

using namespace ::talus::simd;

template <class S>
struct Q4 {  // a quaternion per lane
  typename S::D x, y, z, w;
};

template <int k, class V>
inline auto& component(V& v) {  // v.x, v.y or v.z of a (const) V3
  if constexpr (k == 0) return v.x;
  else if constexpr (k == 1) return v.y;
  else return v.z;
}

// Eigen's Quaternion::_transformVector of v by the quaternion with vector part u and scalar part w:
// uv = 2 (u x v), then (v + w uv) + u x uv.
template <class S>
inline V3<S> transform(const V3<S>& u, typename S::D w, const V3<S>& v) {
  V3<S> uv = cross<S>(u, v);
  uv = add<S>(uv, uv);
  return add<S>(add<S>(v, scale<S>(w, uv)), cross<S>(u, uv));
}

// engine::angular_velocity_of: q * (pi / I) with pi = q.conjugate() * L (the conjugate flips the sign bits of
// the vector part).
template <class S>
inline V3<S> angular_velocity_of(const Q4<S>& q, const V3<S>& angular_momentum, const V3<S>& inertia) {
  const V3<S> pi = transform<S>({S::neg(q.x), S::neg(q.y), S::neg(q.z)}, q.w, angular_momentum);
  return transform<S>({q.x, q.y, q.z}, q.w,
                      {S::div(pi.x, inertia.x), S::div(pi.y, inertia.y), S::div(pi.z, inertia.z)});
}

// a * b in the order of Eigen's SSE2 quaternion product for double (Eigen/src/Geometry/arch/Geometry_SIMD.h):
// x = (aw bx + ay bz) - (az by - ax bw), y = (aw by + ay bw) + (az bx - ax bz),
// z = (aw bz - ay bx) + (az bw + ax by), w = (aw bw - ay by) - (az bz + ax bx).
template <class S>
inline Q4<S> product(const Q4<S>& a, const Q4<S>& b) {
  return {S::sub(S::add(S::mul(a.w, b.x), S::mul(a.y, b.z)), S::sub(S::mul(a.z, b.y), S::mul(a.x, b.w))),
          S::add(S::add(S::mul(a.w, b.y), S::mul(a.y, b.w)), S::sub(S::mul(a.z, b.x), S::mul(a.x, b.z))),
          S::add(S::sub(S::mul(a.w, b.z), S::mul(a.y, b.x)), S::add(S::mul(a.z, b.w), S::mul(a.x, b.y))),
          S::sub(S::sub(S::mul(a.w, b.w), S::mul(a.y, b.y)), S::add(S::mul(a.z, b.z), S::mul(a.x, b.x)))};
}

// Eigen's q.normalize(): the squared norm of the 4 coefficients summed in two SSE2 packets,
// (x^2 + z^2) + (y^2 + w^2), and each coefficient divided by its root where it is > 0.
template <class S>
inline Q4<S> normalized(const Q4<S>& q) {
  using D = typename S::D;
  const D z = S::add(S::add(S::mul(q.x, q.x), S::mul(q.z, q.z)), S::add(S::mul(q.y, q.y), S::mul(q.w, q.w)));
  const D root = S::sqrt(z);
  const typename S::M positive = S::gt(z, S::set1(0.0));
  return {S::blend(q.x, S::div(q.x, root), positive), S::blend(q.y, S::div(q.y, root), positive),
          S::blend(q.z, S::div(q.z, root), positive), S::blend(q.w, S::div(q.w, root), positive)};
}

// talus::small_angle_cos_sin's Taylor branch (the caller keeps the lanes with |t| < 1e-3).
template <class S>
inline void taylor_cos_sin(typename S::D t, typename S::D& c, typename S::D& s) {
  const typename S::D t2 = S::mul(t, t), one = S::set1(1.0);
  c = S::sub(one, S::mul(t2, S::sub(S::set1(0.5), S::mul(t2, S::set1(1.0 / 24.0)))));
  s = S::mul(t, S::sub(one, S::mul(t2, S::sub(S::set1(1.0 / 6.0), S::mul(t2, S::set1(1.0 / 120.0))))));
}

// rotate_free_body's sub_rotation(k, t): turns pi and q about principal axis k by theta = t pi_k / I_k. A lane
// with theta == 0 keeps its bits (the scalar path returns there); returns the lanes with |theta| < 1e-3, the
// others need std::cos and std::sin.
template <int k, class S>
inline typename S::M sub_rotation(typename S::D t, const V3<S>& inertia, V3<S>& pi, Q4<S>& q) {
  using D = typename S::D;
  const D zero = S::set1(0.0);
  const D theta = S::div(S::mul(t, component<k>(pi)), component<k>(inertia));
  const typename S::M turn = S::neq(theta, zero);
  D c, s, c_half, s_half;
  taylor_cos_sin<S>(theta, c, s);
  taylor_cos_sin<S>(S::mul(S::set1(0.5), theta), c_half, s_half);
  D& pa = component<(k + 1) % 3>(pi);
  D& pb = component<(k + 2) % 3>(pi);
  const D pa_old = pa, pb_old = pb;
  pa = S::blend(pa_old, S::add(S::mul(c, pa_old), S::mul(s, pb_old)), turn);
  pb = S::blend(pb_old, S::add(S::mul(S::neg(s), pa_old), S::mul(c, pb_old)), turn);
  V3<S> dq_vec{zero, zero, zero};
  component<k>(dq_vec) = s_half;
  const Q4<S> r = product<S>(q, {dq_vec.x, dq_vec.y, dq_vec.z, c_half});
  q = {S::blend(q.x, r.x, turn), S::blend(q.y, r.y, turn), S::blend(q.z, r.z, turn), S::blend(q.w, r.w, turn)};
  return S::lt(S::abs(theta), S::set1(1e-3));
}

template <class S>
inline unsigned step_free_bodies(const FreeBodyArgs& g, int first, double* energy) {
  using D = typename S::D;
  using M = typename S::M;
  constexpr int W = S::W;
  unsigned movable = 0;
  for (int l = 0; l < W; ++l) movable |= (g.fixed[first + l] ? 0u : 1u) << l;
  if (movable == 0) return 0;
  const long long at3 = 3LL * first, at4 = 4LL * first;
  const auto load3 = [&](const double* p) {
    V3<S> v;
    S::load3(p + at3, v.x, v.y, v.z);
    return v;
  };
  const D zero = S::set1(0.0), half = S::set1(0.5), h = S::set1(g.kick), dt = S::set1(g.dt);

  // Forces, torques and damping (World::integrate).
  const D mass = S::loadu(g.mass + first), inv_mass = S::loadu(g.inv_mass + first);
  const V3<S> f_grav{S::mul(mass, S::set1(g.gravity[0])), S::mul(mass, S::set1(g.gravity[1])),
                     S::mul(mass, S::set1(g.gravity[2]))};
  const V3<S> f_load = add<S>(load3(g.applied_force), load3(g.boundary_force));
  const V3<S> t_load = add<S>(load3(g.applied_torque), load3(g.boundary_torque));
  const V3<S> contact_force = load3(g.contact_force), contact_torque = load3(g.contact_torque);
  const V3<S> f = add<S>(add<S>(f_grav, f_load), contact_force);
  const V3<S> t = add<S>(t_load, contact_torque);
  const V3<S> v_old = load3(g.velocity), L_old = load3(g.angular_momentum);
  V3<S> fd{zero, zero, zero}, td{zero, zero, zero};
  if (g.damping == FreeBodyDamping::Combined) {
    const V3<S> w_old = load3(g.omega);
    const D alpha = S::set1(g.alpha);
    const auto opposing = [&](D x, D v) { return S::blend(zero, S::mul(alpha, x), S::lt(S::mul(x, v), zero)); };
    fd = {opposing(f.x, v_old.x), opposing(f.y, v_old.y), opposing(f.z, v_old.z)};
    td = {opposing(t.x, w_old.x), opposing(t.y, w_old.y), opposing(t.z, w_old.z)};
  } else if (g.damping == FreeBodyDamping::Local) {
    const V3<S> w_old = load3(g.omega);
    const D minus_alpha = S::set1(-g.alpha), one = S::set1(1.0), minus_one = S::set1(-1.0);
    const auto sign = [&](D x) { return S::blend(S::blend(zero, minus_one, S::lt(x, zero)), one, S::gt(x, zero)); };
    const auto local = [&](D x, D v) { return S::mul(S::mul(minus_alpha, S::abs(x)), sign(v)); };
    fd = {local(f.x, v_old.x), local(f.y, v_old.y), local(f.z, v_old.z)};
    td = {local(t.x, w_old.x), local(t.y, w_old.y), local(t.z, w_old.z)};
  }
  // Translation.
  const V3<S> v = add<S>(v_old, scale<S>(S::mul(h, inv_mass), add<S>(f, fd)));
  const V3<S> vbar = scale<S>(half, add<S>(v_old, v));
  const D gravity_work = S::mul(dot<S>(f_grav, vbar), h);
  const D applied_force_work = S::mul(dot<S>(f_load, vbar), h);
  const D damping_force_work = S::mul(dot<S>(fd, vbar), h);
  const D contact_force_work = S::mul(dot<S>(contact_force, vbar), h);
  const V3<S> x = add<S>(load3(g.position), scale<S>(dt, v));
  // Rotation: the kick, the work at the mean angular momentum, then rotate_free_body over dt.
  const V3<S> L = add<S>(L_old, scale<S>(h, add<S>(t, td)));
  const V3<S> inertia = load3(g.inertia);
  Q4<S> q;
  S::load4(g.orientation + at4, q.x, q.y, q.z, q.w);
  const V3<S> wbar = angular_velocity_of<S>(q, scale<S>(half, add<S>(L_old, L)), inertia);
  const D applied_torque_work = S::mul(dot<S>(t_load, wbar), h);
  const D damping_torque_work = S::mul(dot<S>(td, wbar), h);
  const D contact_torque_work = S::mul(dot<S>(contact_torque, wbar), h);
  V3<S> pi = transform<S>({S::neg(q.x), S::neg(q.y), S::neg(q.z)}, q.w, L);
  const D half_step = S::set1(0.5 * g.dt);
  M taylor = sub_rotation<0, S>(half_step, inertia, pi, q);
  taylor = S::mand(taylor, sub_rotation<1, S>(half_step, inertia, pi, q));
  taylor = S::mand(taylor, sub_rotation<2, S>(dt, inertia, pi, q));
  taylor = S::mand(taylor, sub_rotation<1, S>(half_step, inertia, pi, q));
  taylor = S::mand(taylor, sub_rotation<0, S>(half_step, inertia, pi, q));
  const unsigned done = S::bits(taylor) & movable;
  if (done == 0) return 0;
  q = normalized<S>(q);
  const V3<S> w = angular_velocity_of<S>(q, L, inertia);
  const D kinetic = S::add(S::div(S::mul(half, dot<S>(v, v)), inv_mass), S::mul(half, dot<S>(w, L)));

  const D energies[kFreeBodyEnergies] = {
      gravity_work,        applied_force_work,  damping_force_work,  contact_force_work,
      applied_torque_work, damping_torque_work, contact_torque_work, kinetic};
  for (int row = 0; row < kFreeBodyEnergies; ++row) S::store(energy + row * W, energies[row]);
  if (done == (1u << W) - 1) {
    const auto put = [&](double* p, const V3<S>& a) { S::store3(p + at3, a.x, a.y, a.z); };
    put(g.force, f), put(g.torque, t), put(g.velocity, v), put(g.position, x), put(g.angular_momentum, L);
    put(g.omega, w);
    S::store4(g.orientation + at4, q.x, q.y, q.z, q.w);
    return done;
  }
  alignas(64) double out[22][W];
  const D rows[22] = {f.x, f.y, f.z, t.x, t.y, t.z, v.x, v.y, v.z, x.x, x.y,
                      x.z, L.x, L.y, L.z, q.x, q.y, q.z, q.w, w.x, w.y, w.z};
  for (int row = 0; row < 22; ++row) S::store(out[row], rows[row]);
  for (int l = 0; l < W; ++l) {
    if (!(done >> l & 1u)) continue;
    const long long i = first + l;
    const auto put = [&](double* p, int row, int count) {
      for (int k = 0; k < count; ++k) p[k] = out[row + k][l];
    };
    put(g.force + 3 * i, 0, 3);
    put(g.torque + 3 * i, 3, 3);
    put(g.velocity + 3 * i, 6, 3);
    put(g.position + 3 * i, 9, 3);
    put(g.angular_momentum + 3 * i, 12, 3);
    put(g.orientation + 4 * i, 15, 4);
    put(g.omega + 3 * i, 19, 3);
  }
  return done;
}

}  // namespace talus::engine::detail::lanes
