#pragma once
// Test shapes for contact/: boxes, and small random convex polyhedra from a brute-force hull (independent of
// blocks/ builders), random rotations, posing helpers.
#include <algorithm>
#include <cmath>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "contact/shape.hpp"
#include "core/rng.hpp"

namespace talus::contact::test {

inline ConvexPolyhedron box_shape(const Vec3& half) {
  return ConvexPolyhedron::from_block(blocks::Polyhedron::box(-half, half), Vec3::Zero());
}

/// Convex hull of a few points in general position (brute force over triples, O(n^4); n <= 16).
/// Faces are merged when their points are coplanar within 1e-12 of the size.
inline blocks::Polyhedron hull_of(const std::vector<Vec3>& pts) {
  const int n = int(pts.size());
  double size = 0;
  for (const Vec3& p : pts) size = std::max(size, p.norm());
  const double tol = 1e-12 * size;
  std::vector<blocks::Face> faces;
  std::vector<Vec3> normals;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Vec3 nrm = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
        if (nrm.norm() <= 1e-12 * size * size) continue;
        nrm.normalize();
        int pos = 0, neg = 0;
        for (const Vec3& p : pts) {
          const double d = nrm.dot(p - pts[i]);
          pos += d > tol;
          neg += d < -tol;
        }
        if (pos && neg) continue;
        if (pos) nrm = -nrm;
        bool seen = false;
        for (const Vec3& m : normals) seen = seen || (m - nrm).norm() < 1e-9;
        if (seen) continue;
        normals.push_back(nrm);
        std::vector<int> on;
        for (int q = 0; q < n; ++q)
          if (std::abs(nrm.dot(pts[q] - pts[i])) <= tol) on.push_back(q);
        Vec3 c = Vec3::Zero();
        for (int q : on) c += pts[q];
        c /= double(on.size());
        const Vec3 t1 = (pts[on[0]] - c).normalized(), t2 = nrm.cross(t1);
        std::sort(on.begin(), on.end(), [&](int x, int y) {
          return std::atan2(t2.dot(pts[x] - c), t1.dot(pts[x] - c)) <
              std::atan2(t2.dot(pts[y] - c), t1.dot(pts[y] - c));
        });
        blocks::Face f;
        f.loop = on;
        f.plane.normal = nrm;
        f.plane.offset = nrm.dot(pts[i]);
        faces.push_back(f);
      }
  return blocks::Polyhedron(pts, faces);
}

/// Random convex polyhedron: `count` points on an ellipsoid with semi-axes `half`, centred at its centroid.
inline ConvexPolyhedron random_polyhedron(Rng& rng, int count, const Vec3& half) {
  std::vector<Vec3> pts;
  for (int i = 0; i < count; ++i) pts.push_back(rng.unit_vector().cwiseProduct(half));
  const blocks::Polyhedron p = hull_of(pts);
  return ConvexPolyhedron::from_block(p, p.mass_properties().centroid);
}

inline Quat random_rotation(Rng& rng) {
  Eigen::Vector4d q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return Quat(q[0], q[1], q[2], q[3]);
}

inline ConvexPolyhedron at(const ConvexPolyhedron& s, const Vec3& position, const Quat& q = Quat::Identity()) {
  Pose p;
  p.position = position;
  p.orientation = q;
  return s.posed(p);
}

}  // namespace talus::contact::test
