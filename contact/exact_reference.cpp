// The only translation unit of contact/ that includes CGAL.
#include "contact/exact_reference.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "contact/narrow_phase.hpp"

namespace talus::contact {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using LVec = Eigen::Matrix<long double, 3, 1>;

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

using Polygon = std::vector<LVec>;

/// Clips the convex polytope (list of face polygons) by n.x <= d.
void clip_polytope(std::vector<Polygon>& faces, const LVec& n, long double d, long double eps) {
  std::vector<Polygon> next;
  std::vector<LVec> cap;
  for (const Polygon& f : faces) {
    Polygon g;
    const std::size_t m = f.size();
    for (std::size_t k = 0; k < m; ++k) {
      const LVec& p = f[k];
      const LVec& q = f[(k + 1) % m];
      const long double sp = n.dot(p) - d, sq = n.dot(q) - d;
      if (sp <= eps) g.push_back(p);
      if ((sp < -eps && sq > eps) || (sp > eps && sq < -eps)) {
        const LVec x = p + (q - p) * (sp / (sp - sq));
        g.push_back(x);
        cap.push_back(x);
      }
      if (std::abs(sp) <= eps) cap.push_back(p);
    }
    if (g.size() >= 3) next.push_back(std::move(g));
  }
  // Cap polygon: unique points ordered counter-clockwise about n.
  std::vector<LVec> uniq;
  for (const LVec& p : cap) {
    bool dup = false;
    for (const LVec& u : uniq) dup = dup || (p - u).norm() <= 10 * eps;
    if (!dup) uniq.push_back(p);
  }
  if (uniq.size() >= 3) {
    LVec c = LVec::Zero();
    for (const LVec& p : uniq) c += p;
    c /= (long double)uniq.size();
    LVec t1 = (uniq[0] - c);
    t1 -= n * n.dot(t1);
    t1.normalize();
    const LVec t2 = n.cross(t1);
    std::sort(uniq.begin(), uniq.end(), [&](const LVec& x, const LVec& y) {
      return std::atan2(t2.dot(x - c), t1.dot(x - c)) < std::atan2(t2.dot(y - c), t1.dot(y - c));
    });
    next.push_back(uniq);
  }
  faces.swap(next);
}

}  // namespace

void exact_overlap(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& shift_b, const Vec3& direction,
                   ExactResult& out) {
  const PolyhedronTopology& t = *a.topology;
  std::vector<Polygon> faces;
  for (int f = 0; f < t.face_count(); ++f) {
    Polygon g;
    for (int k = t.face_begin[f]; k < t.face_begin[f + 1]; ++k)
      g.push_back(a.vertices[t.face_vertex[k]].cast<long double>());
    faces.push_back(std::move(g));
  }
  const long double eps = 1e-15L * (a.radius + b.radius);
  for (std::size_t g = 0; g < b.face_normals.size() && !faces.empty(); ++g) {
    const LVec n = b.face_normals[g].cast<long double>();
    clip_polytope(faces, n, (long double)b.face_offsets[g] + n.dot(shift_b.cast<long double>()), eps);
  }
  out.overlap_volume = 0;
  out.projected_area = 0;
  out.overlap_diameter = 0;
  out.overlap_centroid = Vec3::Zero();
  if (faces.size() < 4) return;
  LVec ref = LVec::Zero();
  std::size_t count = 0;
  for (const Polygon& f : faces)
    for (const LVec& p : f) {
      ref += p;
      ++count;
    }
  ref /= (long double)count;
  long double vol = 0, area2 = 0;
  LVec first = LVec::Zero();
  const LVec dir = direction.cast<long double>().normalized();
  for (const Polygon& f : faces) {
    LVec av = LVec::Zero();
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const LVec p = f[0] - ref, q = f[i] - ref, r = f[i + 1] - ref;
      const long double v = p.dot(q.cross(r)) / 6;
      vol += v;
      first += v * (p + q + r) / 4;
      av += (q - p).cross(r - p) / 2;
    }
    area2 += std::abs(av.dot(dir));
  }
  if (!(vol > 0)) return;
  out.overlap_volume = double(vol);
  out.overlap_centroid = (ref + first / vol).cast<double>();
  out.projected_area = double(area2 / 2);
  double diam = 0;
  for (const Polygon& f : faces)
    for (const LVec& p : f)
      for (const Polygon& g : faces)
        for (const LVec& q : g) diam = std::max(diam, double((p - q).norm()));
  out.overlap_diameter = diam;
}

ExactResult exact_reference(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  ExactResult r;
  std::vector<Point> diff;
  diff.reserve(a.vertices.size() * b.vertices.size());
  for (const Vec3& v : b.vertices)
    for (const Vec3& u : a.vertices) {
      const Vec3 d = v - u;
      diff.emplace_back(d.x(), d.y(), d.z());
    }
  Mesh hull;
  CGAL::convex_hull_3(diff.begin(), diff.end(), hull);
  const Vec3 origin = Vec3::Zero();
  double min_depth = std::numeric_limits<double>::infinity();
  Vec3 depth_normal = Vec3::UnitZ();
  double min_dist = std::numeric_limits<double>::infinity();
  Vec3 closest = Vec3::Zero();
  bool inside = true;
  for (Mesh::Face_index f : hull.faces()) {
    Vec3 p[3];
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      const Point& q = hull.point(v);
      if (k < 3) p[k] = Vec3(q.x(), q.y(), q.z());
      ++k;
    }
    Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    const double edge2 =
        std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm()});
    // Sliver facets (nearly collinear corners, common when faces of a and b are parallel) have a plane that
    // double arithmetic cannot resolve; their neighbours bound the depth, so they are skipped for it (the
    // exact inside test and the distance to the triangle still use them).
    const bool sliver = !(len > 1e-10 * edge2);
    // A facet whose cross product overflows (corners beyond about 1e154 m) has no usable plane in double.
    if (!(len > 0) || !std::isfinite(len)) continue;
    n /= len;
    const double h = n.dot(p[0]);  // distance of the facet plane from the origin, positive when outside-facing
    // The origin is on the inner side of this facet when h >= 0 (facets are oriented outward by CGAL).
    if (CGAL::orientation(hull.point(*CGAL::vertices_around_face(hull.halfedge(f), hull).begin()),
                          Point(p[1].x(), p[1].y(), p[1].z()), Point(p[2].x(), p[2].y(), p[2].z()),
                          Point(0, 0, 0)) == CGAL::POSITIVE) {
      inside = false;
    }
    if (!sliver && h < min_depth) {
      min_depth = h;
      depth_normal = n;
    }
    const Vec3 c = closest_on_triangle(origin, p[0], p[1], p[2]);
    if (c.norm() < min_dist) {
      min_dist = c.norm();
      closest = c;
    }
  }
  if (inside) {
    // Translating b by t m moves D by t m; the origin leaves D soonest through the nearest facet when m is
    // minus that facet's outward normal, so the normal from a to b is -(outward facet normal).
    r.gap = -min_depth;
    r.normal = -depth_normal;
  } else {
    r.gap = min_dist;
    r.normal = min_dist > 0 ? Vec3(closest / min_dist) : Vec3(-depth_normal);
  }
  exact_overlap(a, b, Vec3::Zero(), r.normal, r);
  return r;
}

bool polyhedron_polyhedron_exact(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s,
                                 Manifold& out) {
  if ((b.center - a.center).norm() - a.radius - b.radius > s.interaction_range) return false;
  const ExactResult r = exact_reference(a, b);
  if (r.gap > s.interaction_range) return false;
  build_manifold(a, b, r.normal, r.gap, s, out);
  return true;
}

}  // namespace talus::contact
