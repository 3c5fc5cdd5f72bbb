// The rows of the narrow phase's dispatch table with a sphere: sphere against sphere, against a
// polyhedron and against a wall (half-space). Their normals follow the closest points continuously, so
// their normal margin is infinite, except for a sphere centre inside a block.
#include <algorithm>
#include <cmath>

#include "contact/detail/features.hpp"
#include "contact/narrow_phase.hpp"

namespace talus::contact {

using detail::Feature;
using detail::kInf;

bool sphere_sphere(const Sphere& a, const Sphere& b, double range, Manifold& out) {
  const Vec3 d = b.center - a.center;
  const double dist = d.norm();
  const double gap = dist - a.radius - b.radius;
  if (gap > range) return false;
  out.clear();
  // Concentric spheres have no defined direction: +z by convention (documented).
  out.normal = dist > 0 ? Vec3(d / dist) : Vec3::UnitZ();
  out.gap = gap;
  out.type = ContactType::SphereSphere;
  out.normal_margin = kInf;  // the normal follows the centres continuously
  out.points.push_back({a.center + out.normal * (a.radius + 0.5 * gap), 0.0, gap, 0});
  return true;
}

bool sphere_polyhedron(const Sphere& a, const ConvexPolyhedron& b, double range, Manifold& out) {
  const Vec3& c = a.center;
  int fmax = 0;
  double smax = -kInf;
  for (int f = 0; f < int(b.face_normals.size()); ++f) {
    const double sd = b.face_normals[f].dot(c) - b.face_offsets[f];
    if (sd > smax) {
      smax = sd;
      fmax = f;
    }
  }
  if (smax - a.radius > range) return false;
  out.clear();
  out.type = ContactType::SphereFace;
  out.normal_margin = kInf;  // closest-point normal: continuous in the pose outside the block
  if (smax <= 0) {           // centre inside the block: push out through the nearest face
    // Another face takes over once its signed distance overtakes the nearest one's.
    double runner_up = -kInf;
    for (int f = 0; f < int(b.face_normals.size()); ++f)
      if (f != fmax) runner_up = std::max(runner_up, b.face_normals[f].dot(c) - b.face_offsets[f]);
    out.normal_margin = smax - runner_up;
    out.normal = -b.face_normals[fmax];
    out.gap = smax - a.radius;
    out.points.push_back({c + out.normal * (a.radius + 0.5 * out.gap), 0.0, out.gap,
                          feature_id(FeatureKind::None, 0, FeatureKind::Face, fmax)});
    return true;
  }
  // Centre outside: closest point of the surface (a face interior, an edge or a vertex).
  const PolyhedronTopology& t = *b.topology;
  double best = kInf;
  Vec3 p = Vec3::Zero();
  Feature feat;
  for (int f = 0; f < t.face_count(); ++f) {
    const Vec3& n = b.face_normals[f];
    const double sd = n.dot(c) - b.face_offsets[f];
    if (sd <= 0 || sd >= best) continue;
    const Vec3 q = c - sd * n;
    bool inside = true;
    for (int k = t.face_begin[f]; k < t.face_begin[f + 1] && inside; ++k) {
      const Edge& e = t.edges[t.face_edge[k]];
      const Vec3& u = b.vertices[t.face_vertex[k]];
      const Vec3& w = b.vertices[e.v0 == t.face_vertex[k] ? e.v1 : e.v0];
      inside = (w - u).cross(q - u).dot(n) >= 0;
    }
    if (inside) {
      best = sd;
      p = q;
      feat = {FeatureKind::Face, f};
    }
  }
  for (int e = 0; e < int(t.edges.size()); ++e) {
    const Vec3& u = b.vertices[t.edges[e].v0];
    const Vec3 d = b.vertices[t.edges[e].v1] - u;
    const double s = std::clamp(d.dot(c - u) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
    const Vec3 q = u + s * d;
    const double dist = (c - q).norm();
    if (dist < best) {
      best = dist;
      p = q;
      feat = s <= 0 ? Feature{FeatureKind::Vertex, t.edges[e].v0}
                    : (s >= 1 ? Feature{FeatureKind::Vertex, t.edges[e].v1} : Feature{FeatureKind::Edge, e});
    }
  }
  const double gap = best - a.radius;
  if (gap > range) return false;
  out.normal = (p - c) / best;
  out.gap = gap;
  out.type = feat.kind == FeatureKind::Face
      ? ContactType::SphereFace
      : (feat.kind == FeatureKind::Edge ? ContactType::SphereEdge : ContactType::SphereVertex);
  out.points.push_back(
      {c + out.normal * (a.radius + 0.5 * gap), 0.0, gap, feature_id(FeatureKind::None, 0, feat.kind, feat.index)});
  return true;
}

bool halfspace_sphere(const HalfSpace& a, const Sphere& b, double range, Manifold& out) {
  const double gap = a.normal.dot(b.center) - a.offset - b.radius;
  if (gap > range) return false;
  out.clear();
  out.normal = a.normal;
  out.gap = gap;
  out.normal_margin = kInf;  // the wall's normal is fixed
  out.type = ContactType::SphereFace;
  out.points.push_back({b.center - a.normal * (b.radius + 0.5 * gap), 0.0, gap, 0});
  return true;
}

}  // namespace talus::contact
