// The only translation unit of blocks/ that includes CGAL (it compiles slowly).
#include <map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/version.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include "blocks/detail.hpp"
#include "blocks/library_versions.hpp"

namespace talus::blocks {

int exact_classify(const Vec3& p, const Plane& plane, double tolerance) {
  using Q = CGAL::Exact_rational;
  // Every double is a rational number, so n.p - d is evaluated without rounding.
  const Q s = Q(plane.normal.x()) * Q(p.x()) + Q(plane.normal.y()) * Q(p.y()) + Q(plane.normal.z()) * Q(p.z()) -
      Q(plane.offset);
  const Q t(tolerance);
  if (s > t) return 1;
  if (s < -t) return -1;
  return 0;
}

std::vector<std::array<int, 3>> hull_triangles(const std::vector<Vec3>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  std::vector<K::Point_3> pts;
  std::map<std::array<double, 3>, int> index;
  for (std::size_t i = 0; i < points.size(); ++i) {
    pts.emplace_back(points[i].x(), points[i].y(), points[i].z());
    index.emplace(std::array<double, 3>{points[i].x(), points[i].y(), points[i].z()}, int(i));
  }
  std::vector<std::array<int, 3>> out;
  if (pts.size() < 4) return out;
  // A flat point set has no 3D hull (CGAL would return a degenerate mesh): look for 4 points in general
  // position with exact predicates.
  bool spans = false;
  for (std::size_t a = 0; a < pts.size() && !spans; ++a)
    for (std::size_t b = a + 1; b < pts.size() && !spans; ++b)
      for (std::size_t c = b + 1; c < pts.size() && !spans; ++c) {
        if (CGAL::collinear(pts[a], pts[b], pts[c])) continue;
        for (std::size_t d = 0; d < pts.size() && !spans; ++d)
          spans = CGAL::orientation(pts[a], pts[b], pts[c], pts[d]) != CGAL::COPLANAR;
      }
  if (!spans) return out;
  Mesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  for (auto f : mesh.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      const auto& q = mesh.point(v);
      if (k < 3) tri[k] = index.at({q.x(), q.y(), q.z()});
      ++k;
    }
    if (k == 3) out.push_back(tri);
  }
  return out;
}

std::vector<LibraryVersion> library_versions() { return {{"CGAL", CGAL_VERSION_STR}}; }

}  // namespace talus::blocks
