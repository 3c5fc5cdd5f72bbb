#include "exact_check.hpp"

#include <map>

#include <CGAL/Exact_rational.h>

namespace talus::blocks::test {

namespace {
using Q = CGAL::Exact_rational;
struct QP {
  Q x, y, z;
};
QP q(const Vec3& v) { return {Q(v.x()), Q(v.y()), Q(v.z())}; }
QP sub(const QP& a, const QP& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
QP cross(const QP& a, const QP& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Q dot(const QP& a, const QP& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
}  // namespace

std::string exact_check(const Polyhedron& p, double tol) {
  const auto& V = p.vertices();
  const auto& F = p.faces();
  if (V.size() < 4 || F.size() < 4) return "too few vertices or faces";
  const Q tol2 = Q(tol) * Q(tol);
  for (std::size_t i = 0; i < V.size(); ++i)
    for (std::size_t j = i + 1; j < V.size(); ++j) {
      const QP d = sub(q(V[i]), q(V[j]));
      if (dot(d, d) <= tol2) return "duplicate vertices " + std::to_string(i) + " " + std::to_string(j);
    }
  // Closed: each directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> edges;
  for (const Face& f : F)
    for (std::size_t k = 0; k < f.loop.size(); ++k) ++edges[{f.loop[k], f.loop[(k + 1) % f.loop.size()]}];
  for (const auto& [e, c] : edges)
    if (c != 1 || edges.count({e.second, e.first}) != 1)
      return "not closed at edge " + std::to_string(e.first) + "-" + std::to_string(e.second);
  // Exact volume (divergence theorem over fan triangles about vertex 0) must be positive.
  Q vol6 = 0;
  const QP o = q(V[0]);
  for (const Face& f : F)
    for (std::size_t k = 1; k + 1 < f.loop.size(); ++k)
      vol6 += dot(sub(q(V[f.loop[0]]), o), cross(sub(q(V[f.loop[k]]), o), sub(q(V[f.loop[k + 1]]), o)));
  if (!(vol6 > 0)) return "volume not positive (faces not outward)";
  // Each face: exact Newell normal N of its loop (|N| = 2 area); every vertex of the block must lie
  // on the inner side of the face: (v - c) . N <= tol |N|, checked squared for the positive case, with
  // c the first loop vertex; loop vertices must lie on the face within tol on both sides.
  for (std::size_t fi = 0; fi < F.size(); ++fi) {
    const Face& f = F[fi];
    QP n{0, 0, 0};
    const QP c = q(V[f.loop[0]]);
    for (std::size_t k = 1; k + 1 < f.loop.size(); ++k) {
      const QP t = cross(sub(q(V[f.loop[k]]), c), sub(q(V[f.loop[k + 1]]), c));
      n = {n.x + t.x, n.y + t.y, n.z + t.z};
    }
    const Q nn = dot(n, n);
    if (!(nn > 0)) return "face " + std::to_string(fi) + " has zero area";
    // Outward: the face normal must agree with the stored plane normal.
    if (!(dot(n, q(f.plane.normal)) > 0)) return "face " + std::to_string(fi) + " loop is not outward";
    std::vector<bool> on(V.size(), false);
    for (int i : f.loop) on[i] = true;
    for (std::size_t i = 0; i < V.size(); ++i) {
      const Q s = dot(sub(q(V[i]), c), n);
      // s^2 > tol^2 |n|^2 with s > 0 means more than tol outside (distance = s / |n|).
      if (s > 0 && s * s > tol2 * nn) return "vertex " + std::to_string(i) + " outside face " + std::to_string(fi);
      if (on[i] && s < 0 && s * s > tol2 * nn) return "face " + std::to_string(fi) + " not planar";
    }
  }
  return {};
}

}  // namespace talus::blocks::test
