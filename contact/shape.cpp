#include "contact/shape.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/error.hpp"

namespace talus::contact {

ConvexPolyhedron ConvexPolyhedron::from_block(const blocks::Polyhedron& block, const Vec3& reference_point) {
  if (block.faces().empty() || block.vertices().size() < 4)
    throw InputError("contact shape: block has no faces or fewer than 4 vertices");
  auto topo = std::make_shared<PolyhedronTopology>();
  ConvexPolyhedron s;
  s.vertices.reserve(block.vertices().size());
  for (const Vec3& v : block.vertices()) s.vertices.push_back(v - reference_point);
  std::map<std::pair<int, int>, int> edge_of;  // (min, max) vertex pair -> edge index
  topo->face_begin.push_back(0);
  const int nv = int(s.vertices.size());
  for (int f = 0; f < int(block.faces().size()); ++f) {
    const blocks::Face& face = block.faces()[f];
    const int m = int(face.loop.size());
    if (m < 3) throw InputError("contact shape: face " + std::to_string(f) + " has fewer than 3 vertices");
    for (int k = 0; k < m; ++k) {
      const int u = face.loop[k], w = face.loop[(k + 1) % m];
      if (u < 0 || u >= nv || w < 0 || w >= nv || u == w)
        throw InputError("contact shape: face " + std::to_string(f) + " has an invalid vertex index");
      const auto key = std::minmax(u, w);
      auto it = edge_of.find(key);
      int e;
      if (it == edge_of.end()) {
        e = int(topo->edges.size());
        topo->edges.push_back(Edge{u, w, f, -1});
        edge_of.emplace(key, e);
      } else {
        e = it->second;
        Edge& ed = topo->edges[e];
        if (ed.right != -1 || ed.v0 != w)
          throw InputError("contact shape: edge " + std::to_string(u) + "-" + std::to_string(w) +
                           " is not shared by exactly two consistently oriented faces");
        ed.right = f;
      }
      topo->face_vertex.push_back(u);
      topo->face_edge.push_back(e);
    }
    topo->face_begin.push_back(int(topo->face_vertex.size()));
    s.face_normals.push_back(face.plane.normal.normalized());
    s.face_offsets.push_back(face.plane.offset - s.face_normals.back().dot(reference_point));
  }
  for (const Edge& e : topo->edges)
    if (e.right == -1) throw InputError("contact shape: the block is not closed (an edge has one face)");
  // Vertex -> incident edges.
  std::vector<int> count(nv, 0);
  for (const Edge& e : topo->edges) {
    ++count[e.v0];
    ++count[e.v1];
  }
  topo->vertex_begin.assign(nv + 1, 0);
  for (int v = 0; v < nv; ++v) topo->vertex_begin[v + 1] = topo->vertex_begin[v] + count[v];
  topo->vertex_edge.assign(topo->vertex_begin.back(), -1);
  std::vector<int> fill(topo->vertex_begin.begin(), topo->vertex_begin.end() - 1);
  for (int e = 0; e < int(topo->edges.size()); ++e) {
    topo->vertex_edge[fill[topo->edges[e].v0]++] = e;
    topo->vertex_edge[fill[topo->edges[e].v1]++] = e;
  }
  s.topology = std::move(topo);
  s.center = Vec3::Zero();
  s.radius = 0.0;
  for (const Vec3& v : s.vertices) s.radius = std::max(s.radius, v.norm());
  s.min_width = std::numeric_limits<double>::infinity();
  for (const Vec3& n : s.face_normals) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : s.vertices) {
      lo = std::min(lo, n.dot(v));
      hi = std::max(hi, n.dot(v));
    }
    s.min_width = std::min(s.min_width, hi - lo);
  }
  s.update_finite();
  return s;
}

ConvexPolyhedron ConvexPolyhedron::posed(const Pose& pose) const {
  ConvexPolyhedron w;
  pose_into(pose, w);
  return w;
}

void ConvexPolyhedron::pose_into(const Pose& pose, ConvexPolyhedron& w) const {
  if (w.topology != topology) w.topology = topology;  // skips two atomic reference-count updates per step
  const Mat3 r = pose.orientation.normalized().toRotationMatrix();
  w.vertices.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) w.vertices[i] = pose.position + r * vertices[i];
  w.face_normals.resize(face_normals.size());
  w.face_offsets.resize(face_offsets.size());
  for (std::size_t f = 0; f < face_normals.size(); ++f) {
    w.face_normals[f] = r * face_normals[f];
    w.face_offsets[f] = face_offsets[f] + w.face_normals[f].dot(pose.position);
  }
  w.center = pose.apply(center);
  w.radius = radius;
  w.min_width = min_width;
  w.update_finite();
}

void ConvexPolyhedron::update_finite() {
  // x - x is 0 for a finite x and NaN otherwise: one branch-free sum checks every coordinate.
  double z = 0;
  for (const Vec3& v : vertices) z += (v.x() - v.x()) + (v.y() - v.y()) + (v.z() - v.z());
  for (const Vec3& n : face_normals) z += (n.x() - n.x()) + (n.y() - n.y()) + (n.z() - n.z());
  for (const double d : face_offsets) z += d - d;
  finite = topology != nullptr && !vertices.empty() && face_offsets.size() == face_normals.size() && z == 0 &&
      std::isfinite(radius);
}

blocks::Aabb ConvexPolyhedron::bounds() const {
  blocks::Aabb b;
  for (const Vec3& v : vertices) b.extend(v);
  return b;
}

Shape posed(const Shape& local, const Pose& pose) {
  switch (kind_of(local)) {
    case ShapeKind::Polyhedron: return std::get<ConvexPolyhedron>(local).posed(pose);
    case ShapeKind::Sphere: {
      Sphere s = std::get<Sphere>(local);
      s.center = pose.apply(s.center);
      return s;
    }
    case ShapeKind::HalfSpace: {
      const HalfSpace& h = std::get<HalfSpace>(local);
      HalfSpace w;
      w.normal = (pose.orientation.normalized() * h.normal).normalized();
      w.offset = h.offset + w.normal.dot(pose.position);
      return w;
    }
  }
  return local;
}

blocks::Aabb bounds(const Shape& world) {
  switch (kind_of(world)) {
    case ShapeKind::Polyhedron: return std::get<ConvexPolyhedron>(world).bounds();
    case ShapeKind::Sphere: {
      const Sphere& s = std::get<Sphere>(world);
      blocks::Aabb b;
      b.min = s.center.array() - s.radius;
      b.max = s.center.array() + s.radius;
      return b;
    }
    case ShapeKind::HalfSpace: {
      const HalfSpace& h = std::get<HalfSpace>(world);
      const double inf = std::numeric_limits<double>::infinity();
      blocks::Aabb b;
      b.min = Vec3::Constant(-inf);
      b.max = Vec3::Constant(inf);
      // Only an axis-aligned wall is bounded, on one side of one axis.
      for (int k = 0; k < 3; ++k) {
        if (std::abs(std::abs(h.normal[k]) - 1.0) < 1e-15) {
          if (h.normal[k] > 0) b.max[k] = h.offset;
          else b.min[k] = -h.offset;
        }
      }
      return b;
    }
  }
  return {};
}

}  // namespace talus::contact
