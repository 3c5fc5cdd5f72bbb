// The narrow phase: one dispatch table by shape pair, the method choice for polyhedron pairs (common plane,
// GJK/EPA with its fallback, exact reference) and the counters. The rows themselves live by method:
// common_plane.cpp, gjk.cpp, exact_reference.cpp, sphere_rows.cpp, and manifold_builder.cpp for the
// manifold of a polyhedron pair and of a polyhedron against a wall.
#include "contact/narrow_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>

namespace talus::contact {

void NarrowPhaseCounters::add(const NarrowPhaseCounters& o) {
  pairs_tested += o.pairs_tested;
  contacts += o.contacts;
  fallbacks += o.fallbacks;
  failures += o.failures;
  for (int i = 0; i < kContactTypeCount; ++i) by_type[i] += o.by_type[i];
}

namespace {

/// A row of the dispatch table: the contact of shape `a` of the row's first kind with shape `b` of its
/// second kind (normal from a to b). Returns false for no contact; a row that fails counts it itself.
using Row = bool (*)(const Shape& a, const Shape& b, const NarrowPhaseSettings& s, NarrowPhaseCounters& counters,
                     Manifold& out);

/// Polyhedron against polyhedron by the method of the settings. A GJK result that is rejected falls back to
/// the common plane (counted in `fallbacks`), or with FallbackPolicy::None is a failure.
bool polyhedron_polyhedron(const Shape& a, const Shape& b, const NarrowPhaseSettings& s, NarrowPhaseCounters& counters,
                           Manifold& out) {
  const auto& pa = std::get<ConvexPolyhedron>(a);
  const auto& pb = std::get<ConvexPolyhedron>(b);
  switch (s.method) {
    case Method::CommonPlane: return polyhedron_polyhedron_common_plane(pa, pb, s, out);
    case Method::Exact: return polyhedron_polyhedron_exact(pa, pb, s, out);
    case Method::Gjk: {
      const int r = polyhedron_polyhedron_gjk(pa, pb, s, out);
      if (r >= 0) return r == 1;
      if (s.fallback == FallbackPolicy::CommonPlane) {
        ++counters.fallbacks;
        const bool hit = polyhedron_polyhedron_common_plane(pa, pb, s, out);
        out.fallback = hit;
        return hit;
      }
      ++counters.failures;
      return false;
    }
  }
  return false;
}

bool sphere_sphere_row(const Shape& a, const Shape& b, const NarrowPhaseSettings& s, NarrowPhaseCounters&,
                       Manifold& out) {
  return sphere_sphere(std::get<Sphere>(a), std::get<Sphere>(b), s.interaction_range, out);
}
bool sphere_polyhedron_row(const Shape& a, const Shape& b, const NarrowPhaseSettings& s, NarrowPhaseCounters&,
                           Manifold& out) {
  return sphere_polyhedron(std::get<Sphere>(a), std::get<ConvexPolyhedron>(b), s.interaction_range, out);
}
bool halfspace_polyhedron_row(const Shape& a, const Shape& b, const NarrowPhaseSettings& s, NarrowPhaseCounters&,
                              Manifold& out) {
  return halfspace_polyhedron(std::get<HalfSpace>(a), std::get<ConvexPolyhedron>(b), s, out);
}
bool halfspace_sphere_row(const Shape& a, const Shape& b, const NarrowPhaseSettings& s, NarrowPhaseCounters&,
                          Manifold& out) {
  return halfspace_sphere(std::get<HalfSpace>(a), std::get<Sphere>(b), s.interaction_range, out);
}

/// An entry of the table: its row, and whether the row takes the pair in the other order (then the result is
/// flipped back). No row: the pair never interacts (two walls).
struct Entry {
  Row row = nullptr;
  bool swapped = false;
};

/// The dispatch table, indexed by the ShapeKind of a and of b (Polyhedron, Sphere, HalfSpace). A shape kind
/// is added as one more row and column.
constexpr std::array<std::array<Entry, 3>, 3> kDispatch = {{
    {{{polyhedron_polyhedron, false}, {sphere_polyhedron_row, true}, {halfspace_polyhedron_row, true}}},
    {{{sphere_polyhedron_row, false}, {sphere_sphere_row, false}, {halfspace_sphere_row, true}}},
    {{{halfspace_polyhedron_row, false}, {halfspace_sphere_row, false}, {nullptr, false}}},
}};
static_assert(int(ShapeKind::Polyhedron) == 0 && int(ShapeKind::Sphere) == 1 && int(ShapeKind::HalfSpace) == 2);

/// The same contact seen with a and b exchanged.
void flip(Manifold& m) {
  m.normal = -m.normal;
  for (SubContact& p : m.points) p.feature = swap_feature_id(p.feature);
  std::reverse(m.polygon.begin(), m.polygon.end());
}

bool finite_shape(const Shape& s) {
  switch (kind_of(s)) {
    case ShapeKind::Polyhedron: return std::get<ConvexPolyhedron>(s).finite;  // checked once per pose
    case ShapeKind::Sphere: {
      const Sphere& sp = std::get<Sphere>(s);
      return sp.center.allFinite() && std::isfinite(sp.radius) && sp.radius >= 0;
    }
    case ShapeKind::HalfSpace: {
      const HalfSpace& h = std::get<HalfSpace>(s);
      return h.normal.allFinite() && std::isfinite(h.offset) && h.normal.norm() > 0.5;
    }
  }
  return false;
}

bool finite_manifold(const Manifold& m) {
  if (!m.normal.allFinite() || !std::isfinite(m.gap) || !std::isfinite(m.area)) return false;
  for (const SubContact& p : m.points)
    if (!p.point.allFinite() || !std::isfinite(p.gap) || !std::isfinite(p.area)) return false;
  return !m.points.empty();
}

}  // namespace

NarrowPhase::NarrowPhase(NarrowPhaseSettings settings) : settings_(settings) {}

bool NarrowPhase::detect(BodyId a, const Shape& shape_a, BodyId b, const Shape& shape_b, Manifold& out) {
  ++counters_.pairs_tested;
  try {
    if (!finite_shape(shape_a) || !finite_shape(shape_b)) {
      ++counters_.failures;
      return false;
    }
    const Entry& e = kDispatch[std::size_t(kind_of(shape_a))][std::size_t(kind_of(shape_b))];
    if (!e.row) return false;
    const bool hit = e.swapped ? e.row(shape_b, shape_a, settings_, counters_, out)
                               : e.row(shape_a, shape_b, settings_, counters_, out);
    if (!hit) return false;
    if (e.swapped) flip(out);
    if (!finite_manifold(out)) {
      ++counters_.failures;
      return false;
    }
  } catch (const std::exception&) {
    ++counters_.failures;
    return false;
  }
  out.a = a;
  out.b = b;
  ++counters_.contacts;
  ++counters_.by_type[int(out.type)];
  return true;
}

}  // namespace talus::contact
