#pragma once
/// Fuzz target: blocks::Polyhedron::from_points and blocks::Polyhedron::from_halfspaces on hostile numbers. Each must
/// throw InputError or return a polyhedron that validate() accepts, with finite positive volume.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "core/error.hpp"
#include "fuzz_input.hpp"

namespace talus::fuzz {

namespace polyhedron_detail {

inline void check(const blocks::Polyhedron& p, double tol, const char* builder) {
  if (p.empty()) fail(builder, "returned an empty polyhedron instead of throwing");
  for (const Vec3& v : p.vertices())
    if (!v.allFinite()) fail(builder, "returned a non-finite vertex");
  const double v = p.volume();
  if (!(std::isfinite(v) && v > 0.0)) {
    char text[40];
    std::snprintf(text, sizeof text, "volume %.17g", v);
    fail(builder, text);
  }
  // validate() is checked at the builder's tolerance (at least 1e-12 of the block size, the rounding
  // band of its coordinates) for blocks up to 1e6 m across. Beyond that no tolerance is meaningful: a
  // hull of points spread over 1e300 m keeps distinct vertices 1 m apart that any size-relative
  // tolerance merges, so only finiteness and volume are checked (docs/reliability.md, limits).
  if (p.size() > 1e6) return;
  const double check_tol = std::max(tol, 1e-12 * p.size());
  const std::string why = p.validate(check_tol);
  if (!why.empty()) fail(builder, "validate: " + why);
}

}  // namespace polyhedron_detail

/// One input of the target; a broken invariant goes through fail().
inline int run_polyhedron(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  const bool points = in.byte() & 1;
  const double tol = std::array<double, 4>{1e-9, 1e-12, 1e-6, 0.0}[in.integer(0, 3)];
  const int n = in.integer(0, 20);
  try {
    if (points) {
      std::vector<Vec3> pts;
      for (int i = 0; i < n; ++i) {
        // One point in four repeats or mixes earlier ones (duplicates, collinear, coplanar sets).
        const bool repeat = in.integer(0, 3) == 0;
        if (repeat && !pts.empty()) {
          const Vec3 a = pts[in.integer(0, int(pts.size()) - 1)], b = pts[in.integer(0, int(pts.size()) - 1)];
          const double t = in.number();
          pts.push_back(a + t * (b - a));
        } else {
          pts.push_back(in.vec3());
        }
      }
      polyhedron_detail::check(blocks::Polyhedron::from_points(pts, tol), tol, "from_points");
    } else {
      std::vector<blocks::Plane> planes;
      for (int i = 0; i < n; ++i) {
        blocks::Plane p;
        p.normal = in.vec3();
        p.offset = in.number();
        planes.push_back(p);
      }
      polyhedron_detail::check(blocks::Polyhedron::from_halfspaces(planes, tol), tol, "from_halfspaces");
    }
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    fail("non-InputError exception:", e.what());
  }
  return 0;
}

}  // namespace talus::fuzz
