// Conforming triangulation of a fracture network with CGAL's 2D constrained Delaunay triangulation.
// The only translation unit of flow/ that includes CGAL. Method (docs/flow.md, "Conforming mesh"):
//  1. every trace (intersection or boundary) gets break points: its end points, its crossings with the
//     other traces of either fracture, the end points of traces that end on it; the gaps between break
//     points are split into equal parts no longer than the element size. These nodes are global, so both
//     fractures of an intersection see the same points: the trace is a shared edge.
//  2. each fracture's rim is split at its corners and at every trace node lying on it, then to size;
//  3. a triangular lattice of spacing h fills the interior, without points closer than h/2 to the rim
//     or to a trace, and the fracture is triangulated with the rim and its traces as constraints.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"
#include "flow/discretisation.hpp"

namespace talus::flow {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VInfo {
  int node = -1;  ///< global node id; -1 for a vertex CGAL added where constraints cross
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using P2 = K::Point_2;

/// Global nodes; special points (trace ends, crossings, corners) are merged within the tolerance.
class Nodes {
 public:
  explicit Nodes(double tol) : tol_(tol), cell_(4 * tol) {}
  int add(const Vec3& p) {
    pos_.push_back(p);
    return int(pos_.size()) - 1;
  }
  int find_or_add(const Vec3& p) {
    const std::int64_t x = cell(p.x()), y = cell(p.y()), z = cell(p.z());
    for (std::int64_t i = x - 1; i <= x + 1; ++i)
      for (std::int64_t j = y - 1; j <= y + 1; ++j)
        for (std::int64_t k = z - 1; k <= z + 1; ++k)
          if (auto it = grid_.find(key(i, j, k)); it != grid_.end())
            for (int n : it->second)
              if ((pos_[n] - p).norm() <= tol_) return n;
    const int n = add(p);
    grid_[key(x, y, z)].push_back(n);
    return n;
  }
  const Vec3& operator[](int i) const { return pos_[i]; }
  std::size_t size() const { return pos_.size(); }

 private:
  std::int64_t cell(double v) const { return std::int64_t(std::floor(v / cell_)); }
  static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return std::uint64_t(i) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(j) * 0xC2B2AE3D27D4EB4Full ^
        std::uint64_t(k) * 0x165667B19E3779F9ull;
  }
  double tol_, cell_;
  std::vector<Vec3> pos_;
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
};

struct Frame {
  Vec3 o, u, v;
  Eigen::Vector2d operator()(const Vec3& p) const { return {u.dot(p - o), v.dot(p - o)}; }
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Adds nodes every <= h between consecutive break points (sorted by parameter) of a segment a-b.
std::vector<int> subdivide(std::vector<std::pair<double, int>> bp, const Vec3& a, const Vec3& b, double h,
                           Nodes& nodes) {
  std::sort(bp.begin(), bp.end());
  std::vector<int> out;
  const double L = (b - a).norm();
  for (std::size_t k = 0; k < bp.size(); ++k) {
    if (!out.empty() && out.back() == bp[k].second) continue;
    if (k > 0 && !out.empty()) {
      const double gap = bp[k].first - bp[k - 1].first;
      const int parts = int(std::ceil(gap / h - 1e-9));
      for (int s = 1; s < parts; ++s) {
        const double t = bp[k - 1].first + gap * s / parts;
        out.push_back(nodes.add(a + (t / L) * (b - a)));
      }
    }
    out.push_back(bp[k].second);
  }
  return out;
}

/// Break points of every trace: ends, crossings with other traces on a common fracture, ends of traces
/// that stop on it.
std::vector<std::vector<std::pair<double, int>>> trace_break_points(const Network& net, Nodes& nodes) {
  const double tol = net.tolerance;
  std::vector<std::vector<std::pair<double, int>>> bp(net.traces.size());
  for (std::size_t t = 0; t < net.traces.size(); ++t) {
    const Trace& tr = net.traces[t];
    bp[t] = {{0.0, nodes.find_or_add(tr.p)}, {tr.length(), nodes.find_or_add(tr.q)}};
  }
  for (const NetworkFracture& f : net.fractures) {
    const Frame fr{f.origin, f.u, f.v};
    const std::vector<int>& ts = f.traces;
    for (std::size_t a = 0; a < ts.size(); ++a) {
      const Trace& A = net.traces[ts[a]];
      const Eigen::Vector2d pa = fr(A.p), ra = fr(A.q) - pa;
      const double La = A.length();
      if (!(La > 0)) continue;
      for (std::size_t b = a + 1; b < ts.size(); ++b) {
        const Trace& B = net.traces[ts[b]];
        if (A.b < 0 && B.b < 0) continue;  // two rim edges meet at a corner only
        const Eigen::Vector2d pb = fr(B.p), rb = fr(B.q) - pb;
        const double Lb = B.length();
        const double den = cross2(ra, rb);
        if (!(Lb > 0) || std::abs(den) <= 1e-12 * La * Lb) continue;  // parallel: ends handled on the rim
        const double sa = cross2(pb - pa, rb) / den, sb = cross2(pb - pa, ra) / den;
        if (sa * La < -tol || sa * La > La + tol || sb * Lb < -tol || sb * Lb > Lb + tol) continue;
        const int n = nodes.find_or_add(A.p + std::clamp(sa, 0.0, 1.0) * (A.q - A.p));
        bp[ts[a]].emplace_back(std::clamp(sa, 0.0, 1.0) * La, n);
        bp[ts[b]].emplace_back(std::clamp(sb, 0.0, 1.0) * Lb, n);
      }
    }
  }
  return bp;
}

struct Mesher {
  const Network& net;
  double h;
  Nodes nodes;
  std::vector<std::vector<int>> trace_nodes;
  std::unordered_map<int, int> alias;  ///< node -> node it was merged into (rare: coincident points)
  Discretisation d;

  int root(int n) const {
    for (auto it = alias.find(n); it != alias.end(); it = alias.find(n)) n = it->second;
    return n;
  }

  /// The rim of fracture f as one closed loop of nodes (corners, trace nodes on it, then to size).
  std::vector<int> rim(const NetworkFracture& f) {
    const double tol = net.tolerance;
    std::vector<int> candidates;
    for (int t : f.traces) candidates.insert(candidates.end(), trace_nodes[t].begin(), trace_nodes[t].end());
    std::vector<int> loop;
    const std::size_t m = f.polygon.size();
    for (std::size_t k = 0; k < m; ++k) {
      const Vec3 &a = f.polygon[k], &b = f.polygon[(k + 1) % m];
      const double L = (b - a).norm();
      const Vec3 dir = (b - a) / L;
      std::vector<std::pair<double, int>> bp = {{0.0, nodes.find_or_add(a)}, {L, nodes.find_or_add(b)}};
      for (int n : candidates) {
        const Vec3 x = nodes[n] - a;
        const double t = dir.dot(x);
        if (t > tol && t < L - tol && (x - t * dir).norm() <= tol) bp.emplace_back(t, n);
      }
      std::vector<int> edge = subdivide(std::move(bp), a, b, h, nodes);
      loop.insert(loop.end(), edge.begin(), edge.end() - 1);  // the end is the next edge's start
    }
    return loop;
  }

  void mesh_fracture(int fi) {
    const NetworkFracture& f = net.fractures[fi];
    const Frame fr{f.origin, f.u, f.v};
    Cdt cdt;
    std::unordered_map<int, Cdt::Vertex_handle> handle;
    auto vertex = [&](int n) {
      if (auto it = handle.find(n); it != handle.end()) return it->second;
      const Eigen::Vector2d p = fr(nodes[n]);
      Cdt::Vertex_handle vh = cdt.insert(P2(p.x(), p.y()));
      if (vh->info().node < 0) vh->info().node = n;
      else if (vh->info().node != n) alias_node(n, vh->info().node);
      handle.emplace(n, vh);
      return vh;
    };
    auto constrain = [&](const std::vector<int>& line, bool closed) {
      for (std::size_t k = 0; k + 1 < line.size() + (closed ? 1 : 0); ++k) {
        Cdt::Vertex_handle a = vertex(line[k]), b = vertex(line[(k + 1) % line.size()]);
        if (a != b) cdt.insert_constraint(a, b);
      }
    };
    const std::vector<int> loop = rim(f);
    constrain(loop, true);
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments;  // for the lattice clearance
    for (std::size_t k = 0; k < loop.size(); ++k)
      segments.emplace_back(fr(nodes[loop[k]]), fr(nodes[loop[(k + 1) % loop.size()]]));
    for (int t : f.traces) {
      if (net.traces[t].b < 0) continue;  // boundary traces are part of the rim
      constrain(trace_nodes[t], false);
      segments.emplace_back(fr(net.traces[t].p), fr(net.traces[t].q));
    }
    add_lattice(f, fr, segments, cdt);
    collect_triangles(fi, fr, cdt);
  }

  void alias_node(int n, int into) {
    n = root(n), into = root(into);
    if (n != into) alias[std::max(n, into)] = std::min(n, into);
  }

  void add_lattice(const NetworkFracture& f, const Frame& fr,
                   const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& segments, Cdt& cdt) {
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    std::vector<Eigen::Vector2d> poly;
    for (const Vec3& p : f.polygon) {
      poly.push_back(fr(p));
      lo = lo.cwiseMin(poly.back());
      hi = hi.cwiseMax(poly.back());
    }
    // Bucket grid of the constraint segments, cell size h.
    const int nx = std::max(1, int(std::ceil((hi.x() - lo.x()) / h))),
              ny = std::max(1, int(std::ceil((hi.y() - lo.y()) / h)));
    if (double(nx) * ny > 4e8) throw InputError("element_size is too small for the fracture sizes (over 4e8 cells)");
    std::vector<std::vector<int>> bucket(std::size_t(nx) * ny);
    auto cx = [&](double x) { return std::clamp(int((x - lo.x()) / h), 0, nx - 1); };
    auto cy = [&](double y) { return std::clamp(int((y - lo.y()) / h), 0, ny - 1); };
    for (int s = 0; s < int(segments.size()); ++s) {
      const auto& [a, b] = segments[s];
      for (int i = cx(std::min(a.x(), b.x()) - h); i <= cx(std::max(a.x(), b.x()) + h); ++i)
        for (int j = cy(std::min(a.y(), b.y()) - h); j <= cy(std::max(a.y(), b.y()) + h); ++j)
          bucket[std::size_t(j) * nx + i].push_back(s);
    }
    const double clearance = 0.5 * h, dy = h * std::sqrt(3.0) / 2;
    std::vector<std::pair<P2, VInfo>> pts;
    int row = 0;
    for (double y = lo.y() + 0.5 * dy; y < hi.y(); y += dy, ++row) {
      for (double x = lo.x() + (row % 2 ? 0.5 * h : 0.0) + 0.25 * h; x < hi.x(); x += h) {
        const Eigen::Vector2d p(x, y);
        bool ok = true;
        for (std::size_t k = 0; k < poly.size() && ok; ++k)  // inside the convex rim, h/2 from it
          ok = cross2(poly[(k + 1) % poly.size()] - poly[k], p - poly[k]) >=
              clearance * (poly[(k + 1) % poly.size()] - poly[k]).norm();
        if (!ok) continue;
        for (int s : bucket[std::size_t(cy(y)) * nx + cx(x)])
          if (segment_distance(p, segments[s].first, segments[s].second) < clearance) {
            ok = false;
            break;
          }
        if (!ok) continue;
        const Vec3 q = fr.o + x * fr.u + y * fr.v;
        pts.emplace_back(P2(x, y), VInfo{nodes.add(q)});
      }
    }
    cdt.insert(pts.begin(), pts.end());
  }

  void collect_triangles(int fi, const Frame& fr, Cdt& cdt) {
    // Faces reachable from the infinite face without crossing a constraint lie outside the rim.
    for (auto fit = cdt.all_faces_begin(); fit != cdt.all_faces_end(); ++fit) fit->info() = 0;
    std::vector<Cdt::Face_handle> stack = {cdt.infinite_face()};
    cdt.infinite_face()->info() = -1;
    while (!stack.empty()) {
      Cdt::Face_handle fh = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        Cdt::Face_handle nb = fh->neighbor(k);
        if (nb->info() == 0 && !cdt.is_constrained({fh, k})) {
          nb->info() = -1;
          stack.push_back(nb);
        }
      }
    }
    for (auto fit = cdt.finite_faces_begin(); fit != cdt.finite_faces_end(); ++fit) {
      if (fit->info() < 0) continue;
      int n[3];
      Eigen::Vector2d p[3];
      for (int k = 0; k < 3; ++k) {
        Cdt::Vertex_handle vh = fit->vertex(k);
        if (vh->info().node < 0) {  // CGAL split crossing constraints here: a node of this fracture only
          vh->info().node = nodes.add(fr.o + vh->point().x() * fr.u + vh->point().y() * fr.v);
          ++d.steiner_nodes;
        }
        n[k] = vh->info().node;
        p[k] = {vh->point().x(), vh->point().y()};
      }
      const double area2 = cross2(p[1] - p[0], p[2] - p[0]);
      double longest = 0;
      for (int k = 0; k < 3; ++k) longest = std::max(longest, (p[(k + 1) % 3] - p[k]).squaredNorm());
      if (!(area2 > 1e-12 * longest)) {
        ++d.degenerate_elements;
        continue;
      }
      const int e = int(d.elements());
      d.element_nodes.insert(d.element_nodes.end(), {n[0], n[1], n[2]});
      d.element_fracture.push_back(fi);
      d.element_size.push_back(0.5 * area2);
      for (int k = 0; k < 3; ++k) {  // edge (k+1, k+2) is opposite vertex k
        const Eigen::Vector2d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
        const double cot = a.dot(b) / area2;
        const double angle = rad2deg(std::atan2(area2, a.dot(b)));
        if (angle < d.min_angle_deg) d.min_angle_deg = angle, d.min_angle_fracture = fi;
        d.ci.push_back(n[(k + 1) % 3]), d.cj.push_back(n[(k + 2) % 3]), d.ce.push_back(e);
        d.cg.push_back(0.5 * cot);
      }
    }
  }
};

}  // namespace

std::vector<std::pair<int, int>> delaunay_edges(const std::vector<Eigen::Vector2d>& points) {
  using Vbi = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Dt = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vbi>>;
  std::vector<std::pair<P2, int>> pts;
  for (int i = 0; i < int(points.size()); ++i) pts.emplace_back(P2(points[i].x(), points[i].y()), i);
  Dt dt;
  dt.insert(pts.begin(), pts.end());
  std::vector<std::pair<int, int>> out;
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const int a = e->first->vertex(Dt::cw(e->second))->info(), b = e->first->vertex(Dt::ccw(e->second))->info();
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

Discretisation build_mesh(const Network& net, double size) {
  if (!(size > 0) || !std::isfinite(size)) throw InputError("element_size must be a finite number > 0");
  Mesher m{net, size, Nodes(net.tolerance), {}, {}, {}};
  m.d.method = Method::Mesh;
  m.d.target_size = size;
  for (const NetworkFracture& f : net.fractures) m.d.fracture_source.push_back(f.source);
  std::vector<std::vector<std::pair<double, int>>> bp = trace_break_points(net, m.nodes);
  m.trace_nodes.resize(net.traces.size());
  for (std::size_t t = 0; t < net.traces.size(); ++t)
    m.trace_nodes[t] = subdivide(std::move(bp[t]), net.traces[t].p, net.traces[t].q, size, m.nodes);
  for (int f = 0; f < int(net.fractures.size()); ++f) m.mesh_fracture(f);
  // Renumber: merged nodes take their root; nodes no element uses are dropped.
  std::vector<int> used(m.nodes.size(), -1);
  Discretisation& d = m.d;
  for (auto& n : d.element_nodes) n = m.root(n);
  for (auto& n : d.ci) n = m.root(n);
  for (auto& n : d.cj) n = m.root(n);
  int count = 0;
  for (int n : d.element_nodes)
    if (used[n] < 0) used[n] = count++;
  for (auto& n : d.element_nodes) n = used[n];
  for (auto& n : d.ci) n = used[n];
  for (auto& n : d.cj) n = used[n];
  d.node_xyz.assign(3 * std::size_t(count), 0.0);
  d.node_faces.assign(count, 0);
  const double tol = net.tolerance;
  for (std::size_t k = 0; k < used.size(); ++k) {
    if (used[k] < 0) continue;
    const Vec3& p = m.nodes[int(k)];
    for (int c = 0; c < 3; ++c) d.node_xyz[3 * used[k] + c] = p[c];
    std::uint8_t bits = 0;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(p[a] - net.lo[a]) <= tol) bits |= std::uint8_t(1u << (2 * a));
      if (std::abs(p[a] - net.hi[a]) <= tol) bits |= std::uint8_t(1u << (2 * a + 1));
    }
    d.node_faces[used[k]] = bits;
  }
  return d;
}

}  // namespace talus::flow
