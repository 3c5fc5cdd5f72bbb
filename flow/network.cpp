// Network builder: fracture pieces clipped to the domain box, intersection and boundary traces,
// clusters (union-find), isolated-cluster and dead-end removal. Rules: docs/flow.md, "Network rules".
#include "flow/network.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "blocks/polygon.hpp"
#include "blocks/polyhedron.hpp"
#include "core/error.hpp"

namespace talus::flow {

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

/// A polygon with, per edge i (vertex i to i+1), the box face it lies on (-1: none).
struct TaggedPolygon {
  std::vector<Vec3> p;
  std::vector<int> face;
};

/// Keeps the part with n.x <= d (+ tol) of a convex polygon (Sutherland-Hodgman); the new closing
/// edge gets tag `tag`, the others keep theirs.
TaggedPolygon clip(const TaggedPolygon& in, const Vec3& n, double d, int tag, double tol) {
  TaggedPolygon out;
  const std::size_t m = in.p.size();
  std::vector<double> s(m);
  for (std::size_t i = 0; i < m; ++i) s[i] = n.dot(in.p[i]) - d;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    const bool in_i = s[i] <= tol, in_j = s[j] <= tol;
    if (in_i) {
      out.p.push_back(in.p[i]);
      out.face.push_back(in.face[i]);
    }
    if (in_i != in_j) {
      const double t = std::clamp(s[i] / (s[i] - s[j]), 0.0, 1.0);
      out.p.push_back(in.p[i] + t * (in.p[j] - in.p[i]));
      out.face.push_back(in_i ? tag : in.face[i]);  // leaving: along the cut; entering: along edge i
    }
  }
  return out;
}

/// Removes consecutive vertices closer than tol (and their zero-length edges).
void drop_short_edges(TaggedPolygon& t, double tol) {
  TaggedPolygon o;
  for (std::size_t i = 0; i < t.p.size(); ++i) {
    if (!o.p.empty() && (t.p[i] - o.p.back()).norm() <= tol) {
      if (t.face[i] >= 0) o.face.back() = t.face[i];
      continue;
    }
    o.p.push_back(t.p[i]);
    o.face.push_back(t.face[i]);
  }
  while (o.p.size() > 1 && (o.p.front() - o.p.back()).norm() <= tol) {
    if (o.face.back() >= 0 && o.face[o.face.size() - 2] < 0) o.face[o.face.size() - 2] = o.face.back();
    o.p.pop_back();
    o.face.pop_back();
  }
  t = std::move(o);
}

Vec3 face_normal(int f) {
  Vec3 n = Vec3::Zero();
  n[f / 2] = (f % 2) ? 1.0 : -1.0;
  return n;
}
double face_offset(int f, const Vec3& lo, const Vec3& hi) { return (f % 2) ? hi[f / 2] : -lo[f / 2]; }

/// The segment where the convex polygon `poly` meets the plane (n, d), as parameters along `dir` from
/// `base`; false if it does not reach the plane (beyond tol).
bool chord(const std::vector<Vec3>& poly, const Vec3& n, double d, double tol, const Vec3& base, const Vec3& dir,
           double& t0, double& t1) {
  const std::size_t m = poly.size();
  std::vector<double> s(m);
  for (std::size_t i = 0; i < m; ++i) s[i] = n.dot(poly[i]) - d;
  t0 = 1e300, t1 = -1e300;
  auto add = [&](const Vec3& x) {
    const double t = dir.dot(x - base);
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  };
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    if (std::abs(s[i]) <= tol) add(poly[i]);
    if ((s[i] > tol && s[j] < -tol) || (s[i] < -tol && s[j] > tol)) {
      const double t = s[i] / (s[i] - s[j]);
      add(poly[i] + t * (poly[j] - poly[i]));
    }
  }
  return t0 <= t1;
}

bool all_within(const std::vector<Vec3>& poly, const Vec3& n, double d, double tol) {
  for (const Vec3& x : poly)
    if (std::abs(n.dot(x) - d) > tol) return false;
  return true;
}

void set_frame(NetworkFracture& f) {
  f.u = f.normal.unitOrthogonal();
  f.v = f.normal.cross(f.u);
  f.origin = blocks::polygon_centroid(f.polygon);
  f.area = blocks::polygon_area(f.polygon);
}

/// Pieces of every fracture clipped to the box, with their boundary traces (appended to `traces`).
void clip_pieces(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi,
                 const NetworkSettings& s, double tol, Network& net) {
  const Vec3 centre = 0.5 * (lo + hi);
  const double extent = (hi - lo).norm();
  for (const blocks::Fracture& fr : fractures) {
    bool inside = false;
    int piece_no = 0;
    for (std::vector<Vec3>& poly : fracture_pieces(fr, s.disc_sides, centre, extent)) {
      TaggedPolygon t{std::move(poly), {}};
      t.face.assign(t.p.size(), -1);
      for (int f = 0; f < 6 && t.p.size() >= 3; ++f) t = clip(t, face_normal(f), face_offset(f, lo, hi), f, tol);
      drop_short_edges(t, tol);
      const int patch = fr.shape == blocks::FractureShape::Patches ? piece_no : -1;
      ++piece_no;
      if (t.p.size() < 3 || !(blocks::polygon_area(t.p) > tol * tol)) continue;
      inside = true;
      ++net.stats.pieces;
      bool on_face = false;
      for (int f = 0; f < 6; ++f) on_face |= all_within(t.p, face_normal(f), face_offset(f, lo, hi), tol);
      if (on_face) {
        ++net.stats.on_boundary;
        continue;
      }
      NetworkFracture nf;
      nf.source = fr.id;
      nf.patch = patch;
      nf.joint_set = fr.joint_set;
      nf.polygon = t.p;
      nf.normal = fr.plane.normal;
      set_frame(nf);
      nf.radius = fr.shape == blocks::FractureShape::Disc ? fr.radius : std::sqrt(nf.area / kPi);
      const int id = int(net.fractures.size());
      const std::size_t m = t.p.size();
      for (std::size_t i = 0; i < m; ++i) {
        int face = t.face[i];
        const Vec3 &a = t.p[i], &b = t.p[(i + 1) % m];
        if (face < 0)  // an edge of the fracture itself that lies in a face of the box
          for (int f = 0; f < 6 && face < 0; ++f)
            if (all_within({a, b}, face_normal(f), face_offset(f, lo, hi), tol)) face = f;
        if (face < 0 || (b - a).norm() <= tol) continue;
        nf.traces.push_back(int(net.traces.size()));
        nf.faces |= std::uint8_t(1u << face);
        net.traces.push_back({id, -1, face, a, b});
      }
      net.fractures.push_back(std::move(nf));
    }
    if (!inside) ++net.stats.outside;
  }
}

/// The intersection trace of pieces i and j, or false (parallel, apart, touching in a point, shorter
/// than tol). Sets `coplanar` when the two lie in one plane within tol.
bool intersect(const NetworkFracture& A, const NetworkFracture& B, double tol, Trace& out, bool& coplanar) {
  coplanar = false;
  const double da = A.normal.dot(A.origin), db = B.normal.dot(B.origin);
  if (all_within(A.polygon, B.normal, db, tol) || all_within(B.polygon, A.normal, da, tol)) {
    coplanar = true;
    return false;
  }
  Vec3 dir = A.normal.cross(B.normal);
  const double sn = dir.norm();
  if (sn < 1e-12) return false;  // parallel and apart (coplanar was caught above)
  dir /= sn;
  const Vec3 base = A.origin;
  double a0, a1, b0, b1;
  if (!chord(A.polygon, B.normal, db, tol, base, dir, a0, a1)) return false;
  if (!chord(B.polygon, A.normal, da, tol, base, dir, b0, b1)) return false;
  const double t0 = std::max(a0, b0), t1 = std::min(a1, b1);
  if (t1 - t0 <= tol) return t1 - t0 > -tol ? (out.face = -2, false) : false;  // -2: touches, too short
  // A point of the line: the least-norm solution of n_A.x = d_A, n_B.x = d_B (relative to base).
  const double c = A.normal.dot(B.normal);
  const double ra = da - A.normal.dot(base), rb = db - B.normal.dot(base);
  const double den = 1.0 - c * c;
  const Vec3 on = base + ((ra - c * rb) / den) * A.normal + ((rb - c * ra) / den) * B.normal;
  const double ton = dir.dot(on - base);
  out.p = on + (t0 - ton) * dir;
  out.q = on + (t1 - ton) * dir;
  return true;
}

/// Keeps the fractures with keep[i] != 0, renumbering traces and clusters.
void compact(Network& net, const std::vector<char>& keep) {
  std::vector<int> remap(net.fractures.size(), -1);
  std::vector<NetworkFracture> kept;
  for (std::size_t i = 0; i < net.fractures.size(); ++i)
    if (keep[i]) {
      remap[i] = int(kept.size());
      kept.push_back(std::move(net.fractures[i]));
    }
  std::vector<Trace> traces;
  for (Trace t : net.traces) {
    if (remap[t.a] < 0 || (t.b >= 0 && remap[t.b] < 0)) continue;
    t.a = remap[t.a];
    if (t.b >= 0) t.b = remap[t.b];
    traces.push_back(t);
  }
  net.fractures = std::move(kept);
  net.traces = std::move(traces);
  for (auto& f : net.fractures) f.traces.clear();
  for (int k = 0; k < int(net.traces.size()); ++k) {
    net.fractures[net.traces[k].a].traces.push_back(k);
    if (net.traces[k].b >= 0) net.fractures[net.traces[k].b].traces.push_back(k);
  }
}

struct Box {
  Vec3 lo, hi;
};

void find_intersections(Network& net, double tol) {
  const int n = int(net.fractures.size());
  std::vector<Box> box(n);
  for (int i = 0; i < n; ++i) {
    box[i] = {Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (const Vec3& p : net.fractures[i].polygon) {
      box[i].lo = box[i].lo.cwiseMin(p);
      box[i].hi = box[i].hi.cwiseMax(p);
    }
  }
  // Sweep and prune along the axis of largest extent.
  const Vec3 ext = net.hi - net.lo;
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (ext[k] > ext[axis]) axis = k;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return box[a].lo[axis] < box[b].lo[axis]; });
  std::vector<char> removed(n, 0);
  std::vector<std::pair<int, int>> pairs;
  for (int ii = 0; ii < n; ++ii) {
    const int i = order[ii];
    for (int jj = ii + 1; jj < n && box[order[jj]].lo[axis] <= box[i].hi[axis] + tol; ++jj) {
      const int j = order[jj];
      bool overlap = true;
      for (int k = 0; k < 3; ++k) overlap &= box[i].lo[k] <= box[j].hi[k] + tol && box[j].lo[k] <= box[i].hi[k] + tol;
      if (overlap) pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  // Coplanar overlaps first (rule: the piece of higher index is removed), then the traces.
  for (auto [i, j] : pairs) {
    Trace t;
    bool coplanar = false;
    if (removed[i] || removed[j]) continue;
    intersect(net.fractures[i], net.fractures[j], tol, t, coplanar);
    if (coplanar &&
        blocks::polygon_polygon_overlap(net.fractures[i].polygon, net.fractures[j].polygon, net.fractures[i].normal) >
            tol * tol) {
      removed[j] = 1;
      ++net.stats.coplanar_removed;
      net.stats.coplanar_ids.push_back(net.fractures[j].source);
    }
  }
  for (auto [i, j] : pairs) {
    if (removed[i] || removed[j]) continue;
    Trace t;
    bool coplanar = false;
    if (intersect(net.fractures[i], net.fractures[j], tol, t, coplanar)) {
      t.a = i, t.b = j, t.face = -1;
      net.fractures[i].traces.push_back(int(net.traces.size()));
      net.fractures[j].traces.push_back(int(net.traces.size()));
      net.traces.push_back(t);
    } else if (t.face == -2) {
      ++net.stats.short_traces;
    }
  }
  if (net.stats.coplanar_removed == 0) return;
  std::vector<char> keep(n);
  for (int i = 0; i < n; ++i) keep[i] = !removed[i];
  compact(net, keep);
}

void assign_clusters(Network& net) {
  net.clusters = find_clusters(net);
  for (int c = 0; c < int(net.clusters.size()); ++c)
    for (int f : net.clusters[c].fractures) net.fractures[f].cluster = c;
}

/// Dead-end rule: repeatedly remove fractures of fewer than two connections, a connection being a
/// distinct neighbouring fracture or a distinct boundary-condition face it touches.
void remove_dead_ends(Network& net, std::uint8_t bc_faces) {
  const int n = int(net.fractures.size());
  std::vector<char> keep(n, 1);
  std::vector<std::vector<int>> nb(n);
  for (const Trace& t : net.traces)
    if (t.b >= 0) {
      nb[t.a].push_back(t.b);
      nb[t.b].push_back(t.a);
    }
  std::vector<int> degree(n);
  for (int i = 0; i < n; ++i) {
    std::sort(nb[i].begin(), nb[i].end());
    nb[i].erase(std::unique(nb[i].begin(), nb[i].end()), nb[i].end());
    degree[i] = int(nb[i].size()) + std::popcount(unsigned(net.fractures[i].faces & bc_faces));
  }
  std::vector<int> queue;
  for (int i = 0; i < n; ++i)
    if (degree[i] < 2) queue.push_back(i);
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    if (!keep[i]) continue;
    keep[i] = 0;
    ++net.stats.dead_ends_removed;
    for (int j : nb[i])
      if (keep[j] && --degree[j] < 2) queue.push_back(j);
  }
  compact(net, keep);
}

}  // namespace

int Network::intersections() const {
  return int(std::count_if(traces.begin(), traces.end(), [](const Trace& t) { return t.b >= 0; }));
}

std::vector<std::vector<Vec3>> fracture_pieces(const blocks::Fracture& f, int disc_sides, const Vec3& near,
                                               double extent) {
  const Vec3 n = f.plane.normal, u = n.unitOrthogonal(), v = n.cross(u);
  switch (f.shape) {
    case blocks::FractureShape::Polygon: return {f.polygon};
    case blocks::FractureShape::Disc: {
      // Regular N-gon of the disc's area: R^2 N sin(2 pi / N) / 2 = pi r^2.
      const double R = f.radius * std::sqrt(2 * kPi / (disc_sides * std::sin(2 * kPi / disc_sides)));
      std::vector<Vec3> p;
      for (int k = 0; k < disc_sides; ++k) {
        const double a = 2 * kPi * k / disc_sides;
        p.push_back(f.center + R * (std::cos(a) * u + std::sin(a) * v));
      }
      return {p};
    }
    case blocks::FractureShape::Persistent:
    case blocks::FractureShape::Patches: {
      const Vec3 c = near - n * (n.dot(near) - f.plane.offset);  // the point of the plane nearest `near`
      const double h = 2 * extent;
      std::vector<Vec3> square = {c - h * u - h * v, c + h * u - h * v, c + h * u + h * v, c - h * u + h * v};
      if (f.shape == blocks::FractureShape::Persistent) return {square};
      return blocks::patch_squares(f, square);
    }
  }
  return {};
}

std::vector<Cluster> find_clusters(const Network& net) {
  const int n = int(net.fractures.size());
  UnionFind uf(n);
  for (const Trace& t : net.traces)
    if (t.b >= 0) uf.unite(t.a, t.b);
  std::vector<int> index(n, -1);
  std::vector<Cluster> out;
  for (int i = 0; i < n; ++i) {
    const int r = uf.find(i);
    if (index[r] < 0) {
      index[r] = int(out.size());
      out.emplace_back();
    }
    out[index[r]].fractures.push_back(i);
    out[index[r]].faces |= net.fractures[i].faces;
  }
  return out;
}

Network build_network(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi,
                      const NetworkSettings& s, std::uint8_t bc_faces) {
  if (!((hi - lo).array() > 0).all() || !lo.allFinite() || !hi.allFinite())
    throw InputError("the flow domain box has no volume (min must be below max on every axis)");
  if (!(s.tolerance > 0 && s.tolerance < 1e-2)) throw InputError("network tolerance must be in (0, 0.01)");
  if (s.disc_sides < 3) throw InputError("disc_sides must be >= 3");
  Network net;
  net.lo = lo, net.hi = hi;
  net.tolerance = s.tolerance * (hi - lo).norm();
  net.stats.input_fractures = int(fractures.size());
  clip_pieces(fractures, lo, hi, s, net.tolerance, net);
  find_intersections(net, net.tolerance);
  net.stats.clusters_all = int(find_clusters(net).size());
  if (s.remove_isolated) {
    const std::vector<Cluster> cl = find_clusters(net);
    std::vector<char> keep(net.fractures.size(), 0);
    for (const Cluster& c : cl)
      for (int f : c.fractures) keep[f] = (c.faces & bc_faces) != 0;
    for (char k : keep) net.stats.isolated_removed += !k;
    compact(net, keep);
  }
  if (s.remove_dead_ends) remove_dead_ends(net, bc_faces);
  assign_clusters(net);
  return net;
}

}  // namespace talus::flow
