#include "blocks/polyhedron.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "blocks/detail.hpp"
#include "blocks/polygon.hpp"
#include "core/error.hpp"

namespace talus::blocks {

Polyhedron Polyhedron::box(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> v;
  for (int k = 0; k < 8; ++k) v.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  // Loops counter-clockwise seen from outside.
  const int loops[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  const Vec3 normals[6] = {-Vec3::UnitX(), Vec3::UnitX(), -Vec3::UnitY(), Vec3::UnitY(), -Vec3::UnitZ(), Vec3::UnitZ()};
  std::vector<Face> f(6);
  for (int i = 0; i < 6; ++i) {
    f[i].loop.assign(loops[i], loops[i] + 4);
    f[i].plane.normal = normals[i];
    f[i].plane.offset = normals[i].dot(v[loops[i][0]]);
  }
  return Polyhedron(std::move(v), std::move(f));
}

Aabb Polyhedron::bounds() const {
  Aabb b;
  for (const Vec3& p : vertices_) b.extend(p);
  return b;
}

Polyhedron Polyhedron::transformed(const Mat3& rotation, const Vec3& translation) const {
  Polyhedron out = *this;
  for (Vec3& p : out.vertices_) p = rotation * p + translation;
  for (Face& f : out.faces_) {
    f.plane.normal = rotation * f.plane.normal;
    f.plane.offset = f.plane.normal.dot(out.vertices_[f.loop.front()]);
  }
  return out;
}

double Polyhedron::volume() const {
  if (vertices_.empty()) return 0.0;
  const Vec3 ref = vertices_[0];
  double vol = 0.0;
  for (const Face& f : faces_) {
    const Vec3 a = vertices_[f.loop[0]] - ref;
    for (std::size_t i = 1; i + 1 < f.loop.size(); ++i)
      vol += a.dot((vertices_[f.loop[i]] - ref).cross(vertices_[f.loop[i + 1]] - ref));
  }
  return vol / 6.0;
}

MassProperties Polyhedron::mass_properties() const {
  MassProperties m;
  if (vertices_.empty()) return m;
  // Integrate over tetrahedra (ref, a, b, c) fanned from each face; ref is the vertex mean, which keeps
  // the coordinates small and the sums well conditioned.
  Vec3 ref = Vec3::Zero();
  for (const Vec3& p : vertices_) ref += p;
  ref /= double(vertices_.size());
  double vol = 0.0;
  Vec3 first = Vec3::Zero();   // integral of x dV (about ref)
  Mat3 second = Mat3::Zero();  // integral of x x^T dV (about ref)
  for (const Face& f : faces_) {
    const Vec3 a = vertices_[f.loop[0]] - ref;
    for (std::size_t i = 1; i + 1 < f.loop.size(); ++i) {
      const Vec3 b = vertices_[f.loop[i]] - ref, c = vertices_[f.loop[i + 1]] - ref;
      const double v = a.dot(b.cross(c)) / 6.0;  // signed volume of (0, a, b, c)
      const Vec3 s = a + b + c;
      vol += v;
      first += v * s / 4.0;
      // For a tetrahedron with vertices p_i: int x x^T = V/20 (sum p_i p_i^T + (sum p_i)(sum p_i)^T); p_0 = 0.
      second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  m.volume = vol;
  if (vol <= 0) return m;
  const Vec3 c = first / vol;
  m.centroid = ref + c;
  const Mat3 cov = second - vol * c * c.transpose();
  m.inertia = cov.trace() * Mat3::Identity() - cov;
  Eigen::SelfAdjointEigenSolver<Mat3> es(m.inertia);
  m.principal_moments = es.eigenvalues();
  m.principal_axes = es.eigenvectors();
  if (m.principal_axes.determinant() < 0) m.principal_axes.col(2) *= -1.0;
  return m;
}

}  // namespace talus::blocks

namespace talus::blocks {

namespace {
std::string fmt(double x) {
  std::ostringstream s;
  s << std::setprecision(3) << x;
  return s.str();
}

/// A polyhedron from the faces `faces` over the vertex pool `pool`, keeping only used vertices.
Polyhedron compact(const std::vector<Vec3>& pool, std::vector<Face> faces) {
  std::vector<int> map(pool.size(), -1);
  std::vector<Vec3> verts;
  for (Face& f : faces)
    for (int& i : f.loop) {
      if (map[i] < 0) {
        map[i] = int(verts.size());
        verts.push_back(pool[i]);
      }
      i = map[i];
    }
  return Polyhedron(std::move(verts), std::move(faces));
}

/// The plane crosses the block only within rounding noise of the tolerance band and the cut polygon
/// could not be closed: the block is not cut and goes to the side it mostly lies on.
SplitResult degenerate_split(const Polyhedron& poly, const std::vector<double>& dist) {
  SplitResult r;
  const double hi = *std::max_element(dist.begin(), dist.end());
  const double lo = *std::min_element(dist.begin(), dist.end());
  (hi > -lo ? r.above : r.below) = poly;
  return r;
}
}  // namespace

std::vector<Vec3> Polyhedron::face_polygon(int f) const {
  std::vector<Vec3> out;
  out.reserve(faces_[f].loop.size());
  for (int i : faces_[f].loop) out.push_back(vertices_[i]);
  return out;
}

double Polyhedron::face_area(int f) const { return polygon_area(face_polygon(f)); }

Vec3 Polyhedron::face_centroid(int f) const { return polygon_centroid(face_polygon(f)); }

double Polyhedron::aspect_ratio() const {
  const MassProperties m = mass_properties();
  if (m.volume <= 0) return std::numeric_limits<double>::infinity();
  // Volume covariance C = tr(I)/2 * Id - I has eigenvalues (tr/2 - I_k); its square roots are the
  // principal extents up to a common factor.
  const double half_trace = 0.5 * m.principal_moments.sum();
  const double c_max = half_trace - m.principal_moments.minCoeff();
  const double c_min = half_trace - m.principal_moments.maxCoeff();
  if (c_min <= 0) return std::numeric_limits<double>::infinity();
  return std::sqrt(c_max / c_min);
}

std::string Polyhedron::validate(double tol) const {
  const int nv = int(vertices_.size()), nf = int(faces_.size());
  if (nv < 4) return "only " + std::to_string(nv) + " vertices (a polyhedron needs at least 4)";
  if (nf < 4) return "only " + std::to_string(nf) + " faces (a polyhedron needs at least 4)";
  for (int i = 0; i < nv; ++i) {
    if (!vertices_[i].allFinite()) return "vertex " + std::to_string(i) + " is not finite";
    for (int j = i + 1; j < nv; ++j)
      if ((vertices_[i] - vertices_[j]).norm() <= tol)
        return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " coincide within " + fmt(tol) + " m";
  }
  std::vector<int> used(nv, 0);
  std::map<std::pair<int, int>, int> edges;  // directed edge -> count
  for (int f = 0; f < nf; ++f) {
    const Face& face = faces_[f];
    const std::string name = "face " + std::to_string(f);
    if (face.loop.size() < 3) return name + " has " + std::to_string(face.loop.size()) + " vertices";
    if (std::abs(face.plane.normal.norm() - 1.0) > 1e-9) return name + " has a normal that is not a unit vector";
    for (std::size_t k = 0; k < face.loop.size(); ++k) {
      const int a = face.loop[k], b = face.loop[(k + 1) % face.loop.size()];
      if (a < 0 || a >= nv) return name + " refers to vertex " + std::to_string(a) + " which does not exist";
      if (a == b) return name + " repeats vertex " + std::to_string(a);
      used[a] = 1;
      if (++edges[{a, b}] > 1)
        return "edge " + std::to_string(a) + "-" + std::to_string(b) + " is used twice in the same direction";
      const double s = std::abs(face.plane.signed_distance(vertices_[a]));
      if (s > tol) return name + " is not planar by " + fmt(s) + " m";
    }
    const std::vector<Vec3> poly = face_polygon(f);
    const Vec3 newell = polygon_normal(poly);
    if (newell.dot(face.plane.normal) <= 0) return name + ": loop is not counter-clockwise about its outward normal";
    for (int i = 0; i < nv; ++i) {
      const double s = face.plane.signed_distance(vertices_[i]);
      if (s > tol)
        return "not convex: vertex " + std::to_string(i) + " is " + fmt(s) + " m outside the plane of " + name;
    }
  }
  for (int i = 0; i < nv; ++i)
    if (!used[i]) return "vertex " + std::to_string(i) + " is in no face";
  for (const auto& [e, c] : edges) {
    (void)c;
    if (!edges.count({e.second, e.first}))
      return "not closed: edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " has no opposite face";
  }
  const int ne = int(edges.size()) / 2;
  if (nv - ne + nf != 2) return "Euler characteristic V - E + F = " + std::to_string(nv - ne + nf) + ", expected 2";
  const double vol = volume();
  if (!(vol > 0)) return "volume " + fmt(vol) + " m^3 is not positive";
  return {};
}

Polyhedron Polyhedron::from_points(const std::vector<Vec3>& input, double tol) {
  // Coordinates beyond 1e100 m overflow volume and inertia (x^5) in double precision.
  constexpr double kMaxCoordinate = 1e100;
  std::vector<Vec3> points;
  for (const Vec3& p : input) {
    if (!p.allFinite()) throw InputError("from_points: a point is not finite");
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) throw InputError("from_points: a coordinate exceeds 1e100 m");
    // Points within the tolerance are one vertex: the same test validate() applies to vertices.
    bool dup = false;
    for (const Vec3& q : points) dup = dup || (q - p).norm() <= tol;
    if (!dup) points.push_back(p);
  }
  const std::vector<std::array<int, 3>> tris = hull_triangles(points);
  if (tris.empty()) throw InputError("from_points: the points are coplanar or collinear (no volume)");
  const int nt = int(tris.size());
  std::vector<Plane> planes(nt);
  std::map<std::pair<int, int>, int> tri_of_edge;
  for (int t = 0; t < nt; ++t) {
    const Vec3 &a = points[tris[t][0]], &b = points[tris[t][1]], &c = points[tris[t][2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    planes[t] = {n, n.dot((a + b + c) / 3.0)};
    for (int k = 0; k < 3; ++k) tri_of_edge[{tris[t][k], tris[t][(k + 1) % 3]}] = t;
  }
  // Merge neighbouring triangles whose planes agree within the tolerance (union-find).
  std::vector<int> parent(nt);
  for (int t = 0; t < nt; ++t) parent[t] = t;
  auto root = [&](int t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  auto coplanar = [&](int s, int t) {
    if (planes[s].normal.dot(planes[t].normal) <= 0) return false;
    for (int k = 0; k < 3; ++k)
      if (std::abs(planes[s].signed_distance(points[tris[t][k]])) > tol ||
          std::abs(planes[t].signed_distance(points[tris[s][k]])) > tol)
        return false;
    return true;
  };
  for (const auto& [e, t] : tri_of_edge) {
    auto it = tri_of_edge.find({e.second, e.first});
    if (it != tri_of_edge.end() && coplanar(t, it->second)) parent[root(t)] = root(it->second);
  }
  std::map<int, std::map<int, int>> next_of_group;  // group -> boundary edge a -> b
  for (const auto& [e, t] : tri_of_edge) {
    auto it = tri_of_edge.find({e.second, e.first});
    if (it == tri_of_edge.end() || root(it->second) != root(t)) next_of_group[root(t)][e.first] = e.second;
  }
  std::vector<Face> faces;
  for (const auto& [g, next] : next_of_group) {
    (void)g;
    Face f;
    const int start = next.begin()->first;
    int x = start;
    do {
      f.loop.push_back(x);
      auto it = next.find(x);
      if (it == next.end() || f.loop.size() > next.size())
        throw InputError("from_points: hull face boundary is not a single loop");
      x = it->second;
    } while (x != start);
    std::vector<Vec3> poly;
    for (int i : f.loop) poly.push_back(points[i]);
    const Vec3 n = polygon_normal(poly).normalized();
    double d = 0.0;
    for (const Vec3& p : poly) d += n.dot(p);
    f.plane = {n, d / double(poly.size())};
    faces.push_back(std::move(f));
  }
  Polyhedron out = compact(points, std::move(faces));
  // A hull that is flat or needle-thin within the tolerance is not a block; say so rather than return
  // one with zero volume or a degenerate face. A tolerance below 1e-12 of the block's size is inside the
  // rounding band of its coordinates, so the check uses at least that (for blocks up to 1e6 m across;
  // beyond, no size-relative tolerance keeps distinct vertices apart: docs/reliability.md, limits).
  const double check_tol = out.size() > 1e6 ? tol : std::max(tol, 1e-12 * out.size());
  if (const std::string why = out.validate(check_tol); !why.empty())
    throw InputError("from_points: the points do not bound a valid block within the tolerance " + fmt(check_tol) +
                     " m (" + why + ")");
  return out;
}

Polyhedron Polyhedron::from_halfspaces(const std::vector<Plane>& planes_in, double tol) {
  std::vector<Plane> planes;
  for (const Plane& p : planes_in) {
    const double len = p.normal.norm();
    if (!(len > 0) || !std::isfinite(p.offset))
      throw InputError("from_halfspaces: a plane has a zero or non-finite normal");
    planes.push_back({p.normal / len, p.offset / len});
  }
  // Candidate vertices: intersections of every triple of planes that satisfy every half-space.
  std::vector<Vec3> pts;
  const int n = int(planes.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Mat3 a;
        a.row(0) = planes[i].normal;
        a.row(1) = planes[j].normal;
        a.row(2) = planes[k].normal;
        if (std::abs(a.determinant()) < 1e-12) continue;
        const Vec3 x = a.partialPivLu().solve(Vec3(planes[i].offset, planes[j].offset, planes[k].offset));
        bool inside = x.allFinite();
        for (int m = 0; m < n && inside; ++m) inside = planes[m].signed_distance(x) <= tol;
        if (!inside) continue;
        bool dup = false;
        for (const Vec3& q : pts) dup = dup || (q - x).norm() <= tol;
        if (!dup) pts.push_back(x);
      }
  if (pts.size() < 4) throw InputError("from_halfspaces: the half-spaces do not bound a region with volume");
  Polyhedron hull = from_points(pts, tol);
  for (Face& f : hull.faces_) {
    int best = -1;
    for (int m = 0; m < n && best < 0; ++m) {
      if (planes[m].normal.dot(f.plane.normal) < 0.5) continue;
      bool on = true;
      for (int v : f.loop) on = on && std::abs(planes[m].signed_distance(hull.vertices_[v])) <= tol;
      if (on) best = m;
    }
    if (best < 0) throw InputError("from_halfspaces: the half-spaces do not bound a finite region");
    f.plane = planes[best];
  }
  return hull;
}

int classify(const Vec3& p, const Plane& plane, double tol) {
  const double s = plane.signed_distance(p);
  // Rounding error bound of n.p - d evaluated in double precision (3 products, 3 sums).
  const double mag = std::abs(plane.normal.x() * p.x()) + std::abs(plane.normal.y() * p.y()) +
      std::abs(plane.normal.z() * p.z()) + std::abs(plane.offset);
  const double err = 8.0 * std::numeric_limits<double>::epsilon() * mag;
  const double a = std::abs(s);
  if (a > tol + err) return s > 0 ? 1 : -1;
  if (a < tol - err) return 0;
  return exact_classify(p, plane, tol);
}

SplitResult split(const Polyhedron& poly, const Plane& plane, double tol) {
  SplitResult r;
  const std::vector<Vec3>& V = poly.vertices();
  const std::vector<Face>& F = poly.faces();
  const int nv = int(V.size());
  // Scratch buffers reused across calls: the cutter makes ~1e5 splits and malloc dominated otherwise.
  thread_local std::vector<signed char> side, on;
  thread_local std::vector<double> dist;
  thread_local std::vector<Vec3> P;
  thread_local std::vector<std::pair<std::uint64_t, int>> made;
  thread_local std::vector<int> loop_b, loop_a, next;
  side.resize(nv);
  dist.resize(nv);
  bool below = false, above = false;
  for (int i = 0; i < nv; ++i) {
    dist[i] = plane.signed_distance(V[i]);
    side[i] = static_cast<signed char>(classify(V[i], plane, tol));
    below = below || side[i] < 0;
    above = above || side[i] > 0;
  }
  if (!above) {
    r.below = poly;
    return r;
  }
  if (!below) {
    r.above = poly;
    return r;
  }

  P.assign(V.begin(), V.end());         // original vertices followed by the new ones
  on.assign(side.begin(), side.end());  // side of every vertex in P (new ones are 0)
  made.clear();                         // edge key -> new vertex index
  auto cross_point = [&](int a, int b) {
    const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
    for (const auto& [k, idx] : made)
      if (k == key) return idx;
    // Canonical order (lexicographic in position) so both blocks sharing the edge compute the same bits.
    const bool swap = std::lexicographical_compare(V[b].data(), V[b].data() + 3, V[a].data(), V[a].data() + 3);
    const int u = swap ? b : a, w = swap ? a : b;
    const double t = dist[u] / (dist[u] - dist[w]);
    const Vec3 x = V[u] + t * (V[w] - V[u]);
    // A crossing within the tolerance of a vertex already on the plane (an original one, or the
    // crossing of another edge) is that vertex: two crossed edges nearly meeting at the plane (of two
    // planes nearly parallel to each other, like a joint 0.001 deg off a box face) would otherwise leave
    // an edge shorter than the tolerance, two vertices that validate() takes as one.
    for (int c = 0; c < int(P.size()); ++c)
      if (on[c] == 0 && (P[c] - x).norm() <= tol) {
        made.emplace_back(key, c);
        return c;
      }
    P.push_back(x);
    on.push_back(0);
    made.emplace_back(key, int(P.size()) - 1);
    return int(P.size()) - 1;
  };
  // A loop that met such a merged vertex twice in a row keeps it once.
  auto drop_repeats = [](std::vector<int>& loop) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < loop.size(); ++k)
      if (n == 0 || loop[n - 1] != loop[k]) loop[n++] = loop[k];
    while (n > 1 && loop[n - 1] == loop[0]) --n;
    loop.resize(n);
  };

  std::vector<Face> fb, fa;
  fb.reserve(F.size() + 1);
  fa.reserve(F.size() + 1);
  for (const Face& f : F) {
    loop_b.clear();
    loop_a.clear();
    const std::size_t m = f.loop.size();
    bool has_b = false, has_a = false;
    for (std::size_t k = 0; k < m; ++k) {
      const int a = f.loop[k], b = f.loop[(k + 1) % m];
      if (side[a] <= 0) loop_b.push_back(a);
      if (side[a] >= 0) loop_a.push_back(a);
      has_b = has_b || side[a] < 0;
      has_a = has_a || side[a] > 0;
      if (side[a] * side[b] < 0) {
        const int x = cross_point(a, b);
        loop_b.push_back(x);
        loop_a.push_back(x);
      }
    }
    drop_repeats(loop_b);
    drop_repeats(loop_a);
    if (has_b && loop_b.size() >= 3) {
      fb.push_back(f);
      fb.back().loop = loop_b;
    }
    if (has_a && loop_a.size() >= 3) {
      fa.push_back(f);
      fa.back().loop = loop_a;
    }
  }

  // Cap loop of the lower part: the on-plane edges u->v of its faces, reversed and chained.
  next.assign(P.size(), -1);
  int start = -1, n_edges = 0;
  for (const Face& f : fb) {
    const std::size_t m = f.loop.size();
    for (std::size_t k = 0; k < m; ++k) {
      const int u = f.loop[k], v = f.loop[(k + 1) % m];
      if (on[u] == 0 && on[v] == 0) {
        if (next[v] != -1) return degenerate_split(poly, dist);
        next[v] = u;
        start = v;
        ++n_edges;
      }
    }
  }
  std::vector<int> cap;
  for (int x = start; x != -1 && int(cap.size()) <= n_edges; x = next[x]) {
    cap.push_back(x);
    if (next[x] == start) break;
  }
  if (int(cap.size()) != n_edges || n_edges < 3 || next[cap.back()] != start || fb.size() < 3 || fa.size() < 3)
    return degenerate_split(poly, dist);

  Face cap_b;
  cap_b.loop = cap;
  cap_b.plane = plane;
  Face cap_a = cap_b;
  std::reverse(cap_a.loop.begin(), cap_a.loop.end());
  cap_a.plane = {-plane.normal, -plane.offset};
  fb.push_back(cap_b);
  fa.push_back(cap_a);
  r.below = compact(P, std::move(fb));
  r.above = compact(P, std::move(fa));
  // A side left flat by merged crossings (all of it within the tolerance of the plane) is no block.
  if (!(r.below.volume() > 0.0) || !(r.above.volume() > 0.0)) return degenerate_split(poly, dist);
  r.below_cap = int(r.below.faces().size()) - 1;
  r.above_cap = int(r.above.faces().size()) - 1;
  return r;
}

}  // namespace talus::blocks
