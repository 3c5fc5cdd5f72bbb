#include "contact/narrow_phase.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "core/simd/dispatch.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace talus::contact {

void NarrowPhaseCounters::add(const NarrowPhaseCounters& o) {
  pairs_tested += o.pairs_tested;
  contacts += o.contacts;
  fallbacks += o.fallbacks;
  failures += o.failures;
  for (int i = 0; i < kContactTypeCount; ++i) by_type[i] += o.by_type[i];
}

namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Gaps up to this fraction of the pair's size above interaction_range still count as contact (rounding of
/// exactly touching bodies) [-].
constexpr double kTouchTolerance = 1e-12;
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
/// Separation of a and b along the unit axis u (from a to b) from their supports: min over b of u.v minus
/// max over a of u.v. A lower bound of the distance for any axis (the separating axis theorem).
double projected_separation(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& u) {
  double hi_a = -kInf, lo_b = kInf;
  for (const Vec3& v : a.vertices) hi_a = std::max(hi_a, u.dot(v));
  for (const Vec3& v : b.vertices) lo_b = std::min(lo_b, u.dot(v));
  return lo_b - hi_a;
}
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

struct Feature {
  FeatureKind kind = FeatureKind::None;
  int index = -1;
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

#if defined(__x86_64__)
/// lo[f] = min over the vertices v of `other` of n_f . v for each face f of `faces` (at most 8), four faces
/// per AVX2 register: the products and sums of Vec3::dot in its order and the minima in vertex order, as
/// `lo = std::min(lo, n.dot(v))` does (_mm256_min_pd(h, lo) is h < lo ? h : lo), so bitwise the scalar
/// result.
__attribute__((target("avx2"))) void face_minima_avx2(const ConvexPolyhedron& faces, const ConvexPolyhedron& other,
                                                      double* lo) {
  alignas(32) double n[3][8] = {};
  const int count = int(faces.face_normals.size());
  for (int f = 0; f < count; ++f)
    for (int k = 0; k < 3; ++k) n[k][f] = faces.face_normals[f][k];
  const __m256d nx0 = _mm256_load_pd(&n[0][0]), ny0 = _mm256_load_pd(&n[1][0]), nz0 = _mm256_load_pd(&n[2][0]);
  const __m256d nx1 = _mm256_load_pd(&n[0][4]), ny1 = _mm256_load_pd(&n[1][4]), nz1 = _mm256_load_pd(&n[2][4]);
  __m256d lo0 = _mm256_set1_pd(kInf), lo1 = lo0;
  for (const Vec3& v : other.vertices) {
    const __m256d x = _mm256_set1_pd(v.x()), y = _mm256_set1_pd(v.y()), z = _mm256_set1_pd(v.z());
    const __m256d h0 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx0, x), _mm256_mul_pd(ny0, y)), _mm256_mul_pd(nz0, z));
    const __m256d h1 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx1, x), _mm256_mul_pd(ny1, y)), _mm256_mul_pd(nz1, z));
    lo0 = _mm256_min_pd(h0, lo0);
    lo1 = _mm256_min_pd(h1, lo1);
  }
  _mm256_storeu_pd(lo, lo0);
  _mm256_storeu_pd(lo + 4, lo1);
}

/// The Gauss-map test of polyhedron_polyhedron_common_plane for every edge pair, four edges of b per AVX2
/// register: bit j of crossing[i] is set when the arc of edge i of a and the negated arc of edge j of b
/// cross. The same tables as the scalar search (va[i][f] = -n_bf . arc_i, vb[j][g] = n_ag . arc_j, the
/// products and sums of Vec3::dot in its order, no fused multiply-add) and the same test (cba dba < 0,
/// adc bdc < 0, cba bdc > 0), so the result is bitwise the scalar one. cba = va[i][left_j] is picked from
/// the two registers holding row i by a lane permutation, so both bodies may have at most 8 faces; b at
/// most 64 edges. Returns false (nothing written) for larger shapes.
__attribute__((target("avx2"))) bool gauss_crossings_avx2(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                                          std::uint64_t* crossing) {
  // (No lambdas here: they would not inherit the target attribute.)
  const int fa = int(a.face_normals.size()), fb = int(b.face_normals.size());
  const auto& ea = a.topology->edges;
  const auto& eb = b.topology->edges;
  const int na = int(ea.size()), nb = int(eb.size());
  if (fa > 8 || fb > 8 || nb > 64) return false;
  const int groups = (nb + 3) / 4;
  alignas(32) double bn[3][8] = {};         // b's face normals, by axis
  alignas(32) double arc_b[3][64] = {};     // b's edge arcs n_right x n_left, by axis
  alignas(32) double vb[8][64];             // vb[g][j] = n_ag . arc_j
  alignas(32) std::int32_t pick[2][64][2];  // per edge j of b and side (left, right): float lanes of the face
  alignas(32) double high[2][64];           // ... and whether the face is in the upper register (all ones)
  for (int f = 0; f < fb; ++f)
    for (int k = 0; k < 3; ++k) bn[k][f] = b.face_normals[f][k];
  for (int j = 0; j < groups * 4; ++j) {
    const bool real = j < nb;
    if (real) {
      const Vec3 arc = b.face_normals[eb[j].right].cross(b.face_normals[eb[j].left]);  // D x C = B2 x B1
      for (int k = 0; k < 3; ++k) arc_b[k][j] = arc[k];
    }
    const int face[2] = {real ? eb[j].left : 0, real ? eb[j].right : 0};
    for (int side = 0; side < 2; ++side) {
      pick[side][j][0] = 2 * (face[side] & 3);
      pick[side][j][1] = 2 * (face[side] & 3) + 1;
      high[side][j] = face[side] >= 4 ? -0.0 : 0.0;  // blendv selects on the sign bit
    }
  }
  for (int g = 0; g < fa; ++g) {
    const Vec3& n = a.face_normals[g];
    const __m256d nx = _mm256_set1_pd(n.x()), ny = _mm256_set1_pd(n.y()), nz = _mm256_set1_pd(n.z());
    for (int q = 0; q < groups; ++q) {
      const __m256d v = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_load_pd(&arc_b[0][4 * q])),
                                                    _mm256_mul_pd(ny, _mm256_load_pd(&arc_b[1][4 * q]))),
                                      _mm256_mul_pd(nz, _mm256_load_pd(&arc_b[2][4 * q])));
      _mm256_store_pd(&vb[g][4 * q], v);
    }
  }
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m256d bx0 = _mm256_load_pd(&bn[0][0]), by0 = _mm256_load_pd(&bn[1][0]), bz0 = _mm256_load_pd(&bn[2][0]);
  const __m256d bx1 = _mm256_load_pd(&bn[0][4]), by1 = _mm256_load_pd(&bn[1][4]), bz1 = _mm256_load_pd(&bn[2][4]);
  for (int i = 0; i < na; ++i) {
    const Vec3 arc = a.face_normals[ea[i].right].cross(a.face_normals[ea[i].left]);  // B x A
    const __m256d ax = _mm256_set1_pd(arc.x()), ay = _mm256_set1_pd(arc.y()), az = _mm256_set1_pd(arc.z());
    // Row i of va: faces 0-3 and 4-7 of b.
    const __m256 va0 = _mm256_castpd_ps(_mm256_xor_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(bx0, ax), _mm256_mul_pd(by0, ay)), _mm256_mul_pd(bz0, az)), sign));
    const __m256 va1 = _mm256_castpd_ps(_mm256_xor_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(bx1, ax), _mm256_mul_pd(by1, ay)), _mm256_mul_pd(bz1, az)), sign));
    const double* vbl = vb[ea[i].left];
    const double* vbr = vb[ea[i].right];
    std::uint64_t mask = 0;
    for (int q = 0; q < groups; ++q) {
      const __m256i pl = _mm256_load_si256(reinterpret_cast<const __m256i*>(&pick[0][4 * q][0]));
      const __m256i pr = _mm256_load_si256(reinterpret_cast<const __m256i*>(&pick[1][4 * q][0]));
      const __m256d cba =
          _mm256_blendv_pd(_mm256_castps_pd(_mm256_permutevar8x32_ps(va0, pl)),
                           _mm256_castps_pd(_mm256_permutevar8x32_ps(va1, pl)), _mm256_load_pd(&high[0][4 * q]));
      const __m256d dba =
          _mm256_blendv_pd(_mm256_castps_pd(_mm256_permutevar8x32_ps(va0, pr)),
                           _mm256_castps_pd(_mm256_permutevar8x32_ps(va1, pr)), _mm256_load_pd(&high[1][4 * q]));
      const __m256d adc = _mm256_load_pd(vbl + 4 * q), bdc = _mm256_load_pd(vbr + 4 * q);
      const __m256d cross = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_mul_pd(cba, dba), zero, _CMP_LT_OQ),
                                                        _mm256_cmp_pd(_mm256_mul_pd(adc, bdc), zero, _CMP_LT_OQ)),
                                          _mm256_cmp_pd(_mm256_mul_pd(cba, bdc), zero, _CMP_GT_OQ));
      mask |= std::uint64_t(_mm256_movemask_pd(cross)) << (4 * q);
    }
    crossing[i] = mask;
  }
  return true;
}
#endif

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

bool polyhedron_polyhedron_common_plane(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                        const NarrowPhaseSettings& s, Manifold& out) {
  // Touching within rounding counts as touching: a zero-gap pair must not be lost to a 1e-16 gap.
  const double range = s.interaction_range + kTouchTolerance * (a.radius + b.radius);
  // Bounding spheres first: cheap rejection of far pairs.
  if ((b.center - a.center).norm() - a.radius - b.radius > range) return false;
  double best = -kInf;
  Vec3 best_n = Vec3::UnitZ();
  // Normal margin (Manifold::normal_margin): the largest separation of an axis whose normal is not
  // within the face angle tolerance of best_n. When the best axis changes to another normal, the old best
  // (the largest so far) is that runner-up.
  const bool track = s.track_normal_margin;
  const double same = track ? std::cos(deg2rad(s.face_angle_tolerance)) : 0.0;
  double runner_up = -kInf;
  const auto consider = [&](double sep, const Vec3& n) {
    if (sep > best) {
      if (track && n.dot(best_n) < same) runner_up = best;
      best = sep;
      best_n = n;
    } else if (track && sep > runner_up && n.dot(best_n) < same) {
      runner_up = sep;
    }
  };
  // Face normals of a: separation = min over b of n.v - offset. With AVX2 the minima of all faces (at
  // most 8) are taken four faces per register, bitwise as below.
  double lo_a[8], lo_b[8];
#if defined(__x86_64__)
  const bool face_lanes = simd::runs(s.simd_lanes, 4) && a.face_normals.size() <= 8 && b.face_normals.size() <= 8;
  if (face_lanes) {
    face_minima_avx2(a, b, lo_a);
    face_minima_avx2(b, a, lo_b);
  }
#else
  const bool face_lanes = false;
#endif
  for (int f = 0; f < int(a.face_normals.size()); ++f) {
    const Vec3& n = a.face_normals[f];
    double lo = kInf;
    if (face_lanes) lo = lo_a[f];
    else
      for (const Vec3& v : b.vertices) lo = std::min(lo, n.dot(v));
    const double sep = lo - a.face_offsets[f];
    if (sep > range) return false;
    consider(sep, n);
  }
  // Face normals of b (normal from a to b is -n_b).
  for (int f = 0; f < int(b.face_normals.size()); ++f) {
    const Vec3& n = b.face_normals[f];
    double lo = kInf;
    if (face_lanes) lo = lo_b[f];
    else
      for (const Vec3& v : a.vertices) lo = std::min(lo, n.dot(v));
    const double sep = lo - b.face_offsets[f];
    if (sep > range) return false;
    consider(sep, -n);
  }
  // Edge-edge axes, only for edge pairs that form a face of the Minkowski difference (their arcs on the
  // Gauss map cross: Gregorius, "The Separating Axis Test between Convex Polyhedra", GDC 2013). An edge
  // axis must beat the best face axis by a margin so that touching faces stay face contacts.
  const double margin = 1e-9 * (a.radius + b.radius);
  const auto& ea = a.topology->edges;
  const auto& eb = b.topology->edges;
  // The separation sep = s/len along the unit axis is compared without the square root and the division:
  // sep > t  <=>  (s >= 0 and (t < 0 or s^2 > t^2 len^2)) or (s < 0 and t < 0 and s^2 < t^2 len^2).
  const auto exceeds = [](double sn, double len2, double t) {
    if (sn >= 0) return t < 0 || sn * sn > t * t * len2;
    return t < 0 && sn * sn < t * t * len2;
  };
  // The axis of edge i of a and edge j of b, whose arcs cross; false when it separates the pair beyond
  // the range. (Inlined: out of line, best and best_n would live in memory for the whole search.)
  const auto edge_axis = [&](int i, int j) __attribute__((always_inline)) {
    const Vec3 pa = a.vertices[ea[i].v0];
    const Vec3 da = a.vertices[ea[i].v1] - pa;
    const Vec3 pb = b.vertices[eb[j].v0];
    const Vec3 db = b.vertices[eb[j].v1] - pb;
    Vec3 n = da.cross(db);
    const double len2 = n.squaredNorm();
    if (len2 <= 1e-24 * da.squaredNorm() * db.squaredNorm()) return true;  // parallel edges: covered by the face axes
    if (n.dot(pa - a.center) < 0) n = -n;
    const double sn = n.dot(pb - pa);
    if (exceeds(sn, len2, best + margin)) {
      const double len = std::sqrt(len2);
      const Vec3 u = n / len;
      // The edge formula is the separation along u only if the two edges support the bodies along u,
      // which the Gauss-map test decides. For nearly parallel edges whose arcs meet at an end (the edges
      // of two faces that are parallel within the blocks' rotation, as in a cut mass) that decision is
      // rounding, and the axis, tilted by the rounding, can then bring a separation of millimetres the
      // bodies do not have: it became the normal of a vertex contact between diagonal neighbours, and a
      // large normal margin froze it (docs/contact.md, "Edge axes"); beyond the range, it declared a
      // block sliding on a plate separated from it for a step. The supports decide instead.
      const double sep = std::min(sn / len, projected_separation(a, b, u));
      if (sep > range) return false;
      if (sep > best + margin) {
        if (track && u.dot(best_n) < same) runner_up = std::max(runner_up, best);
        best = sep;
        best_n = u;
      } else if (track && sep > runner_up && u.dot(best_n) < same) {
        runner_up = sep;
      }
    } else if (track && exceeds(sn, len2, runner_up)) {
      // Only an axis that would raise the runner-up pays for the square root.
      const double len = std::sqrt(len2);
      if ((n / len).dot(best_n) < same) runner_up = sn / len;
    }
    return true;
  };
  const int na = int(ea.size()), nb = int(eb.size());
  static thread_local std::vector<std::uint64_t> crossing;
  crossing.resize(std::size_t(na));
#if defined(__x86_64__)
  const bool vectorised = simd::runs(s.simd_lanes, 4) && gauss_crossings_avx2(a, b, crossing.data());
#else
  const bool vectorised = false;
#endif
  if (vectorised) {
    // Edge pairs in the order of the scalar loop below, so the result is bitwise the same.
    for (int i = 0; i < na; ++i) {
      const std::uint64_t m = crossing[std::size_t(i)];
      for (int j = 0; j < nb; ++j)
        if (((m >> j) & 1u) && !edge_axis(i, j)) return false;
    }
  } else {
    // Gauss-map test values: for each edge i of a, the face normals of b (negated) against the arc plane
    // of edge i; for each edge j of b, the face normals of a against the arc plane of edge j. Tabulating
    // them costs E_a F_b + E_b F_a dot products instead of 4 E_a E_b.
    const int fa = int(a.face_normals.size()), fb = int(b.face_normals.size());
    static thread_local std::vector<double> va, vb;
    va.resize(std::size_t(na) * fb);
    vb.resize(std::size_t(nb) * fa);
    for (int i = 0; i < na; ++i) {
      const Vec3 arc = a.face_normals[ea[i].right].cross(a.face_normals[ea[i].left]);  // B x A
      for (int f = 0; f < fb; ++f) va[std::size_t(i) * fb + f] = -b.face_normals[f].dot(arc);
    }
    for (int j = 0; j < nb; ++j) {
      const Vec3 arc = b.face_normals[eb[j].right].cross(b.face_normals[eb[j].left]);  // D x C = B2 x B1
      for (int f = 0; f < fa; ++f) vb[std::size_t(j) * fa + f] = a.face_normals[f].dot(arc);
    }
    for (int i = 0; i < na; ++i) {
      const double* vai = &va[std::size_t(i) * fb];
      for (int j = 0; j < nb; ++j) {
        // Arc (A1, A2) of a against arc (-B1, -B2) of b.
        const double* vbj = &vb[std::size_t(j) * fa];
        const double cba = vai[eb[j].left], dba = vai[eb[j].right];
        const double adc = vbj[ea[i].left], bdc = vbj[ea[i].right];
        // Non-short-circuit '&': one well-predicted branch instead of three data-dependent ones.
        if (!((cba * dba < 0) & (adc * bdc < 0) & (cba * bdc > 0))) continue;
        if (!edge_axis(i, j)) return false;
      }
    }
  }
  if (!(best <= range)) return false;
  build_manifold(a, b, best_n, best, s, out);
  // The separation along each axis is 1-Lipschitz in the relative displacement of the two bodies'
  // points, so another axis can win only once the relative motion reaches half the lead.
  out.normal_margin = track ? std::max(0.0, best - runner_up) : 0.0;
  return true;
}

namespace {

void flip(Manifold& m) {
  m.normal = -m.normal;
  for (SubContact& p : m.points) p.feature = swap_feature_id(p.feature);
  std::reverse(m.polygon.begin(), m.polygon.end());
}

bool finite_shape(const Shape& s) {
  switch (kind_of(s)) {
    case ShapeKind::Polyhedron: return std::get<ConvexPolyhedron>(s).finite;  // checked once per pose
    case ShapeKind::Sphere: {
      const Sphere& sp = std::get<Sphere>(s);
      return sp.center.allFinite() && std::isfinite(sp.radius) && sp.radius >= 0;
    }
    case ShapeKind::HalfSpace: {
      const HalfSpace& h = std::get<HalfSpace>(s);
      return h.normal.allFinite() && std::isfinite(h.offset) && h.normal.norm() > 0.5;
    }
  }
  return false;
}

bool finite_manifold(const Manifold& m) {
  if (!m.normal.allFinite() || !std::isfinite(m.gap) || !std::isfinite(m.area)) return false;
  for (const SubContact& p : m.points)
    if (!p.point.allFinite() || !std::isfinite(p.gap) || !std::isfinite(p.area)) return false;
  return !m.points.empty();
}

}  // namespace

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

NarrowPhase::NarrowPhase(NarrowPhaseSettings settings) : settings_(settings) {}

bool NarrowPhase::detect(BodyId a, const Shape& shape_a, BodyId b, const Shape& shape_b, Manifold& out) {
  ++counters_.pairs_tested;
  bool hit = false;
  try {
    if (!finite_shape(shape_a) || !finite_shape(shape_b)) {
      ++counters_.failures;
      return false;
    }
    const double range = settings_.interaction_range;
    const ShapeKind ka = kind_of(shape_a), kb = kind_of(shape_b);
    bool flipped = false;
    using SK = ShapeKind;
    if (ka == SK::Polyhedron && kb == SK::Polyhedron) {
      const auto& pa = std::get<ConvexPolyhedron>(shape_a);
      const auto& pb = std::get<ConvexPolyhedron>(shape_b);
      switch (settings_.method) {
        case Method::CommonPlane: hit = polyhedron_polyhedron_common_plane(pa, pb, settings_, out); break;
        case Method::Exact: hit = polyhedron_polyhedron_exact(pa, pb, settings_, out); break;
        case Method::Gjk: {
          const int r = polyhedron_polyhedron_gjk(pa, pb, settings_, out);
          if (r >= 0) {
            hit = r == 1;
          } else if (settings_.fallback == FallbackPolicy::CommonPlane) {
            ++counters_.fallbacks;
            hit = polyhedron_polyhedron_common_plane(pa, pb, settings_, out);
            out.fallback = hit;
          } else {
            ++counters_.failures;
            return false;
          }
          break;
        }
      }
    } else if (ka == SK::Sphere && kb == SK::Sphere) {
      hit = sphere_sphere(std::get<Sphere>(shape_a), std::get<Sphere>(shape_b), range, out);
    } else if (ka == SK::Sphere && kb == SK::Polyhedron) {
      hit = sphere_polyhedron(std::get<Sphere>(shape_a), std::get<ConvexPolyhedron>(shape_b), range, out);
    } else if (ka == SK::Polyhedron && kb == SK::Sphere) {
      hit = sphere_polyhedron(std::get<Sphere>(shape_b), std::get<ConvexPolyhedron>(shape_a), range, out);
      flipped = true;
    } else if (ka == SK::HalfSpace && kb == SK::Polyhedron) {
      hit = halfspace_polyhedron(std::get<HalfSpace>(shape_a), std::get<ConvexPolyhedron>(shape_b), settings_, out);
    } else if (ka == SK::Polyhedron && kb == SK::HalfSpace) {
      hit = halfspace_polyhedron(std::get<HalfSpace>(shape_b), std::get<ConvexPolyhedron>(shape_a), settings_, out);
      flipped = true;
    } else if (ka == SK::HalfSpace && kb == SK::Sphere) {
      hit = halfspace_sphere(std::get<HalfSpace>(shape_a), std::get<Sphere>(shape_b), range, out);
    } else if (ka == SK::Sphere && kb == SK::HalfSpace) {
      hit = halfspace_sphere(std::get<HalfSpace>(shape_b), std::get<Sphere>(shape_a), range, out);
      flipped = true;
    } else {
      return false;  // two walls never interact
    }
    if (!hit) return false;
    if (flipped) flip(out);
    if (!finite_manifold(out)) {
      ++counters_.failures;
      return false;
    }
  } catch (const std::exception&) {
    ++counters_.failures;
    return false;
  }
  out.a = a;
  out.b = b;
  ++counters_.contacts;
  ++counters_.by_type[int(out.type)];
  return true;
}

}  // namespace talus::contact
