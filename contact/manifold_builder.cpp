// The manifold of a polyhedron pair for a given common plane (build_manifold), whatever method found the
// plane: the touching features, the contact polygon by clipping in the common plane, and the sub-contacts
// with their area weights and feature ids (docs/contact.md, "Contact polygon and sub-contacts"); and the
// manifold of a polyhedron against a wall (half-space), whose normal is given.
#include <algorithm>
#include <cmath>

#include "contact/detail/features.hpp"
#include "contact/narrow_phase.hpp"

namespace talus::contact {

using detail::cross2;
using detail::Feature;
using detail::kInf;
using detail::kTouchTolerance;
using detail::Vec2;

namespace {

/// (k + 1) mod m and (k - 1) mod m for 0 <= k < m, without an integer division (a polygon loop does
/// dozens per pair).
int next_index(int k, int m) { return k + 1 == m ? 0 : k + 1; }
int prev_index(int k, int m) { return k == 0 ? m - 1 : k - 1; }

/// Orthonormal (t1, t2, n) with t1 x t2 = n: 2-D coordinates in the common plane.
struct Frame {
  Vec3 t1, t2, n;
  explicit Frame(const Vec3& normal) : n(normal) {
    t1 = n.unitOrthogonal();
    t2 = n.cross(t1);
  }
  Vec2 project(const Vec3& y) const { return {t1.dot(y), t2.dot(y)}; }
  Vec3 lift(const Vec2& q, double h) const { return q.x() * t1 + q.y() * t2 + h * n; }
  /// Height along n at which the line through q meets the plane normal.x = offset.
  double height(const Vec2& q, const Vec3& normal, double offset) const {
    return (offset - normal.dot(q.x() * t1 + q.y() * t2)) / normal.dot(n);
  }
};

/// The feature of `p` that faces direction `dir` (outward, towards the other body): a face whose normal is
/// within the angle tolerance of dir, else an edge at the support vertex within the tolerance of being
/// perpendicular to dir, else the support vertex.
Feature classify(const ConvexPolyhedron& p, const Vec3& dir, double cos_tol, double sin_tol) {
  int fbest = -1;
  double cbest = -2.0;
  for (int f = 0; f < int(p.face_normals.size()); ++f) {
    const double c = p.face_normals[f].dot(dir);
    if (c > cbest) {
      cbest = c;
      fbest = f;
    }
  }
  if (cbest >= cos_tol) return {FeatureKind::Face, fbest};
  int vbest = 0;
  double hbest = -kInf;
  for (int v = 0; v < int(p.vertices.size()); ++v) {
    const double h = p.vertices[v].dot(dir);
    if (h > hbest) {
      hbest = h;
      vbest = v;
    }
  }
  const PolyhedronTopology& t = *p.topology;
  int ebest = -1;
  double rbest = kInf;
  for (int k = t.vertex_begin[vbest]; k < t.vertex_begin[vbest + 1]; ++k) {
    const Edge& e = t.edges[t.vertex_edge[k]];
    const Vec3 d = p.vertices[e.v1] - p.vertices[e.v0];
    const double len = d.norm();
    if (len <= 0) continue;
    const double r = std::abs(d.dot(dir)) / len;
    if (r < rbest) {
      rbest = r;
      ebest = t.vertex_edge[k];
    }
  }
  if (ebest >= 0 && rbest <= sin_tol) return {FeatureKind::Edge, ebest};
  return {FeatureKind::Vertex, vbest};
}

int common_vertex(const Edge& e, const Edge& f) {
  if (e.v0 == f.v0 || e.v0 == f.v1) return e.v0;
  if (e.v1 == f.v0 || e.v1 == f.v1) return e.v1;
  return -1;
}

/// Closest points of segments [p0,p1] and [q0,q1] (Ericson, Real-Time Collision Detection, 5.1.9).
void closest_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, double& s, double& t) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double tiny = 1e-300;
  if (a <= tiny && e <= tiny) {
    s = t = 0;
    return;
  }
  if (a <= tiny) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= tiny) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

/// A segment of a feature with the ids of its pieces: for an edge, (edge, its end vertices); for a vertex,
/// a zero-length segment.
struct FeatureSegment {
  Vec3 p0, p1;
  int edge = -1;  // -1 for a vertex
  int v0, v1;
};

void feature_segments(const ConvexPolyhedron& p, const Feature& f, std::vector<FeatureSegment>& out) {
  out.clear();
  const PolyhedronTopology& t = *p.topology;
  if (f.kind == FeatureKind::Vertex) {
    out.push_back({p.vertices[f.index], p.vertices[f.index], -1, f.index, f.index});
  } else if (f.kind == FeatureKind::Edge) {
    const Edge& e = t.edges[f.index];
    out.push_back({p.vertices[e.v0], p.vertices[e.v1], f.index, e.v0, e.v1});
  } else {
    for (int k = t.face_begin[f.index]; k < t.face_begin[f.index + 1]; ++k) {
      const Edge& e = t.edges[t.face_edge[k]];
      out.push_back({p.vertices[e.v0], p.vertices[e.v1], t.face_edge[k], e.v0, e.v1});
    }
  }
}

/// Which piece of a segment a parameter u in [0, 1] lands on: an end vertex (within 1e-9 of the length)
/// or the edge interior.
Feature piece(const FeatureSegment& s, double u) {
  constexpr double kEnd = 1e-9;
  if (s.edge < 0 || u <= kEnd) return {FeatureKind::Vertex, s.v0};
  if (u >= 1 - kEnd) return {FeatureKind::Vertex, s.v1};
  return {FeatureKind::Edge, s.edge};
}

ContactType type_of(FeatureKind a, FeatureKind b) {
  using K = FeatureKind;
  if (a == K::Face && b == K::Face) return ContactType::FaceFace;
  if ((a == K::Face && b == K::Edge) || (a == K::Edge && b == K::Face)) return ContactType::EdgeFace;
  if ((a == K::Face && b == K::Vertex) || (a == K::Vertex && b == K::Face)) return ContactType::VertexFace;
  if (a == K::Edge && b == K::Edge) return ContactType::EdgeEdge;
  if ((a == K::Edge && b == K::Vertex) || (a == K::Vertex && b == K::Edge)) return ContactType::VertexEdge;
  return ContactType::VertexVertex;
}

/// One point contact between the closest points of two features' boundaries.
void closest_feature_contact(const ConvexPolyhedron& a, const Feature& fa, const ConvexPolyhedron& b, const Feature& fb,
                             const Vec3& n, Manifold& out) {
  static thread_local std::vector<FeatureSegment> sa, sb;
  feature_segments(a, fa, sa);
  feature_segments(b, fb, sb);
  double best = kInf;
  Vec3 pa = Vec3::Zero(), pb = Vec3::Zero();
  Feature ka, kb;
  for (const FeatureSegment& x : sa)
    for (const FeatureSegment& y : sb) {
      double s, t;
      closest_segments(x.p0, x.p1, y.p0, y.p1, s, t);
      const Vec3 qa = x.p0 + s * (x.p1 - x.p0), qb = y.p0 + t * (y.p1 - y.p0);
      const double d = (qb - qa).squaredNorm();
      if (d < best) {
        best = d;
        pa = qa;
        pb = qb;
        ka = piece(x, s);
        kb = piece(y, t);
      }
    }
  out.type = type_of(ka.kind, kb.kind);
  out.points.push_back({0.5 * (pa + pb), 0.0, n.dot(pb - pa), feature_id(ka.kind, ka.index, kb.kind, kb.index)});
}

/// Polygon vertex in the common plane with the line of its outgoing side: an edge of a (>= 0) or an edge
/// of b (encoded -(e+1)).
struct PolyVertex {
  Vec2 p;
  int line;
};

int enc_b(int e) { return -(e + 1); }
int dec_b(int l) { return -l - 1; }

/// Face of `p` as a CCW polygon in the frame (reversed when the face looks along -n).
void face_polygon(const ConvexPolyhedron& p, int f, const Frame& fr, bool is_b, std::vector<PolyVertex>& out) {
  out.clear();
  const PolyhedronTopology& t = *p.topology;
  const int b0 = t.face_begin[f], m = t.loop_size(f);
  if (!is_b) {
    for (int k = 0; k < m; ++k) out.push_back({fr.project(p.vertices[t.face_vertex[b0 + k]]), t.face_edge[b0 + k]});
  } else {
    // Reversed loop: side from loop[k] to loop[k-1] is the edge of loop position k-1.
    for (int j = 0; j < m; ++j) {
      const int k = j == 0 ? 0 : m - j;
      out.push_back({fr.project(p.vertices[t.face_vertex[b0 + k]]), enc_b(t.face_edge[b0 + prev_index(k, m)])});
    }
  }
}

double polygon_scale(const std::vector<PolyVertex>& poly) {
  double s = 0;
  for (const PolyVertex& v : poly) s = std::max(s, std::abs(v.p.x()) + std::abs(v.p.y()));
  return std::max(s, 1e-300);
}

/// Sutherland–Hodgman: clip `subject` by the convex CCW polygon `clip`, keeping outgoing-line labels.
void clip_polygon(std::vector<PolyVertex>& subject, const std::vector<PolyVertex>& clip, double eps_len) {
  static thread_local std::vector<PolyVertex> next;
  const int m = int(clip.size());
  for (int j = 0; j < m && !subject.empty(); ++j) {
    const Vec2 P = clip[j].p, e = clip[next_index(j, m)].p - P;
    const double elen = e.norm();
    if (elen <= 0) continue;
    const double eps = eps_len * elen;
    next.clear();
    const int ns = int(subject.size());
    for (int k = 0; k < ns; ++k) {
      const PolyVertex& a = subject[k];
      const PolyVertex& b = subject[next_index(k, ns)];
      const double da = cross2(e, a.p - P), db = cross2(e, b.p - P);
      if (da >= -eps) {
        next.push_back(a);
        if (db < -eps) {
          const double t = std::clamp(da / (da - db), 0.0, 1.0);
          next.push_back({a.p + t * (b.p - a.p), clip[j].line});
        }
      } else if (db >= -eps) {
        const double t = std::clamp(da / (da - db), 0.0, 1.0);
        next.push_back({a.p + t * (b.p - a.p), a.line});
      }
    }
    subject.swap(next);
  }
  // Merge coincident consecutive vertices (the merged vertex keeps the later outgoing line).
  if (subject.size() > 1) {
    const double tol = eps_len * 10;
    static thread_local std::vector<PolyVertex> merged;
    merged.clear();
    for (const PolyVertex& v : subject) {
      if (!merged.empty() && (merged.back().p - v.p).lpNorm<Eigen::Infinity>() <= tol) merged.back().line = v.line;
      else merged.push_back(v);
    }
    while (merged.size() > 1 && (merged.back().p - merged.front().p).lpNorm<Eigen::Infinity>() <= tol) {
      merged.pop_back();
    }
    subject.swap(merged);
  }
}

/// Feature id of a clipped-polygon vertex from its incoming and outgoing lines.
std::uint64_t vertex_id(const ConvexPolyhedron& a, int fa, const ConvexPolyhedron& b, int fb, int lin, int lout) {
  const auto& ea = a.topology->edges;
  const auto& eb = b.topology->edges;
  if (lin >= 0 && lout >= 0) {
    const int v = common_vertex(ea[lin], ea[lout]);
    if (v >= 0) return feature_id(FeatureKind::Vertex, v, FeatureKind::Face, fb);
    return feature_id(FeatureKind::Edge, std::min(lin, lout), FeatureKind::Face, fb);
  }
  if (lin < 0 && lout < 0) {
    const int v = common_vertex(eb[dec_b(lin)], eb[dec_b(lout)]);
    if (v >= 0) return feature_id(FeatureKind::Face, fa, FeatureKind::Vertex, v);
    return feature_id(FeatureKind::Face, fa, FeatureKind::Edge, std::min(dec_b(lin), dec_b(lout)));
  }
  const int eaid = lin >= 0 ? lin : lout, ebid = dec_b(lin >= 0 ? lout : lin);
  return feature_id(FeatureKind::Edge, eaid, FeatureKind::Edge, ebid);
}

/// Where the point q of the common plane lies on the boundary of face f of p (projected): the nearest loop
/// vertex within tol [m], else the nearest edge within tol, else the face itself.
Feature boundary_feature(const ConvexPolyhedron& p, int f, const Frame& fr, const Vec2& q, double tol) {
  const PolyhedronTopology& t = *p.topology;
  const int b0 = t.face_begin[f], m = t.loop_size(f);
  int vbest = -1, ebest = -1;
  double dv = tol, de = tol;
  for (int k = 0; k < m; ++k) {
    const Vec2 u = fr.project(p.vertices[t.face_vertex[b0 + k]]);
    const Vec2 w = fr.project(p.vertices[t.face_vertex[b0 + next_index(k, m)]]);
    const double d = (u - q).lpNorm<Eigen::Infinity>();
    if (d <= dv) {
      dv = d;
      vbest = t.face_vertex[b0 + k];
    }
    const Vec2 e = w - u;
    const double len2 = e.squaredNorm();
    const double s = len2 > 0 ? std::clamp(e.dot(q - u) / len2, 0.0, 1.0) : 0.0;
    const double dseg = (u + s * e - q).lpNorm<Eigen::Infinity>();
    if (dseg <= de) {
      de = dseg;
      ebest = t.face_edge[b0 + k];
    }
  }
  if (vbest >= 0) return {FeatureKind::Vertex, vbest};
  if (ebest >= 0) return {FeatureKind::Edge, ebest};
  return {FeatureKind::Face, f};
}

/// Face-face: clip the two faces in the common plane; sub-contacts at the polygon vertices carry the
/// area weights of vertex_area_weights().
bool face_face(const ConvexPolyhedron& a, int fa, const ConvexPolyhedron& b, int fb, const Frame& fr, Manifold& out) {
  static thread_local std::vector<PolyVertex> subject, clip;
  face_polygon(a, fa, fr, false, subject);
  face_polygon(b, fb, fr, true, clip);
  const double scale = std::max(polygon_scale(subject), polygon_scale(clip));
  clip_polygon(subject, clip, 1e-12 * scale);
  const int m = int(subject.size());
  if (m == 0) return false;
  const Vec3& na = a.face_normals[fa];
  const Vec3& nb = b.face_normals[fb];
  const double da = a.face_offsets[fa], db = b.face_offsets[fb];
  static thread_local std::vector<Vec2> q;
  static thread_local std::vector<double> w;
  q.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) q[static_cast<std::size_t>(i)] = subject[static_cast<std::size_t>(i)].p;
  const double area = vertex_area_weights(q, w);
  const bool has_area = m >= 3 && area > 1e-12 * scale * scale;
  out.type = has_area ? ContactType::FaceFace : (m == 2 ? ContactType::EdgeFace : ContactType::VertexFace);
  out.area = has_area ? area : 0.0;
  out.coplanar = true;  // a degenerate polygon keeps area 0: the limit of a strip that narrows to a line
  for (int i = 0; i < m; ++i) {
    const Vec2& q = subject[i].p;
    const double ha = fr.height(q, na, da), hb = fr.height(q, nb, db);
    const Vec3 x = fr.lift(q, 0.5 * (ha + hb));
    const int lin = subject[prev_index(i, m)].line, lout = subject[i].line;
    // A two-vertex polygon (two faces touching along an edge stretch) has both sides on the same pair of
    // lines, so the side labels would give its two ends the same id; each end is named instead by where
    // it lies on the two faces' boundaries (a vertex, else an edge): distinct unless the stretch is
    // shorter than the tolerance.
    std::uint64_t id;
    if (m != 2) {
      id = vertex_id(a, fa, b, fb, lin, lout);
    } else {
      const Feature on_a = boundary_feature(a, fa, fr, q, 1e-9 * scale),
                    on_b = boundary_feature(b, fb, fr, q, 1e-9 * scale);
      id = feature_id(on_a.kind, on_a.index, on_b.kind, on_b.index);
    }
    out.points.push_back({x, has_area ? w[i] : 0.0, hb - ha, id});
    if (m >= 2) out.polygon.push_back(x);
  }
  return true;
}

/// Edge of one body against a face of the other: Cyrus–Beck clip of the edge by the face polygon.
/// `edge_on_a` says which body owns the edge.
bool edge_face(const ConvexPolyhedron& a, const ConvexPolyhedron& b, bool edge_on_a, int edge, int face,
               const Frame& fr, Manifold& out) {
  const ConvexPolyhedron& pe = edge_on_a ? a : b;
  const ConvexPolyhedron& pf = edge_on_a ? b : a;
  static thread_local std::vector<PolyVertex> poly;
  face_polygon(pf, face, fr, edge_on_a, poly);  // the face belongs to b when the edge is on a
  const Edge& e = pe.topology->edges[edge];
  const Vec3 x0 = pe.vertices[e.v0], x1 = pe.vertices[e.v1];
  const Vec2 p0 = fr.project(x0), p1 = fr.project(x1);
  const double eps_len = 1e-12 * std::max(polygon_scale(poly), p0.lpNorm<1>() + p1.lpNorm<1>());
  double t0 = 0, t1 = 1;
  int l0 = -1, l1 = -1;  // clipping line (edge of the face body) that set each end, -1 = edge vertex
  const int m = int(poly.size());
  for (int j = 0; j < m; ++j) {
    const Vec2 P = poly[j].p, d = poly[next_index(j, m)].p - P;
    const double len = d.norm();
    if (len <= 0) continue;
    const double eps = eps_len * len;
    const double d0 = cross2(d, p0 - P), d1 = cross2(d, p1 - P);
    if (d0 < -eps && d1 < -eps) return false;
    const int line = poly[j].line < 0 ? dec_b(poly[j].line) : poly[j].line;
    if (d0 < -eps) {
      const double t = d0 / (d0 - d1);
      if (t > t0) {
        t0 = t;
        l0 = line;
      }
    } else if (d1 < -eps) {
      const double t = d0 / (d0 - d1);
      if (t < t1) {
        t1 = t;
        l1 = line;
      }
    }
  }
  if (t0 > t1) return false;
  const Vec3& nf = pf.face_normals[face];
  const double df = pf.face_offsets[face];
  const auto emit = [&](double t, int line, int vertex) {
    const Vec3 xe = x0 + t * (x1 - x0);
    const Vec2 q = fr.project(xe);
    const double he = fr.n.dot(xe), hf = fr.height(q, nf, df);
    const double gap = edge_on_a ? hf - he : he - hf;
    std::uint64_t id;
    if (line < 0) {
      id = edge_on_a ? feature_id(FeatureKind::Vertex, vertex, FeatureKind::Face, face)
                     : feature_id(FeatureKind::Face, face, FeatureKind::Vertex, vertex);
    } else {
      id = edge_on_a ? feature_id(FeatureKind::Edge, edge, FeatureKind::Edge, line)
                     : feature_id(FeatureKind::Edge, line, FeatureKind::Edge, edge);
    }
    const Vec3 x = fr.lift(q, 0.5 * (he + hf));
    out.points.push_back({x, 0.0, gap, id});
    out.polygon.push_back(x);
  };
  out.type = ContactType::EdgeFace;
  emit(t0, l0, e.v0);
  if ((t1 - t0) * (x1 - x0).norm() > 1e-12 * std::max(1.0, (x1 - x0).norm())) emit(t1, l1, e.v1);
  else out.type = ContactType::VertexFace;
  return true;
}

/// Vertex of one body on a face of the other: the vertex's projection must fall inside the face.
bool vertex_face(const ConvexPolyhedron& a, const ConvexPolyhedron& b, bool vertex_on_a, int vertex, int face,
                 const Frame& fr, Manifold& out) {
  const ConvexPolyhedron& pv = vertex_on_a ? a : b;
  const ConvexPolyhedron& pf = vertex_on_a ? b : a;
  static thread_local std::vector<PolyVertex> poly;
  face_polygon(pf, face, fr, vertex_on_a, poly);
  const Vec3& xv = pv.vertices[vertex];
  const Vec2 q = fr.project(xv);
  const double eps_len = 1e-12 * polygon_scale(poly);
  const int m = int(poly.size());
  for (int j = 0; j < m; ++j) {
    const Vec2 d = poly[next_index(j, m)].p - poly[j].p;
    if (cross2(d, q - poly[j].p) < -eps_len * d.norm()) return false;
  }
  const double hv = fr.n.dot(xv), hf = fr.height(q, pf.face_normals[face], pf.face_offsets[face]);
  out.type = ContactType::VertexFace;
  const std::uint64_t id = vertex_on_a ? feature_id(FeatureKind::Vertex, vertex, FeatureKind::Face, face)
                                       : feature_id(FeatureKind::Face, face, FeatureKind::Vertex, vertex);
  out.points.push_back({fr.lift(q, 0.5 * (hv + hf)), 0.0, vertex_on_a ? hf - hv : hv - hf, id});
  return true;
}

/// Two parallel edges: the common stretch, two sub-contacts at its ends.
bool parallel_edges(const ConvexPolyhedron& a, int ea, const ConvexPolyhedron& b, int eb, const Vec3& n,
                    Manifold& out) {
  const Edge& A = a.topology->edges[ea];
  const Edge& B = b.topology->edges[eb];
  const Vec3 a0 = a.vertices[A.v0], a1 = a.vertices[A.v1];
  const Vec3 d = a1 - a0;
  const double len2 = d.squaredNorm();
  if (len2 <= 0) return false;
  double sb0 = d.dot(b.vertices[B.v0] - a0) / len2, sb1 = d.dot(b.vertices[B.v1] - a0) / len2;
  int vb0 = B.v0, vb1 = B.v1;
  if (sb0 > sb1) {
    std::swap(sb0, sb1);
    std::swap(vb0, vb1);
  }
  const double lo = std::max(0.0, sb0), hi = std::min(1.0, sb1);
  if (lo > hi) return false;
  const Vec3 b0 = b.vertices[B.v0], db = b.vertices[B.v1] - b0;
  const auto emit = [&](double s, std::uint64_t id) {
    const Vec3 pa = a0 + s * d;
    const double t = std::clamp(db.dot(pa - b0) / std::max(db.squaredNorm(), 1e-300), 0.0, 1.0);
    const Vec3 pb = b0 + t * db;
    out.points.push_back({0.5 * (pa + pb), 0.0, n.dot(pb - pa), id});
  };
  out.type = ContactType::EdgeEdge;
  emit(lo,
       lo == 0.0 ? feature_id(FeatureKind::Vertex, A.v0, FeatureKind::Edge, eb)
                 : feature_id(FeatureKind::Edge, ea, FeatureKind::Vertex, vb0));
  if ((hi - lo) * std::sqrt(len2) > 1e-12 * std::sqrt(len2))
    emit(hi,
         hi == 1.0 ? feature_id(FeatureKind::Vertex, A.v1, FeatureKind::Edge, eb)
                   : feature_id(FeatureKind::Edge, ea, FeatureKind::Vertex, vb1));
  return true;
}

}  // namespace

void build_manifold(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& normal, double gap,
                    const NarrowPhaseSettings& s, Manifold& out) {
  out.clear();
  out.normal = normal;
  out.gap = gap;
  // cos/sin of the angle tolerance, cached per thread for the last tolerance seen.
  static thread_local double cached_deg = -1, cos_tol = 1, sin_tol = 0;
  if (s.face_angle_tolerance != cached_deg) {
    cached_deg = s.face_angle_tolerance;
    cos_tol = std::cos(deg2rad(cached_deg));
    sin_tol = std::sin(deg2rad(cached_deg));
  }
  const Feature fa = classify(a, normal, cos_tol, sin_tol);
  const Feature fb = classify(b, -normal, cos_tol, sin_tol);
  const Frame fr(normal);
  using K = FeatureKind;
  bool done = false;
  if (fa.kind == K::Face && fb.kind == K::Face) {
    done = face_face(a, fa.index, b, fb.index, fr, out);
  } else if (fa.kind == K::Edge && fb.kind == K::Face) {
    done = edge_face(a, b, true, fa.index, fb.index, fr, out);
  } else if (fa.kind == K::Face && fb.kind == K::Edge) {
    done = edge_face(a, b, false, fb.index, fa.index, fr, out);
  } else if (fa.kind == K::Vertex && fb.kind == K::Face) {
    done = vertex_face(a, b, true, fa.index, fb.index, fr, out);
  } else if (fa.kind == K::Face && fb.kind == K::Vertex) {
    done = vertex_face(a, b, false, fb.index, fa.index, fr, out);
  } else if (fa.kind == K::Edge && fb.kind == K::Edge) {
    const Edge& ea = a.topology->edges[fa.index];
    const Edge& eb = b.topology->edges[fb.index];
    const Vec3 da = a.vertices[ea.v1] - a.vertices[ea.v0], db = b.vertices[eb.v1] - b.vertices[eb.v0];
    if (da.cross(db).norm() <= sin_tol * da.norm() * db.norm())
      done = parallel_edges(a, fa.index, b, fb.index, normal, out);
  }
  if (!done) {
    out.points.clear();
    out.polygon.clear();
    out.area = 0;
    closest_feature_contact(a, fa, b, fb, normal, out);
  }
}

bool halfspace_polyhedron(const HalfSpace& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s, Manifold& out) {
  const Vec3& n = a.normal;
  double gap = kInf;
  for (const Vec3& v : b.vertices) gap = std::min(gap, n.dot(v) - a.offset);
  if (gap > s.interaction_range + kTouchTolerance * b.radius) return false;
  out.clear();
  out.normal = n;
  out.gap = gap;
  out.normal_margin = kInf;  // the wall's normal is fixed
  const double tol = deg2rad(s.face_angle_tolerance);
  const Feature f = classify(b, -n, std::cos(tol), std::sin(tol));
  const Frame fr(n);
  const auto emit = [&](int v, double area) {
    const Vec3& x = b.vertices[v];
    const double g = n.dot(x) - a.offset;
    out.points.push_back({x - 0.5 * g * n, area, g, feature_id(FeatureKind::Face, 0, FeatureKind::Vertex, v)});
  };
  if (f.kind == FeatureKind::Face) {
    const PolyhedronTopology& t = *b.topology;
    const int b0 = t.face_begin[f.index], m = t.loop_size(f.index);
    // The face looks along -n: its loop reversed is counter-clockwise about +n.
    std::vector<int> loop(m);
    for (int j = 0; j < m; ++j) loop[j] = t.face_vertex[b0 + (j == 0 ? 0 : m - j)];
    std::vector<Vec2> q(static_cast<std::size_t>(m));
    for (int j = 0; j < m; ++j)
      q[static_cast<std::size_t>(j)] = fr.project(b.vertices[loop[static_cast<std::size_t>(j)]]);
    std::vector<double> w;
    const double area = vertex_area_weights(q, w);
    out.type = ContactType::FaceFace;
    out.area = area;
    for (int i = 0; i < m; ++i) {
      emit(loop[i], w[i]);
      out.polygon.push_back(out.points.back().point);
    }
  } else if (f.kind == FeatureKind::Edge) {
    out.type = ContactType::EdgeFace;
    const Edge& e = b.topology->edges[f.index];
    emit(e.v0, 0.0);
    out.polygon.push_back(out.points.back().point);
    emit(e.v1, 0.0);
    out.polygon.push_back(out.points.back().point);
  } else {
    out.type = ContactType::VertexFace;
    emit(f.index, 0.0);
  }
  return true;
}

double vertex_area_weights(const std::vector<Eigen::Vector2d>& polygon, std::vector<double>& weights) {
  const std::size_t m = polygon.size();
  weights.assign(m, 0.0);
  if (m < 3) return 0.0;
  double area = 0;
  Vec2 moment = Vec2::Zero();
  const Vec2& q0 = polygon[0];
  for (std::size_t i = 1; i + 1 < m; ++i) {
    const double t = 0.5 * cross2(polygon[i] - q0, polygon[i + 1] - q0);
    area += t;
    moment += t * (q0 + polygon[i] + polygon[i + 1]) / 3.0;
  }
  if (!(area > 0)) return area;
  const Vec2 c = moment / area;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = i + 1 == m ? 0 : i + 1;
    // >= 0 up to rounding: the centroid is inside the convex polygon.
    const double t = std::max(0.0, 0.5 * cross2(polygon[i] - c, polygon[j] - c));
    weights[i] += 0.5 * t;
    weights[j] += 0.5 * t;
  }
  return area;
}

}  // namespace talus::contact
