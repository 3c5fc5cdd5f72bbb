#pragma once
/// Fuzz target: narrow phase between two random convex polyhedra, every method. detect() must not
/// throw, and a reported manifold must be finite: unit normal, finite gap, area >= 0, finite points.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "contact/narrow_phase.hpp"
#include "core/error.hpp"
#include "fuzz_input.hpp"

namespace talus::fuzz {

namespace contact_detail {

/// A block from the input: a box or the hull of a few points; nullopt-like empty when refused.
inline blocks::Polyhedron make_block(Input& in) {
  if (in.integer(0, 1) == 0) {
    const Vec3 lo = in.vec3();
    return blocks::Polyhedron::box(lo, lo + (Vec3::Constant(0.1) + in.vec3_of([&] { return in.unit(); })));
  }
  std::vector<Vec3> pts;
  const int n = in.integer(4, 10);
  for (int i = 0; i < n; ++i) pts.push_back(in.vec3());
  return blocks::Polyhedron::from_points(pts, 1e-9);
}

inline void check(const contact::Manifold& m, const char* method) {
  const std::string who = method;
  if (!m.normal.allFinite() || std::abs(m.normal.norm() - 1.0) > 1e-9) fail("normal not unit", who);
  if (!std::isfinite(m.gap)) fail("gap not finite", who);
  if (!(std::isfinite(m.area) && m.area >= 0.0)) fail("area", who + " " + std::to_string(m.area));
  for (const Vec3& p : m.polygon)
    if (!p.allFinite()) fail("polygon vertex not finite", who);
  for (const auto& s : m.points)
    if (!s.point.allFinite() || !std::isfinite(s.gap) || !(std::isfinite(s.area) && s.area >= 0.0))
      fail("sub-contact not finite", who);
}

}  // namespace contact_detail

/// One input of the target; a broken invariant goes through fail().
inline int run_contact(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  blocks::Polyhedron a, b;
  try {
    a = contact_detail::make_block(in);
    b = contact_detail::make_block(in);
  } catch (const InputError&) {
    return 0;  // refused block: the builders are fuzzed by fuzz_polyhedron
  }
  contact::Shape sa, sb;
  try {
    sa = contact::ConvexPolyhedron::from_block(a, a.mass_properties().centroid);
    sb = contact::ConvexPolyhedron::from_block(b, b.mass_properties().centroid);
  } catch (const InputError&) {
    return 0;
  }
  contact::Pose pa, pb;
  pa.position = a.mass_properties().centroid;
  pb.position = b.mass_properties().centroid + in.vec3_of([&] { return in.number(); }) * 0.01;
  const Vec3 axis = in.vec3_of([&] { return in.unit() - 0.5; });
  if (axis.norm() > 1e-6) pb.orientation = Quat(Eigen::AngleAxisd(6.283185307179586 * in.unit(), axis.normalized()));
  const contact::Shape wa = contact::posed(sa, pa), wb = contact::posed(sb, pb);
  const double range = std::array<double, 4>{0.0, 1e-3, 0.1, 1.0}[in.integer(0, 3)];
  for (const contact::Method method : {contact::Method::CommonPlane, contact::Method::Gjk, contact::Method::Exact}) {
    contact::NarrowPhaseSettings s;
    s.method = method;
    s.interaction_range = range;
    contact::NarrowPhase np(s);
    contact::Manifold m;
    try {
      if (np.detect(0, wa, 1, wb, m)) contact_detail::check(m, contact::to_string(method));
    } catch (const std::exception& e) {
      fail("detect threw", std::string(contact::to_string(method)) + ": " + e.what());
    }
  }
  return 0;
}

}  // namespace talus::fuzz
