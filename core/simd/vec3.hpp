#pragma once
/// 3-vectors of lanes for the vector kernels: lane l of each component is one element. Plain templates over a
/// lane type S (core/simd/avx2.hpp, core/simd/avx512.hpp); includes nothing.

namespace talus::simd {

template <class S>
struct V3 {
  typename S::D x, y, z;
};

// Each helper does, per lane, the operations of the Eigen expression it stands for in the same order:
// cross (a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0), dot ((a0 b0 + a1 b1) + a2 b2).
template <class S>
inline V3<S> add(const V3<S>& a, const V3<S>& b) {
  return {S::add(a.x, b.x), S::add(a.y, b.y), S::add(a.z, b.z)};
}
template <class S>
inline V3<S> sub(const V3<S>& a, const V3<S>& b) {
  return {S::sub(a.x, b.x), S::sub(a.y, b.y), S::sub(a.z, b.z)};
}
template <class S>
inline V3<S> scale(typename S::D s, const V3<S>& a) {
  return {S::mul(s, a.x), S::mul(s, a.y), S::mul(s, a.z)};
}
template <class S>
inline V3<S> cross(const V3<S>& a, const V3<S>& b) {
  return {S::sub(S::mul(a.y, b.z), S::mul(a.z, b.y)), S::sub(S::mul(a.z, b.x), S::mul(a.x, b.z)),
          S::sub(S::mul(a.x, b.y), S::mul(a.y, b.x))};
}
template <class S>
inline typename S::D dot(const V3<S>& a, const V3<S>& b) {
  return S::add(S::add(S::mul(a.x, b.x), S::mul(a.y, b.y)), S::mul(a.z, b.z));
}
template <class S>
inline V3<S> blend(const V3<S>& a, const V3<S>& b, typename S::M m) {  // m ? b : a
  return {S::blend(a.x, b.x, m), S::blend(a.y, b.y, m), S::blend(a.z, b.z, m)};
}
template <class S>
inline V3<S> zero_where(typename S::M m, const V3<S>& a) {
  return {S::zero_where(m, a.x), S::zero_where(m, a.y), S::zero_where(m, a.z)};
}
template <class S>
inline V3<S> gather3(const double* base, typename S::I index3) {
  return {S::gather(base, index3), S::gather(base + 1, index3), S::gather(base + 2, index3)};
}
template <class S>
inline typename S::M nonzero(const V3<S>& a) {
  const typename S::D zero = S::set1(0.0);
  return S::mor(S::mor(S::neq(a.x, zero), S::neq(a.y, zero)), S::neq(a.z, zero));
}

}  // namespace talus::simd
